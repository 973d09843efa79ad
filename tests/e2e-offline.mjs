// Offline right after the first visit: node tests/e2e-offline.mjs URL [ARTIFACT_DIR]
// One visit online, until the service worker is active (its install stored the whole build), then
// the network goes off and the page is reloaded: the week explorer runs its week (PSC-ANN with the
// shipped model from the cache, also for a cluster not shown online), Train trains a
// small network in the Web Worker and the Experiments page runs the `smoke` preset on the worker
// pool, all without a network. Also fails when the worker logs wasm-bindgen's "deprecated
// parameters for the initialization function" (the init must get the options object).
// Exits non-zero on any failure or page error.
import { join } from 'node:path';
import { checker, cliArgs, failedWith, finish, launch } from './harness.mjs';

const { url, artifacts } = cliArgs('e2e-offline.mjs');

const { problems, check } = checker();

const browser = await launch();
const context = await browser.newContext({ viewport: { width: 1100, height: 1400 } });
const page = await context.newPage();
const pageErrors = [];
const deprecations = [];
page.on('pageerror', (e) => pageErrors.push(e.message));
// The page's and its dedicated workers' console (playwright reports both on the page).
page.on('console', (m) => {
  if (m.type() === 'error') pageErrors.push(`console: ${m.text()}`);
  if (/deprecated parameters/i.test(m.text())) deprecations.push(m.text());
});
let offline = false;
const failedOffline = [];
page.on('requestfailed', (r) => {
  if (offline) failedOffline.push(`${r.failure()?.errorText} ${r.url()}`);
});

/** The results table's rows as {method, cost}. */
const readTable = () =>
  page.$$eval('#results tbody tr', (rows) =>
    rows.map((tr) => ({ method: tr.dataset.method, cost: Number(tr.querySelector('.cost')?.textContent) })),
  );

const checkWeek = async (label) => {
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  const rows = await readTable();
  for (const m of ['conventional', 'psc', 'optimal']) {
    const row = rows.find((r) => r.method === m);
    check(row && row.cost > 0 && Number.isFinite(row.cost), `${label}: ${m} weekly cost ${row?.cost} €`);
  }
};

/** PSC-ANN's row, which comes after the first run once its model has been fetched. */
const checkAnn = async (label) => {
  await page.waitForSelector('#results tbody tr[data-method="psc-ann"]', { timeout: 30_000 }).catch(() => {});
  const row = (await readTable()).find((r) => r.method === 'psc-ann');
  check(row && row.cost > 0 && Number.isFinite(row.cost), `${label}: psc-ann weekly cost ${row?.cost} € (its shipped model)`);
};

try {
  // The first visit: the week explorer runs its week, the service worker installs.
  await page.goto(url, { waitUntil: 'load' });
  await checkWeek('first visit');
  // `ready` resolves once a worker is active, i.e. after its install (the precache) succeeded.
  const sw = await page.evaluate(async () => {
    const reg = await navigator.serviceWorker.ready;
    const names = await caches.keys();
    const urls = [];
    for (const n of names) urls.push(...(await (await caches.open(n)).keys()).map((r) => r.url));
    return { state: reg.active?.state, names, urls };
  });
  const cached = (pattern) => sw.urls.some((u) => pattern.test(u));
  console.log(`service worker ${sw.state}, caches ${sw.names.join(', ')}: ${sw.urls.length} files`);
  check(sw.state === 'activated' || sw.state === 'activating', `the service worker is active (${sw.state})`);
  check(cached(/\/index\.html$/), 'index.html is precached');
  check(cached(/\/psc-app-[0-9a-f]+_bg\.wasm$/) && cached(/\/psc-app-[0-9a-f]+\.js$/), "the app's hashed wasm and JS are precached");
  check(cached(/\/psc-worker_loader\.js$/) && cached(/\/psc-worker\.js$/) && cached(/\/psc-worker_bg\.wasm$/), "the Web Worker's loader, JS and wasm are precached");
  check(cached(/\.css$/), 'the style sheet is precached');
  const models = ['25', '50', '80'].filter((c) => cached(new RegExp(`/models/psc-ann-c${c}\\.json$`)));
  check(models.length === 3, `the shipped models of all three clusters are precached (${models.join(', ') || 'none'})`);

  // Offline right away: reload, the week explorer runs its week from the cache.
  await context.setOffline(true);
  offline = true;
  check(await page.evaluate(() => !navigator.onLine), 'the browser is offline');
  await page.reload({ waitUntil: 'load' });
  await checkWeek('offline reload');
  await checkAnn('offline reload');
  // A cluster the page never showed online: its model comes from the precache.
  await page.selectOption('#cluster', '25');
  await page.waitForFunction(() => /cluster 25/.test(document.querySelector('#results caption')?.textContent ?? ''), null, { timeout: 60_000 });
  await checkAnn('offline, cluster 25');
  await page.screenshot({ path: join(artifacts, 'offline-week.png'), fullPage: true });

  // Train, offline: a small network in the Web Worker.
  await page.click('#nav-train');
  await page.waitForSelector('#train-form');
  await page.fill('#train-weeks', '1, 2');
  await page.dispatchEvent('#train-weeks', 'change');
  for (const [id, v] of [['#train-layers', '2'], ['#train-neurons', '16'], ['#train-epochs', '2']]) {
    await page.fill(id, v);
    await page.dispatchEvent(id, 'change');
  }
  await page.click('#train-start');
  await page.waitForFunction(() => /^Trained/.test(document.querySelector('#train-status')?.textContent ?? ''), null, { timeout: 120_000 });
  check(true, `offline: ${await page.$eval('#train-status', (e) => e.textContent)}`);

  // Experiments, offline: the smoke preset on the worker pool.
  await page.click('#nav-experiments');
  await page.waitForSelector('#exp-form');
  await page.selectOption('#exp-preset', 'smoke');
  await page.click('#exp-start');
  await page.waitForSelector('#exp-results tbody tr', { timeout: 240_000 });
  const methods = await page.$$eval('#exp-results tbody tr', (rows) => rows.map((r) => r.dataset.method));
  check(['conventional', 'psc', 'optimal', 'psc-ann'].every((m) => methods.includes(m)), `offline: the smoke experiment ran (${methods})`);
  await page.screenshot({ path: join(artifacts, 'offline-experiments.png'), fullPage: true });
} catch (e) {
  await failedWith(check, e, page, join(artifacts, 'offline-failure.png'));
} finally {
  await browser.close();
}

check(failedOffline.length === 0, `no request failed offline ${failedOffline.join(', ')}`);
check(deprecations.length === 0, `no deprecation warning from wasm-bindgen's init ${deprecations.join(' | ')}`);
check(pageErrors.length === 0, `no page errors ${pageErrors.length ? JSON.stringify(pageErrors) : ''}`);
finish('e2e-offline', problems);
