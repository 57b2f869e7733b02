// bench/viewer_latency.sh's page: opens afford-viewer's page in headless Chromium for SECONDS and
// prints what the page measured, as one JSON line: clouds drawn and skipped, their rate, and the
// latency medians (from the viewer's DDS reception, and from the cloud's stamp) over the last 100.
//   node latency.mjs URL SECONDS [WIDTHxHEIGHT]
import { openPage } from "./browser.mjs";

const [url, seconds, size = "1280x800"] = process.argv.slice(2);
const [width, height] = size.split("x").map(Number);
const { browser, page } = await openPage(url, { width, height, connectTimeoutMs: 30000 });
try {
  await new Promise((r) => setTimeout(r, Number(seconds) * 1000));  // the measurement's length
  const s = await page.evaluate(() => window.afford.stats());
  const t = await page.evaluate(() => window.afford.timing());
  console.log(JSON.stringify({
    clouds: s.clouds, skipped: s.cloudsSkipped, fps: s.fps, latency_median_ms: s.latencyMedianMs,
    stamp_latency_median_ms: s.stampLatencyMedianMs, samples: s.latencySamples, timing_ms: t,
    errors: page.afford_errors,
  }));
} finally {
  await browser.close();
}
