// Headless Chromium (Debian's `chromium`, driven by puppeteer-core) on afford-viewer's page: what
// `afford snapshot` and the browser test share. Nothing is fetched from the internet.
import puppeteer from "puppeteer-core";
import { existsSync } from "node:fs";

// Where Debian and other distributions put Chromium; $AFFORD_CHROMIUM first.
const kChromiumPaths = ["/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"];

export function chromiumPath() {
  const found = [process.env.AFFORD_CHROMIUM, ...kChromiumPaths].find((p) => p && existsSync(p));
  if (!found) throw new Error("no Chromium found (apt install chromium, or set AFFORD_CHROMIUM)");
  return found;
}

// A page of width x height CSS pixels on url (retried for connectTimeoutMs while nothing listens);
// errors (console errors, uncaught exceptions, failed requests) are collected in page.afford_errors.
export async function openPage(url, { width = 1280, height = 800, connectTimeoutMs = 0 } = {}) {
  const browser = await puppeteer.launch({
    executablePath: chromiumPath(),
    headless: true,
    // WebGL without a GPU: SwiftShader, Chromium's software renderer.
    args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
      "--disable-dev-shm-usage", "--no-first-run", `--window-size=${width},${height}`],
  });
  const page = await browser.newPage();
  page.afford_errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") page.afford_errors.push(`console: ${m.text()}`);
  });
  page.on("pageerror", (e) => page.afford_errors.push(`exception: ${e.message}`));
  page.on("requestfailed", (r) => page.afford_errors.push(`request failed: ${r.url()}`));
  await page.setViewport({ width, height });
  // A viewer that a scenario is still starting may not listen yet: try again for a while.
  const deadline = Date.now() + connectTimeoutMs;
  for (;;) {
    try {
      await page.goto(url, { waitUntil: "load" });
      break;
    } catch (e) {
      if (Date.now() > deadline) {
        await browser.close();
        throw new Error(`cannot open ${url}: ${e.message}`);
      }
      await new Promise((r) => setTimeout(r, 500));
    }
  }
  page.afford_errors.length = 0;  // the failed tries' "connection refused"
  return { browser, page };
}

// Polls the page's afford.stats() until ready(stats) holds; throws with the last stats after
// timeoutMs. onProgress(stats) every few seconds, for long waits.
export async function waitFor(page, ready, timeoutMs, onProgress = () => {}) {
  const t0 = Date.now();
  let last = null, lastReport = t0;
  while (Date.now() - t0 < timeoutMs) {
    last = await page.evaluate(() => window.afford?.stats() ?? null);
    if (last && ready(last)) return last;
    if (Date.now() - lastReport > 5000) {
      onProgress(last);
      lastReport = Date.now();
    }
    await new Promise((r) => setTimeout(r, 200));
  }
  throw new Error(`timed out after ${timeoutMs / 1000} s; the page had ${JSON.stringify(last)}`);
}
