// End-to-end test of the release build: node tests/e2e.mjs URL [ARTIFACT_DIR]
// Loads the page (served from dist/, usually under a sub-path), checks the week that runs at load,
// picks another week in the form, runs it, and checks that the costs table and all four plots appear
// (plot pixels in each method's colour). Saves screenshots. Exits non-zero on any failure or page error.
import { chromium } from 'playwright-core';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';

const url = process.argv[2];
const artifacts = process.argv[3] ?? 'tests/artifacts';
if (!url) {
  console.error('usage: node tests/e2e.mjs URL [ARTIFACT_DIR]');
  process.exit(2);
}
mkdirSync(artifacts, { recursive: true });

const CHARTS = ['chart-price', 'chart-outside', 'chart-storage', 'chart-modulation'];
const problems = [];
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) problems.push(what);
};

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
});
const page = await browser.newPage({ viewport: { width: 1100, height: 1400 } });
const pageErrors = [];
page.on('pageerror', (e) => pageErrors.push(e.message));
page.on('console', (m) => {
  if (m.type() === 'error') pageErrors.push(`console: ${m.text()}`);
});
const failedRequests = [];
page.on('response', (r) => {
  if (r.status() >= 400) failedRequests.push(`${r.status()} ${r.url()}`);
});

/** Rows of the results table as {method, cost, comfort, starts, color}. */
const readTable = () =>
  page.$$eval('#results tbody tr', (rows) =>
    rows.map((tr) => ({
      method: tr.dataset.method,
      cost: Number(tr.querySelector('.cost').textContent),
      comfort: Number(tr.querySelector('.comfort').textContent),
      starts: Number(tr.querySelector('.starts').textContent),
      color: tr.querySelector('.swatch').dataset.color,
    })),
  );

/** Per canvas: share of non-white pixels, and pixel counts near each given colour. */
const readCanvases = (colors) =>
  page.evaluate(
    ({ ids, colors }) => {
      const rgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
      const targets = colors.map(rgb);
      return ids.map((id) => {
        const c = document.getElementById(id);
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let ink = 0;
        const near = targets.map(() => 0);
        for (let i = 0; i < d.length; i += 4) {
          const [r, g, b] = [d[i], d[i + 1], d[i + 2]];
          if (r < 245 || g < 245 || b < 245) ink++;
          targets.forEach(([tr, tg, tb], k) => {
            if (Math.abs(r - tr) + Math.abs(g - tg) + Math.abs(b - tb) < 40) near[k]++;
          });
        }
        return { id, ink: ink / (c.width * c.height), near };
      });
    },
    { ids: CHARTS, colors },
  );

const checkWeek = async (label) => {
  const rows = await readTable();
  check(rows.length >= 2, `${label}: results table has a row per method (${rows.map((r) => r.method)})`);
  for (const m of ['conventional', 'psc']) {
    const row = rows.find((r) => r.method === m);
    check(row && row.cost > 0 && Number.isFinite(row.cost), `${label}: ${m} weekly cost ${row?.cost} €`);
    check(row && row.comfort >= 0 && Number.isInteger(row.starts), `${label}: ${m} comfort ${row?.comfort} K·h, ${row?.starts} starts`);
  }
  const canvases = await readCanvases(rows.map((r) => r.color));
  for (const c of canvases) {
    check(c.ink > 0.02, `${label}: ${c.id} has a plot (${(100 * c.ink).toFixed(1)} % ink)`);
  }
  for (const id of ['chart-storage', 'chart-modulation']) {
    const c = canvases.find((x) => x.id === id);
    rows.forEach((r, k) =>
      check(c.near[k] > 100, `${label}: ${id} shows ${r.method} (${c.near[k]} px in ${r.color})`),
    );
  }
  return rows;
};

try {
  const t0 = Date.now();
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  console.log(`page ran its first week ${Date.now() - t0} ms after navigation`);
  const first = await checkWeek('initial week');
  await page.screenshot({ path: join(artifacts, 'week-initial.png'), fullPage: true });

  // Pick another week in the form and run it.
  await page.selectOption('#cluster', '80');
  await page.selectOption('#building', '3');
  await page.selectOption('#week', '40');
  await page.click('#run');
  await page.waitForFunction(
    () => /cluster 80 .*building 3, week 40/.test(document.querySelector('#results caption')?.textContent ?? ''),
    null,
    { timeout: 30_000 },
  );
  const second = await checkWeek('cluster 80, building 3, week 40');
  const cost = (rows, m) => rows.find((r) => r.method === m)?.cost;
  check(cost(first, 'conventional') !== cost(second, 'conventional'), 'another week gives other costs');
  check(
    page.url().includes('cluster=80&building=3&week=40'),
    `settings are in the URL (${new URL(page.url()).hash})`,
  );
  await page.screenshot({ path: join(artifacts, 'week.png'), fullPage: true });

  // A link with settings reproduces them.
  const link = new URL(url);
  link.hash = 'cluster=25&building=0&week=1';
  await page.goto(link.href);
  await page.reload();
  await page.waitForFunction(
    () => /cluster 25 .*training building, week 1$/.test(document.querySelector('#results caption')?.textContent ?? ''),
    null,
    { timeout: 30_000 },
  );
  const selected = await page.$eval('#cluster', (s) => s.value);
  check(selected === '25', `the form shows the linked cluster (${selected})`);
} catch (e) {
  problems.push(`exception: ${e.message}`);
  console.log(`FAIL ${e.stack}`);
  await page.screenshot({ path: join(artifacts, 'failure.png'), fullPage: true }).catch(() => {});
} finally {
  await browser.close();
}

check(pageErrors.length === 0, `no page errors ${pageErrors.length ? JSON.stringify(pageErrors) : ''}`);
check(failedRequests.length === 0, `no failed requests ${failedRequests.join(', ')}`);
console.log(`screenshots in ${artifacts}/`);
if (problems.length) {
  console.error(`e2e: ${problems.length} problem(s)`);
  process.exit(1);
}
console.log('e2e: all checks passed');
