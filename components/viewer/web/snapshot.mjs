// `afford snapshot`'s worker: opens afford-viewer's page in headless Chromium, waits until it has
// drawn what the view needs, and writes the 3D view to a PNG.
//   node snapshot.mjs URL VIEW OUT.png TIMEOUT_S [--size WxH] [--source memory|perception]
//     [--need robot,ghosts,reachable,verified] [--settle-ms MS] [--only AFFORDANCE[:EEF],...]
//     [--hide LAYER,...] [--panel]: the whole page, with its side panel (components, statechart,
//     verification results, hypotheses)
//     [--at-end]: once ready, wait until the viewer goes away (its scenario ended) and take the
//     page's last state
import { openPage, waitFor } from "./browser.mjs";

const [url, view, out, timeoutS, ...rest] = process.argv.slice(2);
const opt = (name) => {
  const i = rest.indexOf(name);
  return i >= 0 ? rest[i + 1] : undefined;
};
const need = (opt("--need") ?? "").split(",").filter(Boolean);
const settleMs = Number(opt("--settle-ms") ?? "1500");
const atEnd = rest.includes("--at-end");
const [width, height] = (opt("--size") ?? "1280x800").split("x").map(Number);

const u = new URL(url);
u.searchParams.set("view", view);
const panel = rest.includes("--panel");
if (!panel) u.searchParams.set("snapshot", "1");
for (const p of ["source", "only", "hide"]) if (opt(`--${p}`)) u.searchParams.set(p, opt(`--${p}`));

const ready = (s) =>
  s.framesDrawn > 0 && s.clouds > 0 &&
  need.every((n) => (n === "robot" ? s.robot : n === "ghosts" ? s.ghosts > 0 :
    n === "reachable" ? s.hypotheses.some((h) => h.reachable) :
    n === "verified" ? s.hypotheses.some((h) => h.verification === "verified" || h.verification === "rejected") : true));

const { browser, page } = await openPage(u.toString(), { width, height, connectTimeoutMs: Number(timeoutS) * 1000 });
try {
  await waitFor(page, ready, Number(timeoutS) * 1000,
    (s) => console.error(`snapshot: waiting for the page (${JSON.stringify(s && {
      clouds: s.clouds, frames: s.framesDrawn, hypotheses: s.hypotheses.length, robot: s.robot, ghosts: s.ghosts })})`));
  if (atEnd) {
    console.error("snapshot: ready; waiting for the scenario to end");
    await waitFor(page, (s) => !s.connected, Number(timeoutS) * 1000);
  }
  // The view is framed on what the first frame drew; frame it again on the latest, then let it settle.
  await page.evaluate((v) => window.afford.setView(v), view);
  await new Promise((r) => setTimeout(r, settleMs));
  await page.evaluate(() => window.afford.rendered());
  if (panel) await page.screenshot({ path: out });
  else await (await page.$("#view")).screenshot({ path: out });
  const s = await page.evaluate(() => window.afford.stats());
  console.log(JSON.stringify({ out, view, clouds: s.clouds, primitives: s.primitives,
    hypotheses: s.hypotheses.length, robot: s.robot, ghosts: s.ghosts, errors: page.afford_errors }));
} finally {
  await browser.close();
}
