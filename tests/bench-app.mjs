// `cargo xtask bench app`: load timings of the release build and, optionally, the Figure 1 preset at
// full scale (or another preset) on the worker pool, in Debian's headless Chromium.
// Usage: node tests/bench-app.mjs URL [--preset=NAME]
import { chromium } from 'playwright-core';

const [url, ...flags] = process.argv.slice(2);
const preset = flags.find((f) => f.startsWith('--preset='))?.slice('--preset='.length);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
});
const out = {};
try {
  // Three cold loads (fresh context: no cache, no service worker); report the median.
  const loads = [];
  for (let i = 0; i < 3; i++) {
    const context = await browser.newContext({ viewport: { width: 1100, height: 1400 } });
    const page = await context.newPage();
    await page.goto(url);
    // Interactive: the default week has been simulated and its table is on the page.
    await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
    const t = await page.evaluate(() => ({
      paint: performance.getEntriesByName('first-contentful-paint')[0]?.startTime ?? NaN,
      interactive: performance.now(),
    }));
    loads.push(t);
    await context.close();
  }
  const median = (xs) => xs.sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  out.first_contentful_paint_ms = median(loads.map((l) => l.paint));
  out.interactive_ms = median(loads.map((l) => l.interactive));

  if (preset) {
    const context = await browser.newContext({ viewport: { width: 1100, height: 1400 } });
    const page = await context.newPage();
    await page.goto(`${url}#page=experiments`);
    await page.waitForSelector('#exp-form');
    await page.selectOption('#exp-preset', preset);
    out.preset = preset;
    out.workers = await page.evaluate(() => Math.min(8, Math.max(1, navigator.hardwareConcurrency || 1)));
    const started = Date.now();
    await page.click('#exp-start');
    await page.waitForSelector('#exp-results tbody tr', { timeout: 3_600_000 });
    out.wall_s = (Date.now() - started) / 1000;
    const records = await page.evaluate(async () => {
      const rows = [...document.querySelectorAll('#exp-results tbody tr')];
      return rows.map((r) => Number(r.querySelector('td:nth-child(3)')?.textContent ?? 0)).reduce((a, b) => a + b, 0);
    });
    out.evaluated_weeks = records;
    out.ms_per_week = (1000 * out.wall_s) / records;
    out.status = await page.$eval('#exp-status', (e) => e.textContent);
    await context.close();
  }
} finally {
  await browser.close();
}
console.log(JSON.stringify(out, null, 2));
