// `cargo xtask bench app`: load timings of the release build and, optionally, the Figure 1 preset at
// full scale (or another preset) on the worker pool, in Debian's headless Chromium, with the
// workers' time split into optimal weeks, trainings and evaluations (from the page's status line,
// which the app writes from what its workers measured). The machine's load is printed with it.
// Usage: node tests/bench-app.mjs URL [--preset=NAME]
import { chromium } from 'playwright-core';
import { loadavg } from 'node:os';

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
    // A change of week: from the select to the table of the new week (debounce included).
    const weeks = await page.$$eval('#week option', (os) => os.map((o) => o.value));
    const current = await page.$eval('#week', (e) => e.value);
    const week = weeks.filter((w) => w !== current)[(1 + i) * 3 % (weeks.length - 1)];
    const changed = await page.evaluate(() => performance.now());
    await page.selectOption('#week', week);
    await page.waitForFunction((w) => new RegExp(`, week ${w}\\b`).test(document.querySelector('#results caption')?.textContent ?? ''), week, { timeout: 60_000 });
    t.change = (await page.evaluate(() => performance.now())) - changed;
    // Pinning that week: from the click to the comparison table (the pinned run is the current one).
    const pinned = await page.evaluate(() => performance.now());
    await page.click('#pin');
    await page.waitForSelector('#compare tbody tr', { timeout: 60_000 });
    t.pin = (await page.evaluate(() => performance.now())) - pinned;
    loads.push(t);
    await context.close();
  }
  const median = (xs) => xs.sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  out.first_contentful_paint_ms = median(loads.map((l) => l.paint));
  out.interactive_ms = median(loads.map((l) => l.interactive));
  out.week_change_ms = median(loads.map((l) => l.change));
  out.pin_ms = median(loads.map((l) => l.pin));

  if (preset) {
    const context = await browser.newContext({ viewport: { width: 1100, height: 1400 } });
    const page = await context.newPage();
    await page.goto(`${url}#page=experiments`);
    await page.waitForSelector('#exp-form');
    await page.selectOption('#exp-preset', preset);
    out.preset = preset;
    out.workers = await page.evaluate(() => Math.min(8, Math.max(1, navigator.hardwareConcurrency || 1)));
    out.load_average_before = loadavg().map((l) => Number(l.toFixed(2)));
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
    out.split = workerSplit(out.status);
    out.load_average = loadavg().map((l) => Number(l.toFixed(2)));
    await context.close();
  }
} finally {
  await browser.close();
}
console.log(JSON.stringify(out, null, 2));
if (out.split) console.log(`\n${splitTable(out)}`);

/** "1 min 05 s" or "12 s" or "4.2 s" (the app's `format_seconds`) in seconds. */
function seconds(text) {
  const m = /^(?:(\d+) min )?([\d.]+) s$/.exec(text.trim());
  return m ? 60 * Number(m[1] ?? 0) + Number(m[2]) : NaN;
}

/** The status line's "Worker time 3 min 35 s: optimal weeks 60.1 s (1278), trainings …" as numbers. */
function workerSplit(status) {
  const m = /Worker time ([^:]+): optimal weeks ([\d.]+) s \((\d+)\), trainings ([\d.]+) s \((\d+)\), evaluations ([\d.]+) s \((\d+)\)/.exec(status);
  if (!m) return null;
  const kind = (s, n) => ({ seconds: Number(s), count: Number(n) });
  return {
    busy_s: seconds(m[1]),
    optimal_weeks: kind(m[2], m[3]),
    trainings: kind(m[4], m[5]),
    evaluations: kind(m[6], m[7]),
  };
}

/** The split as a Markdown table: each kind's time summed over the workers, per item and share. */
function splitTable(o) {
  const s = o.split;
  const rows = [
    ['optimal weeks (expert solves)', s.optimal_weeks],
    ['trainings', s.trainings],
    ['evaluations (test weeks controlled)', s.evaluations],
  ];
  const counted = rows.reduce((a, [, k]) => a + k.seconds, 0);
  const share = (x) => `${((100 * x) / s.busy_s).toFixed(0)} %`;
  const lines = [
    `${o.preset} on ${o.workers} worker(s): wall ${o.wall_s.toFixed(1)} s (click to table); load average (1, 5, 15 min) ${o.load_average_before.join(' ')} before, ${o.load_average.join(' ')} after`,
    '',
    '| what | summed over workers | count | per item | share of busy time |',
    '|---|---|---|---|---|',
    ...rows.map(([name, k]) => `| ${name} | ${k.seconds.toFixed(1)} s | ${k.count} | ${((1000 * k.seconds) / Math.max(k.count, 1)).toFixed(1)} ms | ${share(k.seconds)} |`),
    `| other (setup, training data, messages) | ${(s.busy_s - counted).toFixed(1)} s | | | ${share(s.busy_s - counted)} |`,
    `| workers busy (task posted to result) | ${s.busy_s.toFixed(1)} s | | | 100 % |`,
    `| workers idle (workers × wall − busy) | ${(o.workers * o.wall_s - s.busy_s).toFixed(1)} s | | | |`,
  ];
  return lines.join('\n');
}
