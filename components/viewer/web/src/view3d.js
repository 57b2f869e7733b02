// The 3D view: the world frame W (z up, metres), with the cloud, the primitives, the hypotheses,
// the robot, the IK solutions and the wrench in it. Each layer is replaced as a whole when its
// topic brings a new message; render() draws on demand.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { kHighlightColor, kRejectedColor, primitiveColor } from "./colors.js";
import { matrixOf, times } from "./poses.js";

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);  // the world is z up, as the project's frames
// Colours are drawn as given (r, g, b in [0, 1] as on screen): the affordance colours are the same
// in the page, in Foxglove (/scene channel) and in the tests' pixel checks.
THREE.ColorManagement.enabled = false;

// Sizes of what the view draws (m): an end-effector pose's axes, a wrench arrow per newton (and
// its longest), and the outline of a reachable surface.
const kPoseAxes_m = 0.08;
const kWrenchArrowPerNewton_m = 0.01;
const kWrenchArrowMax_m = 0.6;
const kCloudPointSize_px = 2;
const kReachabilityPointOfCell = 0.5;  // a map cell's point, of the cell's edge: the grid shows
const kDefaultFov_deg = 50;  // vertical, of the views but "camera" (which takes the sensor's)

// Named views: where the eye is, relative to the centre of what is drawn, in units of its size.
// "camera" looks from the robot's camera (X_WC of the latest cloud); "robot" frames the robot and
// its IK ghosts.
const kViews = {
  overview: [-0.75, -0.6, 0.55],
  front: [-1.6, 0, 0.35],
  side: [0, -1.6, 0.35],
  top: [-0.01, 0, 1.8],
  robot: [-0.35, -1.1, 0.35],
};

export class View3D {
  constructor(canvas) {
    // ?aa=0: no multisampling (a software renderer draws a cloud several times faster without).
    const antialias = new URLSearchParams(location.search).get("aa") !== "0";
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf4f5f7);
    this.camera = new THREE.PerspectiveCamera(kDefaultFov_deg, 1, 0.02, 100);
    this.camera.position.set(-2, -2, 2);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.addEventListener("change", () => this.requestRender());
    this.controls.addEventListener("start", () => (this.userMoved = true));
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.2);
    sun.position.set(-2, -3, 6);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(10, 20, 0xb0b4ba, 0xd6d9de);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in three's xz plane; ours is xy
    this.scene.add(grid, new THREE.AxesHelper(0.3));
    this.layers = {};
    for (const name of ["cloud", "primitives", "hypotheses", "robot", "ghosts", "wrench", "reachability"]) {
      this.layers[name] = new THREE.Group();
      this.scene.add(this.layers[name]);
    }
    this.viewName = "overview";
    this.hidden = new Set();  // layers the user hid (show())
    this.userMoved = false;
    this.onRendered = [];
    this.resize();
    window.addEventListener("resize", () => this.resize());
  }

  resize() {
    const c = this.renderer.domElement;
    const w = c.clientWidth || 640, h = c.clientHeight || 480;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    if (this.viewName === "camera") this.fitSensorFov();
    this.requestRender();
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      const t0 = performance.now();
      this.renderer.render(this.scene, this.camera);
      this.renderMs = performance.now() - t0;
      const done = this.onRendered.splice(0);
      for (const f of done) f();
    });
  }

  // Calls f once the next frame with the current layers has been drawn.
  afterRender(f) {
    this.onRendered.push(f);
    this.requestRender();
  }

  static replace(group, objects) {
    for (const o of group.children.splice(0)) dispose(o);
    for (const o of objects) group.add(o);
  }

  // The cloud: points (Float32Array in C), colors (Uint8Array rgb), X_WC.
  setCloud(points, colors, X_WC) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(points, 3));
    g.setAttribute("color", new THREE.BufferAttribute(colors, 3, true));
    const m = new THREE.PointsMaterial({ size: kCloudPointSize_px, sizeAttenuation: false, vertexColors: true });
    const cloud = new THREE.Points(g, m);
    cloud.frustumCulled = false;  // its bounding sphere is not kept up to date with the pose
    setPose(cloud, X_WC ?? new THREE.Matrix4());
    View3D.replace(this.layers.cloud, [cloud]);
    this.requestRender();
  }

  // New colours for the cloud drawn, and its own frame's X_WC when that is known by now.
  recolorCloud(colors, X_WC) {
    const cloud = this.layers.cloud.children[0];
    if (!cloud) return;
    if (X_WC) setPose(cloud, X_WC);
    cloud.geometry.getAttribute("color").array.set(colors);
    cloud.geometry.getAttribute("color").needsUpdate = true;
    this.requestRender();
  }

  // Primitives (in their frame C, placed by X_WC), each coloured by its hypotheses: look(p) gives
  // {affordances, reachable, rejected, selected}.
  setPrimitives(primitives, X_WC, look) {
    const objects = primitives.map((p) => {
      const o = p.type === 0 ? planeObject(p, look(p)) : cylinderObject(p, look(p));
      setPose(o, times(X_WC, matrixOf(p.pose)));
      o.userData.primitiveId = p.id;
      return o;
    });
    View3D.replace(this.layers.primitives, objects);
    this.fitIfNeeded();
    this.requestRender();
  }

  // The best end-effector poses (X_SE, placed by X_WS) of the reachable hypotheses.
  setPoses(posesW, selectedIds) {
    const objects = posesW.map(({ X_WE, id }) => {
      const a = new THREE.AxesHelper(selectedIds.has(id) ? 2 * kPoseAxes_m : kPoseAxes_m);
      setPose(a, X_WE);
      return a;
    });
    View3D.replace(this.layers.hypotheses, objects);
    this.requestRender();
  }

  setRobot(object) {
    View3D.replace(this.layers.robot, object ? [object] : []);
    this.requestRender();
  }

  setGhosts(objects) {
    View3D.replace(this.layers.ghosts, objects);
    this.requestRender();
  }

  // A reachability map's reached cells (points, rgb: flat arrays, in the stance frame) placed by
  // X_WS; null: none.
  setReachability(map, X_WS) {
    if (!map) return View3D.replace(this.layers.reachability, []);
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(Float32Array.from(map.points), 3));
    g.setAttribute("color", new THREE.BufferAttribute(Uint8Array.from(map.rgb), 3, true));
    const cells = new THREE.Points(g, new THREE.PointsMaterial({
      size: map.cell_m * kReachabilityPointOfCell, vertexColors: true, transparent: true, opacity: 0.6,
    }));
    setPose(cells, X_WS);
    View3D.replace(this.layers.reachability, [cells]);
    this.requestRender();
  }

  // The measured force (N, in the world) as an arrow at p_W.
  setWrench(p_W, f_W) {
    const n = f_W.length();
    if (n < 1e-6) return View3D.replace(this.layers.wrench, []);
    const len = Math.min(kWrenchArrowMax_m, n * kWrenchArrowPerNewton_m);
    const arrow = new THREE.ArrowHelper(f_W.clone().normalize(), p_W, len, 0xd02020, 0.06, 0.04);
    View3D.replace(this.layers.wrench, [arrow]);
    this.requestRender();
  }

  // The sensor's half field of view (tangents), for the "camera" view.
  setSensorFov(tanX, tanY) {
    if (!(tanX > 0 && tanY > 0)) return;
    this.sensorFov = { tanX, tanY };
    if (this.viewName === "camera") this.fitSensorFov();
  }

  // The view's vertical field of view such that the sensor's whole image is in the canvas.
  fitSensorFov() {
    const f = this.sensorFov;
    const fov = f ? 2 * Math.atan(Math.max(f.tanY, f.tanX / this.camera.aspect)) * (180 / Math.PI) : kDefaultFov_deg;
    if (Math.abs(fov - this.camera.fov) < 0.1) return;
    this.camera.fov = fov;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  // The view's camera: a named view around what is drawn, or the robot's camera.
  setView(name, X_WC) {
    this.viewName = name;
    this.userMoved = false;
    for (const layer of ["robot", "ghosts"])
      this.layers[layer].visible = name !== "camera" && !this.hidden.has(layer);
    if (name === "camera") this.fitSensorFov();
    else if (this.camera.fov !== kDefaultFov_deg) {
      this.camera.fov = kDefaultFov_deg;
      this.camera.updateProjectionMatrix();
    }
    if (name === "camera" && X_WC) {
      const eye = new THREE.Vector3().setFromMatrixPosition(X_WC);
      const forward = new THREE.Vector3(0, 0, 1).transformDirection(X_WC);  // optical z
      this.camera.position.copy(eye);
      this.controls.target.copy(eye.clone().add(forward));
    } else {
      // "robot": around the robot and its IK ghosts; the others: around what was perceived.
      const box = new THREE.Box3().setFromObject(name === "robot" ? this.layers.robot : this.layers.primitives);
      if (name === "robot") box.union(new THREE.Box3().setFromObject(this.layers.ghosts));
      if (box.isEmpty()) box.setFromObject(this.layers.cloud);
      if (box.isEmpty()) return;
      const centre = box.getCenter(new THREE.Vector3());
      const size = Math.max(1, box.getSize(new THREE.Vector3()).length());
      const dir = kViews[name] ?? kViews.overview;
      this.camera.position.copy(centre).add(new THREE.Vector3(...dir).multiplyScalar(size));
      this.controls.target.copy(centre);
    }
    this.controls.update();
    this.requestRender();
  }

  fitIfNeeded() {
    if (!this.userMoved && !this.fitted) {
      this.fitted = true;
      this.setView(this.viewName, this.lastX_WC);
    }
  }

  // A world point's position on the canvas, CSS pixels from its top left (null: behind the eye).
  project(p_W) {
    const v = new THREE.Vector3(...p_W).project(this.camera);
    if (v.z > 1) return null;
    const c = this.renderer.domElement;
    return { x: ((v.x + 1) / 2) * c.clientWidth, y: ((1 - v.y) / 2) * c.clientHeight };
  }

  // How many drawn pixels are within tol (per channel, 0..255) of rgb.
  countPixels(rgb, tol) {
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const buf = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, buf);
    let n = 0;
    for (let i = 0; i < buf.length; i += 4)
      if (Math.abs(buf[i] - rgb[0]) <= tol && Math.abs(buf[i + 1] - rgb[1]) <= tol &&
          Math.abs(buf[i + 2] - rgb[2]) <= tol) ++n;
    return n;
  }

  show(layer, visible) {
    if (!this.layers[layer]) throw new Error(`no layer '${layer}' (${Object.keys(this.layers)})`);
    this.layers[layer].visible = visible;
    if (visible) this.hidden.delete(layer);
    else this.hidden.add(layer);
    this.requestRender();
  }

  // The drawn colour at CSS pixel (x, y), [r, g, b] 0..255.
  pixel(x, y) {
    const c = this.renderer.domElement;
    const gl = this.renderer.getContext();
    const r = c.width / c.clientWidth;
    const out = new Uint8Array(4);
    gl.readPixels(Math.round(x * r), Math.round(c.height - 1 - y * r), 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, out);
    return [out[0], out[1], out[2]];
  }
}

// An object placed by a fixed pose X_WO: three.js recomputes matrixWorld only when told.
function setPose(o, X_WO) {
  o.matrixAutoUpdate = false;
  o.matrix.copy(X_WO);
  o.matrixWorldNeedsUpdate = true;
}

function material(rgb, opacity) {
  return new THREE.MeshLambertMaterial({
    color: new THREE.Color(...rgb), transparent: opacity < 1, opacity, side: THREE.DoubleSide,
    depthWrite: opacity >= 1,
  });
}

// The selected primitive: opaque and unlit, in exactly the highlight colour, so that it stands out
// (and a test can find its pixels).
function highlightMaterial() {
  return new THREE.MeshBasicMaterial({ color: new THREE.Color(...kHighlightColor), side: THREE.DoubleSide });
}

// How a primitive looks: its affordance's colour; faded when no hypothesis of it is reachable;
// its outline red when touch rejected it.
function looks(look) {
  const rgb = primitiveColor(look.affordances);
  const outline = look.rejected ? kRejectedColor : rgb;
  const fill = look.selected ? highlightMaterial() : material(rgb, look.reachable ? 0.75 : 0.3);
  return { rgb, outline, fill };
}

function planeObject(p, look) {
  const l = looks(look);
  const shape = new THREE.Shape(p.hull.map((h) => new THREE.Vector2(h.x, h.y)));
  const group = new THREE.Group();
  group.add(new THREE.Mesh(new THREE.ShapeGeometry(shape), l.fill));
  const pts = p.hull.map((h) => new THREE.Vector3(h.x, h.y, 0.002));
  const line = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(pts),
    new THREE.LineBasicMaterial({ color: new THREE.Color(...l.outline) }));
  group.add(line);
  return group;
}

function cylinderObject(p, look) {
  const l = looks(look);
  const g = new THREE.CylinderGeometry(p.radius, p.radius, p.length, 24);
  g.rotateX(Math.PI / 2);  // three's cylinders are along y; P's axis is z
  if (!look.selected && l.fill.opacity < 0.6) l.fill.opacity = 0.6;  // thin: keep them visible
  const group = new THREE.Group();
  group.add(new THREE.Mesh(g, l.fill));
  if (look.rejected) {
    const edges = new THREE.LineSegments(new THREE.EdgesGeometry(g, 30),
      new THREE.LineBasicMaterial({ color: new THREE.Color(...l.outline) }));
    group.add(edges);
  }
  return group;
}

function dispose(o) {
  if (o.userData.sharesGeometry) return;
  o.traverse((c) => {
    c.geometry?.dispose?.();
    const m = c.material;
    if (Array.isArray(m)) m.forEach((x) => x.dispose());
    else m?.dispose?.();
  });
}
