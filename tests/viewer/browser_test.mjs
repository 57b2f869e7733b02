// The viewer's page in a real browser (headless Chromium) while the staircase scene's perception
// runs (tests/viewer/browser_test.sh): the canvas shows the affordances' colours where the scene's
// known surfaces are, the hypothesis list is the one afford-affordances published, a click
// highlights one, and the page logs no error. Prints the page's cloud rate and latency.
//   node browser_test.mjs URL EXPECTED_PAIRS_JSON TIMEOUT_S
import { createRequire } from "node:module";

const web = process.env.AFFORD_VIEWER_WEB;
const { openPage, waitFor } = await import(`${web}/browser.mjs`);
createRequire(`${web}/package.json`);

const [url, expectedJson, timeoutS] = process.argv.slice(2);
const expectedPairs = new Set(JSON.parse(expectedJson));
const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures.push(what);
};

// The staircase scene (components/sim/scenes/staircase.yaml), world frame: points of the first
// three treads (support), the right handrail's axis (inclined: grasp) and the top post's (vertical:
// hold).
const kTread = [[1.2, -0.25, 0.17], [1.42, -0.25, 0.34], [1.7, -0.25, 0.51], [1.42, 0.1, 0.34]];
const axisPoints = (c, dir, half, n) =>
  Array.from({ length: n }, (_, i) => c.map((x, k) => x + dir[k] * (-half + (2 * half * i) / (n - 1))));
const pitch = (58.74 * Math.PI) / 180;
const kHandrail = axisPoints([1.4, -0.45, 1.313], [Math.sin(pitch), 0, Math.cos(pitch)], 0.65, 27);
const kPost = axisPoints([1.98, -0.45, 1.1725], [0, 0, 1], 0.47, 20);

// Colour classes of Table 1's affordances as drawn (lit, translucent over the cloud and over what
// is behind them, so washed out): which channel leads.
const classes = {
  support: ([r, g, b]) => g > r + 30 && g > b + 15,
  grasp: ([r, g, b]) => r > g + 20 && g > b + 20,
  hold: ([r, g, b]) => b > g + 15 && r > g + 5,
};

// Does some pixel within 8 px of a projected point of `points` show `cls` (a thin cylinder's
// silhouette is ~20 px wide here, and perception's fit is off the truth by up to a centimetre)?
// Returns [hits, probed].
async function colourAt(page, points, cls) {
  return page.evaluate((points, clsSrc) => {
    const cls = eval(clsSrc);
    const c = document.getElementById("view");
    let hits = 0, probed = 0;
    for (const p of points) {
      const q = window.afford.project(p);
      if (!q || q.x < 8 || q.y < 8 || q.x > c.clientWidth - 9 || q.y > c.clientHeight - 9) continue;
      ++probed;
      let hit = false;
      for (let dx = -8; dx <= 8 && !hit; dx += 4)
        for (let dy = -8; dy <= 8 && !hit; dy += 4) hit = cls(window.afford.pixel(q.x + dx, q.y + dy));
      if (hit) ++hits;
    }
    return [hits, probed];
  }, points, cls.toString());
}

const { browser, page } = await openPage(`${url}?view=camera`, { width: 1024, height: 640 });
try {
  const stats = await waitFor(page, (s) => s.framesDrawn >= 3 && s.hypotheses.length > 0 && s.robot &&
    s.latencySamples >= 20, Number(timeoutS) * 1000, (s) => console.log(`waiting: ${JSON.stringify(s && {
      clouds: s.clouds, frames: s.framesDrawn, hypotheses: s.hypotheses.length, robot: s.robot })}`));
  console.log(`page: ${stats.clouds} clouds at ${stats.fps.toFixed(1)} Hz, latency median ` +
    `${stats.latencyMedianMs} ms over ${stats.latencySamples}, ${stats.primitives} primitives, ` +
    `${stats.hypotheses.length} hypotheses`);
  await page.evaluate(() => window.afford.setView("camera"));
  await page.evaluate(() => window.afford.rendered());

  // The canvas: the affordances' colours where the scene's surfaces are.
  for (const [name, points, cls] of [["support", kTread, "support"], ["grasp", kHandrail, "grasp"],
    ["hold", kPost, "hold"]]) {
    const [hits, probed] = await colourAt(page, points, classes[cls]);
    check(probed > 0 && hits > 0, `${name} colour on the scene's ${name === "support" ? "treads" :
      name === "grasp" ? "right handrail" : "top post"}: ${hits} of ${probed} projected points`);
  }
  // ... and from what the page drew: with the cloud and the primitives hidden, not there.
  await page.evaluate(() => { window.afford.show("cloud", false); window.afford.show("primitives", false); });
  await page.evaluate(() => window.afford.rendered());
  const [bare] = await colourAt(page, kTread, classes.support);
  check(bare === 0, `without the cloud and the primitives the tread is not green (${bare} hits)`);
  await page.evaluate(() => { window.afford.show("cloud", true); window.afford.show("primitives", true); });

  // The list: one row per hypothesis, with the (affordance, end effector) pairs published on DDS.
  // Read in one evaluation: a frame drawn between two reads would redraw the list.
  const [rows, now] = await page.evaluate(() => [[...document.querySelectorAll("#hypotheses li")].map((l) =>
    ({ id: Number(l.dataset.hypothesisId), text: l.textContent, selected: l.classList.contains("selected") })),
  window.afford.stats()]);
  check(rows.length === now.hypotheses.length, `the list has a row per hypothesis (${rows.length})`);
  const pairs = new Set(now.hypotheses.map((h) => `${h.affordance}/${h.end_effector}`));
  check([...expectedPairs].every((p) => pairs.has(p)) && [...pairs].every((p) => expectedPairs.has(p)),
    `the list's affordances are afford-affordances' (${[...pairs].sort().join(", ")})`);
  check(now.hypotheses.every((h) => rows.some((r) => r.id === h.id && r.text.includes(h.affordance) &&
    r.text.includes(h.end_effector))), "each row names its hypothesis' affordance and end effector");

  // A click highlights one: the row is marked and its surface drawn in the highlight colour.
  const rgb = await page.evaluate(() => window.afford.highlightRgb);
  const before = await page.evaluate((rgb) => window.afford.countPixels(rgb, 12), rgb);
  const target = now.hypotheses.find((h) => h.affordance === "grasp") ?? now.hypotheses[0];
  if (!target) throw new Error("no hypothesis drawn to click");
  // The list is redrawn with each frame: the click goes to the row there is now.
  const colorings = (await page.evaluate(() => window.afford.stats())).colorings;
  await page.$eval(`#hypotheses li[data-hypothesis-id="${target.id}"]`, (row) => row.click());
  await waitFor(page, (s) => s.colorings > colorings, Number(timeoutS) * 1000);  // its points too
  await page.evaluate(() => window.afford.rendered());
  const after = await page.evaluate((rgb) => window.afford.countPixels(rgb, 12), rgb);
  const sel = await page.evaluate(() => window.afford.stats().selected);
  const marked = await page.$$eval("#hypotheses li.selected", (ls) => ls.map((l) => Number(l.dataset.hypothesisId)));
  check(sel === target.id && marked.length === 1 && marked[0] === target.id,
    `a click on #${target.id} (${target.affordance}) selects it and marks its row (selected ${sel}, ` +
    `rows marked [${marked}])`);
  check(before === 0 && after > 50, `its surface is highlighted: ${before} -> ${after} highlight pixels`);

  check(page.afford_errors.length === 0, `no console errors (${page.afford_errors.join("; ") || "none"})`);
  console.log(JSON.stringify({ latency_median_ms: now.latencyMedianMs, fps: now.fps, clouds: now.clouds }));
} catch (e) {
  failures.push(e.message);
  console.log(`FAIL ${e.message}`);
} finally {
  await browser.close();
}
process.exit(failures.length ? 1 : 0);
