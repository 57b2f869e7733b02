// The side panel: connection and rate, components and their liveness, the statechart, the
// verification results, and the hypotheses as a list (a click selects one).
import { affordanceColor, css } from "./colors.js";

const kComponentStates = ["configuring", "active", "shutting down", "finished", "failed"];
// A component whose heartbeat is older than this is shown as silent (its lease is 1 s:
// docs/topics.md; a loaded PC can be late by a little).
const kSilentAfterMs = 3000;

const el = (tag, cls, text) => {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
};

export class Panel {
  constructor(root, onSelect) {
    this.root = root;
    this.onSelect = onSelect;
    this.components = new Map();  // name -> {status, seenMs}
    this.statecharts = new Map();
    this.results = [];
    for (const id of ["connection", "rate", "statechart", "hypotheses"])
      this[id] = root.querySelector(`#${id}`);
    setInterval(() => this.drawComponents(), 1000);
  }

  setConnection(text, ok) {
    this.connection.textContent = text;
    this.connection.className = ok ? "ok" : "bad";
  }

  setRate(stats) {
    const ms = (x) => (x === null ? "–" : `${x.toFixed(0)} ms`);
    this.rate.textContent =
      `cloud ${stats.fps.toFixed(1)} Hz, latency ${ms(stats.latencyMedianMs)} from the viewer, ` +
      `${ms(stats.stampLatencyMedianMs)} from its stamp (medians of ${stats.latencySamples}); ` +
      `${stats.clouds} drawn, ${stats.cloudsSkipped} skipped`;
  }

  componentStatus(s) {
    this.components.set(s.name, { status: s, seenMs: Date.now() });
    this.drawComponents();
  }

  drawComponents() {
    const rows = [...this.components.values()].sort((a, b) => a.status.name.localeCompare(b.status.name));
    const list = rows.map(({ status, seenMs }) => {
      const silent = Date.now() - seenMs > kSilentAfterMs && status.state < 3;
      const state = silent ? "silent" : kComponentStates[status.state] ?? String(status.state);
      const row = el("li", `component ${state.replace(" ", "-")}`);
      row.append(el("span", "name", status.name), el("span", "state", state));
      if (status.last_error) row.title = status.last_error;
      return row;
    });
    this.root.querySelector("#components").replaceChildren(...list);
  }

  statechartState(s) {
    this.statecharts.set(s.statechart, s);
    const rows = [...this.statecharts.values()].map((c) =>
      el("li", c.running ? "running" : "done",
        `${c.statechart}: ${c.active.length ? c.active[c.active.length - 1] : "–"}` +
        (c.last_event ? ` (after ${c.last_event})` : "")));
    this.statechart.replaceChildren(...rows);
  }

  verificationResult(r) {
    this.results.unshift(r);
    this.results.length = Math.min(this.results.length, 20);
    this.root.querySelector("#results").replaceChildren(...this.results.map((x) =>
      el("li", `result ${x.decision}`,
        `#${x.hypothesis_id} ${x.affordance} ${x.end_effector}: ${x.decision} (${x.reason}), ` +
        `peak ${x.peak_force_n.toFixed(1)} N`)));
  }

  // maps: [{file, end_effector, kind}] of /reachability/maps.json; shown: the file drawn or null.
  setMaps(maps, shown, onToggle) {
    this.root.querySelector("#maps").replaceChildren(...maps.map((m) => {
      const row = el("li", "map" + (m.file === shown ? " selected" : ""),
        m.error ? `${m.file}: ${m.error}` : `${m.end_effector} ${m.kind} · ${m.file.split("/").pop()}`);
      row.dataset.file = m.file;
      if (!m.error) row.addEventListener("click", () => onToggle(m.file === shown ? null : m.file));
      return row;
    }));
  }

  // hypotheses: afford::msg::AffordanceHypothesis[]; selected: the selected id or null.
  setHypotheses(hypotheses, selected) {
    // Redrawn only when it changed: a list rebuilt at the camera's rate could not be clicked.
    const signature = JSON.stringify([selected, hypotheses.map((h) =>
      [h.id, h.affordance, h.end_effector, h.reachable, h.best_stability.toFixed(2), h.verification])]);
    if (signature === this.hypothesesSignature) return;
    this.hypothesesSignature = signature;
    const rows = hypotheses.map((h) => {
      const row = el("li", "hypothesis" + (h.id === selected ? " selected" : "") + (h.reachable ? " reachable" : ""));
      row.dataset.hypothesisId = String(h.id);
      row.dataset.affordance = h.affordance;
      const swatch = el("span", "swatch");
      swatch.style.background = css(affordanceColor(h.affordance));
      row.append(swatch, el("span", "what", `#${h.id} ${h.affordance} · ${h.end_effector}`),
        el("span", "reach", h.reachable ? `reachable ${h.best_stability.toFixed(2)}` : "not reachable"));
      if (h.verification) row.append(el("span", `verification ${h.verification}`, h.verification));
      row.addEventListener("click", () => this.onSelect(h.id === selected ? null : h.id));
      return row;
    });
    this.hypotheses.replaceChildren(...rows);
  }
}
