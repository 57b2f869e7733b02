// afford-viewer's page: connects to the viewer that served it and shows each stage of the
// pipeline in 3D (docs/viewer.md). window.afford is the page's test and snapshot interface.
import * as THREE from "three";
import { Connection, ofType } from "./connection.js";
import { View3D } from "./view3d.js";
import { Panel } from "./panel.js";
import { Robot } from "./robot.js";
import { finitePoints } from "./segments.js";
import { kHighlightColor, primitiveColor } from "./colors.js";
import { X_WC_of, matrixOf, stampKey, stampMs, times } from "./poses.js";

const params = new URLSearchParams(location.search);
// Where the primitives and hypotheses come from: one frame's (perception) or what the robot
// believes, fused over its views (memory).
const kSources = {
  perception: { primitives: "afford/perception/primitives", hypotheses: "afford/affordances/hypotheses" },
  memory: { primitives: "afford/memory/primitives", hypotheses: "afford/memory/hypotheses" },
};
const source = kSources[params.get("source") ?? "perception"] ?? kSources.perception;
const cloudTopic = params.get("cloud") ?? "afford/camera/points";
// A frame's primitives wait for their hypotheses. Before any hypotheses came (afford-affordances
// not running, or starting) they are drawn alone after this wait (ms): afford-affordances takes up
// to a few hundred ms per frame on a loaded PC, more with many maps.
const kHypothesesWaitMs = 3000;
// Once hypotheses came, a frame whose own are late is not drawn alone: that would blank the list
// and the colours of the frame shown. Only after this many frames in a row without any hypotheses
// (afford-affordances stopped) are frames drawn alone again. Counted in messages, not in time: a
// page stalled by its renderer runs its timers before the messages that waited meanwhile.
const kFramesWithoutHypotheses = 10;
const kLatencyWindow = 100;  // latency samples the median is taken over
const kRateWindowMs = 3000;  // the frame rate is over this
const kFramesKept = 8;       // recent frames (cloud, primitives, hypotheses) by stamp
const kGhostsKept = 2;       // the latest IK solutions shown

const view = new View3D(document.getElementById("view"));
// ?hide=cloud,primitives,hypotheses,robot,ghosts,wrench: layers not drawn (for figures).
for (const layer of (params.get("hide") ?? "").split(",").filter(Boolean)) view.show(layer, false);
const panel = new Panel(document.getElementById("panel"), (id) => select(id));
const conn = new Connection(params.get("ws") ?? `ws://${location.host}`, (t, ok) => panel.setConnection(t, ok));
view.viewName = params.get("view") ?? "overview";

const state = {
  frames: new Map(), cloud: null, drawn: null, selected: null, robot: null, ghosts: [],
  clouds: 0, colorings: 0, arrivals: [], latencies: [], stampLatencies: [], framesDrawn: 0, X_WC: null,
  hypothesesSeen: false, framesWithoutHypotheses: 0,
};

function frame(header) {
  const key = stampKey(header);
  if (!state.frames.has(key)) {
    state.frames.set(key, { key });
    while (state.frames.size > kFramesKept) state.frames.delete(state.frames.keys().next().value);
  }
  return state.frames.get(key);
}

// --- the cloud ---------------------------------------------------------------------------------
const timing = {};
const timed = (name, f) => {
  const t0 = performance.now();
  const r = f();
  timing[name] = performance.now() - t0;
  return r;
};
conn.subscribe(ofType("afford::msg::PointCloud", cloudTopic), (cloud, _channel, receiveNs) => {
  const { points, colors, pixels, tanX, tanY } = timed("finite", () => finitePoints(cloud));
  const f = frame(cloud.header);
  state.cloud = { id: state.clouds, key: f.key, points, colors, pixels, plain: colors.slice() };
  view.setCloud(points, segmentColorsByPixel(pixels, colors, cloud.width * cloud.height), state.X_WC);
  const now = Date.now();
  state.clouds++;
  state.arrivals.push(now);
  while (state.arrivals[0] < now - kRateWindowMs) state.arrivals.shift();
  // Latency: from the viewer's DDS reception (the WebSocket path and the page), and from the
  // cloud's stamp (adds the sensor's exposure, or a simulator's rendering, and perception's DDS hop).
  const stamp = stampMs(cloud.header);
  const received = Number(receiveNs / 1000000n);
  view.afterRender(() => {
    const now = Date.now();
    push(state.latencies, now - received);
    push(state.stampLatencies, now - stamp);
    panel.setRate(stats());
  });
  // Coloured by the newest primitives drawn until its own arrive (the camera moves little).
  if (f.drawn || state.drawn) colorCloud(f.drawn ? f : state.drawn);
  view.setSensorFov(tanX, tanY);
}, { latestOnly: true });

function push(window, value) {
  window.push(value);
  if (window.length > kLatencyWindow) window.shift();
}

// --- primitives and hypotheses: drawn together, as one frame ------------------------------------
conn.subscribe(ofType("afford::msg::Primitives", source.primitives), (msg) => {
  const f = frame(msg.header);
  f.primitives = msg;
  f.X_WC = X_WC_of(msg);
  if (f.X_WC) state.X_WC = view.lastX_WC = f.X_WC;
  // Without a hypotheses topic the primitives are drawn at once; else with their hypotheses.
  if (f.hypotheses || !conn.channels.has(source.hypotheses)) return drawIfNewest(f);
  if (state.hypothesesSeen) {
    if (++state.framesWithoutHypotheses >= kFramesWithoutHypotheses) drawIfNewest(f);
    return;
  }
  setTimeout(() => !f.drawn && !f.hypotheses && !state.hypothesesSeen && drawIfNewest(f), kHypothesesWaitMs);
});

// ?only=AFFORDANCE[:END_EFFECTOR][,...]: only those hypotheses (e.g. only=support:right_foot, the
// stepping hypotheses of Fig. 9).
const only = (params.get("only") ?? "").split(",").filter(Boolean).map((x) => x.split(":"));
const shown = (h) => !only.length ||
  only.some(([a, e]) => h.affordance === a && (e === undefined || h.end_effector === e));

conn.subscribe(ofType("afford::msg::AffordanceHypotheses", source.hypotheses), (msg) => {
  const f = frame(msg.header);
  state.hypothesesSeen = true;
  state.framesWithoutHypotheses = 0;
  f.hypotheses = { ...msg, hypotheses: msg.hypotheses.filter(shown) };
  if (f.primitives) drawIfNewest(f);
});

// A frame older than the one shown is not drawn: the view never goes back in time.
function drawIfNewest(f) {
  if (state.drawn && f !== state.drawn && stampMs(f.primitives.header) < stampMs(state.drawn.primitives.header))
    return;
  drawFrame(f);
}

// What the primitive looks like, from its hypotheses.
function lookOf(f) {
  const hyps = f.hypotheses?.hypotheses ?? [];
  return (p) => {
    const mine = hyps.filter((h) => h.primitive_id === p.id);
    return {
      affordances: mine.map((h) => h.affordance),
      reachable: mine.some((h) => h.reachable),
      rejected: mine.some((h) => h.verification === "rejected"),
      selected: mine.some((h) => h.id === state.selected),
    };
  };
}

function drawFrame(f) {
  f.drawn = true;
  state.drawn = f;
  const X_WC = f.X_WC ?? state.X_WC ?? new THREE.Matrix4();
  view.setPrimitives(f.primitives.primitives, X_WC, lookOf(f));
  const hyps = f.hypotheses?.hypotheses ?? [];
  const X_WS = f.primitives.has_robot_pose ? matrixOf(f.primitives.X_WS) : new THREE.Matrix4();
  const poses = hyps.filter((h) => h.reachable && h.best_poses.length)
    .map((h) => ({ id: h.id, X_WE: times(X_WS, matrixOf(h.best_poses[0])) }));
  view.setPoses(poses, new Set(state.selected === null ? [] : [state.selected]));
  panel.setHypotheses(hyps, state.selected);
  if (state.cloud && !state.cloud.coloredBy) colorCloud(f);
  view.afterRender(() => state.framesDrawn++);
}

// The cloud coloured by segment, each primitive's points in its affordance's colour, in a worker;
// a cloud is coloured once, by its own frame or, until that comes, by the newest drawn.
const colorer = new Worker("segments_worker.js");
colorer.onmessage = ({ data }) => {
  timing.segments = data.ms;
  if (state.cloud?.id !== data.id) return;  // a newer cloud replaced it meanwhile
  state.cloud.colors = data.colors;
  state.colorings++;
  view.recolorCloud(data.colors, state.frames.get(state.cloud.key)?.X_WC);
  const px = state.cloud.pixels;
  if (!state.pixelColors || state.pixelColors.length < 3 * (px.at(-1) + 1))
    state.pixelColors = new Uint8Array(3 * (px.at(-1) + 1) + 3);
  for (let i = 0; i < px.length; ++i) state.pixelColors.set(data.colors.subarray(3 * i, 3 * i + 3), 3 * px[i]);
};

// A new cloud takes the colours its pixels had in the last coloured cloud (the camera moves little
// between two), until its own colouring comes back from the worker: it is never drawn grey first.
function segmentColorsByPixel(pixels, plain, size) {
  const known = state.pixelColors;
  if (!known || known.length < 3 * size) return plain.slice();
  const out = new Uint8Array(plain.length);
  for (let i = 0; i < pixels.length; ++i) {
    const k = 3 * pixels[i];
    out[3 * i] = known[k]; out[3 * i + 1] = known[k + 1]; out[3 * i + 2] = known[k + 2];
  }
  return out;
}
function colorCloud(f) {
  const c = state.cloud;
  if (c.coloredBy) return;
  c.coloredBy = f.key;
  const look = lookOf(f);
  const primitives = f.primitives.primitives;
  colorer.postMessage({
    id: c.id, points: c.points.slice(), colors: c.plain.slice(), primitives,
    rgbs: primitives.map((p) => {
      const l = look(p);
      return l.selected ? kHighlightColor : primitiveColor(l.affordances);
    }),
  });
}

// The selected hypothesis' surface in the highlight colour, its points too (they cover it).
function select(id) {
  state.selected = id;
  if (!state.drawn) return;
  drawFrame(state.drawn);
  if (state.cloud) {
    state.cloud.coloredBy = null;
    colorCloud(state.drawn);
  }
}

// --- the robot, its IK solutions, the wrench -----------------------------------------------------
fetch("robot.json").then((r) => (r.ok ? r.json() : Promise.reject(new Error(`robot.json: ${r.status}`))))
  .then((d) => {
    state.robot = new Robot(d);
  })
  .catch((e) => console.info(`no robot model: ${e.message}`));

conn.subscribe(ofType("afford::msg::RobotState"), (s) => {
  state.X_WS = matrixOf(s.X_WS);
  if (!state.robot || !state.robot.setState(s)) return;
  if (!state.robotShown) view.setRobot(state.robot.model);
  state.robotShown = true;
  view.requestRender();
});

conn.subscribe(ofType("afford::msg::IkReply"), (reply) => {
  if (!state.robot || reply.status !== "solved") return;
  const g = state.robot.ghost(reply);
  if (!g) return;
  state.ghosts = [...state.ghosts, g].slice(-kGhostsKept);
  view.setGhosts(state.ghosts);
});

// The wrench at the TCP of the hand that verifies (the last result's, else the right hand), in
// the TCP's axes: the sensor sits in the wrist, aligned with it (docs/hal.md).
let wrenchHand = params.get("wrench_at") ?? "right_hand";
conn.subscribe(ofType("afford::msg::WrenchStamped", "afford/ft/wrench"), (w) => {
  const X_WE = state.robot?.endEffectorPose(wrenchHand);
  if (!X_WE) return;
  const f = w.wrench.force;
  const f_W = new THREE.Vector3(f.x, f.y, f.z).transformDirection(X_WE).multiplyScalar(Math.hypot(f.x, f.y, f.z));
  view.setWrench(new THREE.Vector3().setFromMatrixPosition(X_WE), f_W);
});

conn.subscribe(ofType("afford::msg::VerificationResult"), (r) => {
  wrenchHand = r.end_effector || wrenchHand;
  panel.verificationResult(r);
});
conn.subscribe(ofType("afford::msg::StatechartState"), (s) => panel.statechartState(s));
conn.subscribe(ofType("afford::msg::ComponentStatus"), (s) => panel.componentStatus(s));

// --- reachability maps on demand: the best quality of each reached cell, in the stance ------------
const kMapsRefreshMs = 10000;  // the maps on offer change when a map service starts
async function listMaps() {
  try {
    const r = await fetch("reachability/maps.json");
    state.maps = r.ok ? await r.json() : [];
  } catch (e) {
    state.maps = [];
  }
  panel.setMaps(state.maps, state.mapShown, showMap);
}
async function showMap(file) {
  state.mapShown = file;
  panel.setMaps(state.maps, file, showMap);
  if (!file) return view.setReachability(null);
  const r = await fetch(`reachability/points.json?file=${encodeURIComponent(file)}`);
  if (!r.ok) return console.warn(`map ${file}: ${await r.text()}`);
  const map = await r.json();
  if (state.mapShown !== file) return;  // another was chosen meanwhile
  state.mapCells = map.quality.length;
  view.setReachability(map, state.X_WS ?? new THREE.Matrix4());
}
listMaps().then(() => params.get("map") && showMap(params.get("map")));  // ?map=FILE: at once
setInterval(listMaps, kMapsRefreshMs);

// --- the page's interface for tests and `afford snapshot` ----------------------------------------
function median(xs) {
  if (!xs.length) return null;
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)];
}

function stats() {
  const hyps = state.drawn?.hypotheses?.hypotheses ?? [];
  return {
    connected: conn.connected,
    clouds: state.clouds,
    fps: state.arrivals.length > 1
      ? (state.arrivals.length - 1) / ((state.arrivals.at(-1) - state.arrivals[0]) / 1000) : 0,
    latencyMedianMs: median(state.latencies),
    stampLatencyMedianMs: median(state.stampLatencies),
    latencySamples: state.latencies.length,
    cloudsSkipped: conn.skipped,
    framesDrawn: state.framesDrawn,
    colorings: state.colorings,
    primitives: state.drawn?.primitives.primitives.length ?? 0,
    hypotheses: hyps.map((h) => ({
      id: h.id, affordance: h.affordance, end_effector: h.end_effector, reachable: h.reachable,
      primitive_id: h.primitive_id, verification: h.verification,
    })),
    robot: !!state.robotShown,
    ghosts: state.ghosts.length,
    maps: (state.maps ?? []).map((m) => m.file),
    mapCells: state.mapShown ? state.mapCells ?? 0 : 0,
    selected: state.selected,
  };
}

window.afford = {
  stats,
  // The last cloud's costs in the page (ms): decode (CDR), finite (compaction), segments (the
  // worker's colouring), render (the draw call; with a software renderer the largest).
  timing: () => ({ ...timing, decode: conn.decodeMs, render: view.renderMs }),
  project: (p_W) => view.project(p_W),
  pixel: (x, y) => view.pixel(x, y),
  select,
  showMap,
  setView: (name) => view.setView(name, state.X_WC),
  show: (layer, visible) => view.show(layer, visible),
  countPixels: (rgb, tol) => view.countPixels(rgb, tol),
  highlightRgb: kHighlightColor.map((c) => Math.round(c * 255)),
  rendered: () => new Promise((resolve) => view.afterRender(resolve)),
};
