// Which primitive each point of a cloud belongs to, for colouring the cloud by segment: a point
// within kSegmentDistance_m of a plane and inside its hull, or of a cylinder's surface within its
// length. Done in the page because Primitives carries the surfaces, not per-point labels; flat
// typed arrays and no closures in the loop, as it runs over every point of every frame.
import { matrixOf } from "./poses.js";

// 2.5 cm: about three standard deviations of a depth camera's noise at 3 m (the sensor model of
// docs/perception.md), so that a real scan's noisy points are coloured with their surface.
const kSegmentDistance_m = 0.025;

// Each primitive as numbers: X_PC (rotation rows and translation), plane (a, b, c, d) and its
// hull's edges as half-planes (nx, ny, limit) in P's xy, or a cylinder's radius and half length.
function compile(p) {
  const e = matrixOf(p.pose).invert().elements;  // X_PC, column-major
  const X_PC = [e[0], e[4], e[8], e[12], e[1], e[5], e[9], e[13], e[2], e[6], e[10], e[14]];
  if (p.type !== 0) return { plane: false, X_PC, radius: p.radius, half: p.length / 2 };
  const edges = [];
  const n = p.hull.length;
  for (let i = 0; i < n; ++i) {
    const a = p.hull[i], b = p.hull[(i + 1) % n];
    const ex = b.x - a.x, ey = b.y - a.y, len = Math.hypot(ex, ey);
    if (len < 1e-9) continue;
    // Outward normal of a counter-clockwise hull's edge: (ey, -ex) / len; inside: n·q <= n·a + tol.
    const nx = ey / len, ny = -ex / len;
    edges.push(nx, ny, nx * a.x + ny * a.y + kSegmentDistance_m);
  }
  return { plane: n >= 3, X_PC, coef: p.coefficients, edges: Float64Array.from(edges) };
}

function onSurface(t, x, y, z) {
  const m = t.X_PC;
  if (t.plane) {
    const c = t.coef;
    if (Math.abs(c[0] * x + c[1] * y + c[2] * z + c[3]) > kSegmentDistance_m) return false;
    const qx = m[0] * x + m[1] * y + m[2] * z + m[3];
    const qy = m[4] * x + m[5] * y + m[6] * z + m[7];
    const e = t.edges;
    for (let k = 0; k < e.length; k += 3) if (e[k] * qx + e[k + 1] * qy > e[k + 2]) return false;
    return true;
  }
  const qz = m[8] * x + m[9] * y + m[10] * z + m[11];
  if (Math.abs(qz) > t.half) return false;
  const qx = m[0] * x + m[1] * y + m[2] * z + m[3];
  const qy = m[4] * x + m[5] * y + m[6] * z + m[7];
  return Math.abs(Math.hypot(qx, qy) - t.radius) <= kSegmentDistance_m;
}

// colors (Uint8Array, 3 per point) for points (Float32Array x, y, z in C), each primitive's points
// in rgbs[k] (r, g, b in [0, 1]) of primitives[k], the others left as they are. Returns the
// points labelled.
export function colorBySegment(points, colors, primitives, rgbs) {
  const tests = primitives.map(compile);
  const rgb = rgbs.map((c) => c.map((v) => Math.round(v * 255)));
  let labelled = 0;
  for (let i = 0; i < points.length; i += 3) {
    const x = points[i], y = points[i + 1], z = points[i + 2];
    for (let k = 0; k < tests.length; ++k) {
      if (!onSurface(tests[k], x, y, z)) continue;
      colors[i] = rgb[k][0];
      colors[i + 1] = rgb[k][1];
      colors[i + 2] = rgb[k][2];
      ++labelled;
      break;
    }
  }
  return labelled;
}

// The finite points of a PointCloud message (and their colours, or a depth grey), compacted, with
// each one's pixel in the organized image, and the sensor's half field of view as tangents (the
// largest |x/z|, |y/z| seen: its image borders).
export function finitePoints(cloud) {
  const src = cloud.points;
  const rgb = cloud.colors && cloud.colors.length === src.length ? cloud.colors : null;
  const points = new Float32Array(src.length);
  const colors = new Uint8Array(src.length);
  const pixels = new Uint32Array(src.length / 3);  // each point's index in the organized image
  let n = 0, tanX = 0, tanY = 0;
  for (let i = 0; i < src.length; i += 3) {
    const x = src[i], y = src[i + 1], z = src[i + 2];
    if (!Number.isFinite(x) || !Number.isFinite(y) || !Number.isFinite(z)) continue;
    points[n] = x; points[n + 1] = y; points[n + 2] = z;
    pixels[n / 3] = i / 3;
    if (z > 0) {
      tanX = Math.max(tanX, Math.abs(x / z));
      tanY = Math.max(tanY, Math.abs(y / z));
    }
    if (rgb) {
      colors[n] = rgb[i]; colors[n + 1] = rgb[i + 1]; colors[n + 2] = rgb[i + 2];
    } else {
      const g = 200 - Math.min(150, z * 40);  // nearer is lighter; 40 grey levels per metre
      colors[n] = colors[n + 1] = colors[n + 2] = g;
    }
    n += 3;
  }
  return { points: points.subarray(0, n), colors: colors.subarray(0, n), pixels: pixels.subarray(0, n / 3), tanX, tanY };
}
