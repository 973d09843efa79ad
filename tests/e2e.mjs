// End-to-end test of the release build: node tests/e2e.mjs URL [ARTIFACT_DIR]
// Loads the page (served from dist/, usually under a sub-path), checks the week that runs at load,
// picks another week and tariff in the form, runs it, and checks that the costs table and all five
// plots appear (plot pixels in each method's colour); follows the navigation to every page (keyboard
// too), imports a good and a bad week CSV and price exports on the Data page (a week of them priced
// by the week explorer's tariff, a too short one refused), edits the building (both kept across a
// reload, then reset). Runs axe-core on every page (and the week explorer at a tablet size), and
// works the navigation and the Run/Start/Cancel buttons with the keyboard.
// Saves a screenshot of each page and axe's results. Exits non-zero on any failure or page error.
import { readFileSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join } from 'node:path';
import { checker, cliArgs, failedWith, finish, launch, pageErrorsOf } from './harness.mjs';

/** axe-core from node_modules (package.json pins its version). */
const AXE_PATH = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
/** The WCAG 2.0–2.2 level A and AA rules; best practices run too but only inform. */
const WCAG_TAGS = ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa', 'wcag22aa'];

const { url, artifacts } = cliArgs('e2e.mjs');

/** A week CSV in the project's format: 336 half-hours of January 2018 (no clock change). */
const weekCsv = () => {
  const rows = ['time,price_ct_kwh,t_out_c,q_heat_w,p_el_w'];
  const t0 = Date.UTC(2018, 0, 8);
  for (let i = 0; i < 336; i++) {
    const t = new Date(t0 + i * 1800_000).toISOString().slice(0, 16);
    const price = (30 + 12 * Math.sin((2 * Math.PI * i) / 48)).toFixed(2);
    const tout = (1 + 4 * Math.sin((2 * Math.PI * (i - 12)) / 48)).toFixed(1);
    const q = (9000 - 400 * Number(tout)).toFixed(0);
    rows.push(`${t},${price},${tout},${q}.0,1500.0`);
  }
  return rows.join('\n') + '\n';
};

/** An ENTSO-E day-ahead export: 21 days of hourly prices from Friday 1 January 2021 (CET, no clock
 * change), which hold weeks 1–3 of 2021 (the week explorer's week when they are used is one of them). */
const entsoeCsv = () => {
  const rows = ['"MTU (CET/CEST)","Day-ahead Price [EUR/MWh]","Currency"'];
  const fmt = (ms) => {
    const d = new Date(ms);
    const p = (n) => String(n).padStart(2, '0');
    return `${p(d.getUTCDate())}.${p(d.getUTCMonth() + 1)}.${d.getUTCFullYear()} ${p(d.getUTCHours())}:00`;
  };
  const t0 = Date.UTC(2021, 0, 1);
  for (let h = 0; h < 21 * 24; h++) {
    // Cheap nights, dear evenings: 10–130 €/MWh.
    const price = (70 - 60 * Math.cos((2 * Math.PI * (h - 6)) / 24)).toFixed(2);
    rows.push(`"${fmt(t0 + h * 3600_000)} - ${fmt(t0 + (h + 1) * 3600_000)}","${price}",""`);
  }
  return rows.join('\n') + '\n';
};

const CHARTS = ['chart-price', 'chart-outside', 'chart-storage', 'chart-modulation', 'chart-demand'];
const { problems, check } = checker();

const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1100, height: 1400 } });
const pageErrors = pageErrorsOf(page);
const failedRequests = [];
page.on('response', (r) => {
  if (r.status() >= 400) failedRequests.push(`${r.status()} ${r.url()}`);
});

/** Rows of the results table as {method, cost, comfort, starts, tEnd, heatChange, hpSaving, charge, color}. */
const readTable = () =>
  page.$$eval('#results tbody tr', (rows) =>
    rows.map((tr) => ({
      method: tr.dataset.method,
      cost: Number(tr.querySelector('.cost').textContent),
      comfort: Number(tr.querySelector('.comfort').textContent),
      starts: Number(tr.querySelector('.starts').textContent),
      tEnd: Number(tr.querySelector('.t-end')?.textContent),
      heatChange: Number(tr.querySelector('.heat-change')?.textContent),
      hpSaving: tr.querySelector('.hp-saving')?.textContent ?? '',
      charge: tr.querySelector('.end-charge') ? Number(tr.querySelector('.end-charge').textContent) : null,
      color: tr.querySelector('.swatch').dataset.color,
    })),
  );

/** The header texts of a table. */
const readHeaders = (selector) => page.$$eval(`${selector} thead th`, (ths) => ths.map((th) => th.textContent.trim()));

/** Per canvas: share of non-white pixels, and pixel counts near each given colour. */
const readCanvases = (colors, ids = CHARTS) =>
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
    { ids, colors },
  );

/**
 * Runs axe-core on the page as it is; fails on a serious or critical violation of a WCAG 2 A/AA rule
 * (printing rule, impact, targets and help), lists the rest; writes the full results to
 * ARTIFACT_DIR/axe-NAME.json.
 */
const axeCheck = async (name) => {
  if (!(await page.evaluate(() => typeof window.axe === 'object'))) await page.addScriptTag({ path: AXE_PATH });
  const results = await page.evaluate(
    (tags) => window.axe.run(document, { runOnly: { type: 'tag', values: [...tags, 'best-practice'] } }),
    WCAG_TAGS,
  );
  writeFileSync(join(artifacts, `axe-${name}.json`), JSON.stringify(results, null, 2));
  const wcag = (v) => v.tags.some((t) => WCAG_TAGS.includes(t));
  const blocking = results.violations.filter((v) => wcag(v) && (v.impact === 'serious' || v.impact === 'critical'));
  for (const v of results.violations) {
    const level = blocking.includes(v) ? 'FAIL' : 'note';
    for (const n of v.nodes) console.log(`  axe ${level} ${name}: ${v.id} (${v.impact}) at ${n.target.join(' ')}: ${v.help} <${v.helpUrl}>`);
  }
  check(
    blocking.length === 0,
    `axe, ${name}: no serious or critical WCAG 2 A/AA violation (${blocking.map((v) => v.id).join(', ') || 'none'}; ${results.violations.length - blocking.length} other, ${results.passes.length} rules passed)`,
  );
};

/** The page fits the window's width (no sideways scrolling of the whole page). */
const fitsWidth = async (label) => {
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  check(overflow <= 0, `${label}: no horizontal scrolling at ${page.viewportSize().width} px (${Math.max(overflow, 0)} px too wide)`);
};

/** Presses Tab until `selector` has the focus (at most `max` times); the ids passed on the way. */
const tabTo = async (selector, max = 80) => {
  const passed = [];
  for (let i = 0; i < max; i++) {
    await page.keyboard.press('Tab');
    const here = await page.evaluate((sel) => {
      const a = document.activeElement;
      return { id: a?.id ?? '', hit: !!a && a.matches(sel) };
    }, selector);
    passed.push(here.id);
    if (here.hit) return passed;
  }
  throw new Error(`${selector} not reached with ${max} presses of Tab (passed ${passed.join(' ')})`);
};

const checkWeek = async (label) => {
  const rows = await readTable();
  check(rows.length >= 2, `${label}: results table has a row per method (${rows.map((r) => r.method)})`);
  for (const m of ['conventional', 'psc']) {
    const row = rows.find((r) => r.method === m);
    check(row && row.cost > 0 && Number.isFinite(row.cost), `${label}: ${m} weekly cost ${row?.cost} €`);
    check(row && row.comfort >= 0 && Number.isInteger(row.starts), `${label}: ${m} comfort ${row?.comfort} K·h, ${row?.starts} starts`);
    check(row && Number.isFinite(row.tEnd) && Number.isFinite(row.heatChange) && /^[+-]\d+\.\d %$/.test(row.hpSaving), `${label}: ${m} T_end ${row?.tEnd} °C, Δ stored heat ${row?.heatChange} kWh, HP saving vs. conventional ${row?.hpSaving}`);
  }
  const headers = await readHeaders('#results');
  check(['T_end (°C)', 'Δ stored heat (kWh)', 'saving vs. conventional', 'HP saving vs. conventional'].every((h) => headers.includes(h)), `${label}: the table shows T_end, the stored-heat change and the heat pump's saving (${headers.join(' | ')})`);
  const valued = /end of week valued\)?$/.test(await page.$eval('#results caption', (c) => c.textContent));
  check(headers.includes('End-of-week charge (€)') === valued && rows.every((r) => (r.charge !== null) === valued), `${label}: the end-of-week charge shows exactly when the stored heat is valued (${valued})`);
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

  // The scenario data ships once: in the page's wasm, not in the worker's (which the page hands its
  // copy when the worker is ready; Train and Experiments below run in workers).
  const wasmHas = (file, text) =>
    page.evaluate(async ({ file, text }) => {
      const bytes = new Uint8Array(await (await fetch(file)).arrayBuffer());
      const needle = new TextEncoder().encode(text);
      outer: for (let i = 0; i + needle.length <= bytes.length; i++) {
        for (let j = 0; j < needle.length; j++) if (bytes[i + j] !== needle[j]) continue outer;
        return true;
      }
      return false;
    }, { file, text });
  const pageWasm = await page.$eval('link[rel="preload"][href$="_bg.wasm"], link[href$="_bg.wasm"]', (l) => l.getAttribute('href'));
  const dwd = 'Quelle: Deutscher Wetterdienst';
  check(await wasmHas(pageWasm, dwd), `the page's wasm holds the scenario data (${pageWasm})`);
  check(!(await wasmHas('./psc-worker_bg.wasm', dwd)), "the worker's wasm does not hold it again");
  const first = await checkWeek('initial week');
  await page.screenshot({ path: join(artifacts, 'week-initial.png'), fullPage: true });

  // Pick another week in the form and run it.
  await page.selectOption('#cluster', '80');
  await page.selectOption('#building', '3');
  await page.selectOption('#week', '40');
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
  await axeCheck('week');

  // A link with settings reproduces them.
  const link = new URL(url);
  link.hash = 'cluster=25&building=0&week=1';
  await page.goto(link.href);
  await page.reload();
  await page.waitForFunction(
    () => /cluster 25 .*training building, week 1 \(/.test(document.querySelector('#results caption')?.textContent ?? ''),
    null,
    { timeout: 30_000 },
  );
  const selected = await page.$eval('#cluster', (s) => s.value);
  check(selected === '25', `the form shows the linked cluster (${selected})`);

  // Another tariff on the same week changes the costs, not the demand.
  const before = await readTable();
  await page.selectOption('#tariff', 'surcharges');
  await page.selectOption('#prices', '2015');
  await page.selectOption('#end-of-week', 'valued');
  const endHint = await page.$eval('#end-of-week', (s) => document.getElementById(s.getAttribute('aria-describedby') ?? '')?.textContent ?? '');
  check(/mean price ÷ mean COP/.test(endHint), `the end-of-week select explains the chosen mode (${endHint})`);
  await page.waitForFunction(
    () => /2015 prices day-ahead plus surcharges.*end of week valued\)/.test(document.querySelector('#results caption')?.textContent ?? ''),
    null,
    { timeout: 60_000 },
  );
  const after = await checkWeek('surcharge tariff, 2015 prices, valued end of week');
  check(cost(before, 'psc') !== cost(after, 'psc'), `the tariff changes the PSC cost (${cost(before, 'psc')} → ${cost(after, 'psc')})`);
  check(page.url().includes('tariff=surcharges&prices=2015'), `the tariff is in the URL (${new URL(page.url()).hash})`);
  check(page.url().includes('&end=valued'), `the end of the week is in the URL (${new URL(page.url()).hash})`);
  const storageDesc = await page.$eval('#chart-storage-desc', (e) => e.textContent);
  check(/T_end \d+\.\d\d °C/.test(storageDesc) && /Dashed line at the start level/.test(storageDesc), `the storage chart names each line's T_end (${storageDesc.slice(0, 160)}…)`);
  await page.selectOption('#end-of-week', 'free');
  await page.waitForFunction(() => /end of week free\)/.test(document.querySelector('#results caption')?.textContent ?? ''), null, { timeout: 60_000 });
  await checkWeek('the paper\'s end of week again');

  // Navigation: every page by link, the current one marked, the week settings kept.
  await page.click('#nav-about');
  await page.waitForSelector('#eq-temperature');
  check((await page.$eval('#nav-about', (a) => a.getAttribute('aria-current'))) === 'page', 'About is the current page');
  check(page.url().includes('page=about'), 'the page is in the URL');
  const aboutText = await page.$eval('main', (m) => m.textContent);
  check(/CC BY 4\.0/.test(aboutText) && /Deutscher Wetterdienst/.test(aboutText) && /TABULA/.test(aboutText), 'About names the data sources and licences');
  check(/PF/.test(aboutText) && /SF/.test(aboutText) && /COP/.test(aboutText), 'About shows the equations');
  check((await page.title()).startsWith('About'), `the document title names the page (${await page.title()})`);
  await page.screenshot({ path: join(artifacts, 'about.png'), fullPage: true });
  await axeCheck('about');
  await page.goBack();
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  check(true, 'the back button returns to the week explorer');
  // Keyboard: focus the About link, press Enter; the focus moves to the new page's heading.
  await page.focus('#nav-about');
  await page.keyboard.press('Enter');
  await page.waitForSelector('#eq-temperature');
  await page.waitForFunction(() => document.activeElement?.id === 'page-title', null, { timeout: 5_000 });
  check(true, 'keyboard navigation moves the focus to the page heading');
  await page.click('#nav-week');
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  const kept = await page.$eval('#tariff', (s) => s.value);
  check(kept === 'surcharges', `the week link keeps the week settings (tariff ${kept})`);

  // Keyboard only, from the top of a freshly loaded page: Tab through the skip link and the
  // navigation to the form, choose the next week with the arrow key: the week runs.
  await page.reload();
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  const walk = await tabTo('#week');
  const navIds = ['nav-week', 'nav-train', 'nav-experiments', 'nav-data', 'nav-about'];
  check(walk[0] === 'skip-link' && navIds.every((id, k) => walk.indexOf(id) === k + 1), `Tab reaches the skip link, then every page link in order (${walk.join(' → ')})`);
  const weekBefore = await page.$eval('#week', (s) => s.value);
  await page.keyboard.press('ArrowDown');
  const weekAfter = await page.$eval('#week', (s) => s.value);
  check(weekAfter !== weekBefore, `the arrow key picks another week (${weekBefore} → ${weekAfter})`);
  // The week explorer re-runs on every change: no button to press.
  await page.waitForFunction(
    (w) => new RegExp(`, week ${w}\\b`).test(document.querySelector('#results caption')?.textContent ?? ''),
    weekAfter,
    { timeout: 60_000 },
  );
  check(true, `choosing week ${weekAfter} with the keyboard runs it`);

  // Data page: the embedded year.
  await page.click('#nav-data');
  await page.waitForSelector('#year-stats tbody tr', { timeout: 60_000 });
  const yearCaption = await page.$eval('#year-stats caption', (c) => c.textContent);
  check(/17520 slots/.test(yearCaption), `the embedded year has 17,520 slots (${yearCaption})`);
  const yearInk = await readCanvases([], ['year-price', 'year-outside', 'year-demand']);
  for (const c of yearInk) check(c.ink > 0.02, `${c.id} has a plot (${(100 * c.ink).toFixed(1)} % ink)`);
  await page.selectOption('#data-cluster', '80');
  await page.waitForFunction(() => /kWh\/\(m²·a\)/.test(document.querySelector('#year-stats caption')?.textContent ?? ''));
  await page.screenshot({ path: join(artifacts, 'data.png'), fullPage: true });

  // Import a good week and run the methods on it.
  const good = weekCsv();
  await page.setInputFiles('#import-week', { name: 'good-week.csv', mimeType: 'text/csv', buffer: Buffer.from(good) });
  await page.waitForFunction(() => /Loaded good-week\.csv: 336 slots/.test(document.querySelector('#import-status')?.textContent ?? ''), null, { timeout: 10_000 });
  check(true, 'a good week CSV loads (336 slots)');
  await page.click('#run-imported');
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  const imported = await checkWeek('imported week');
  check(imported.length === 4, `every method ran on the imported week (${imported.map((r) => r.method)})`);
  await page.screenshot({ path: join(artifacts, 'data-imported-week.png'), fullPage: true });

  // A bad one: a decimal comma on data row 5 (line 6) is reported with file, line and column.
  const lines = good.split('\n');
  lines[5] = lines[5].replace(/,(\d+)\.(\d+),/, ',$1,$2,');
  await page.setInputFiles('#import-week', { name: 'bad-week.csv', mimeType: 'text/csv', buffer: Buffer.from(lines.join('\n')) });
  await page.waitForSelector('#import-error', { timeout: 10_000 });
  const err = await page.$eval('#import-error .import-error', (e) => e.textContent);
  check(/^bad-week\.csv:6:\d+: /.test(err), `the bad CSV's error names file:line:column (${err})`);
  const ctx = await page.$eval('#import-error pre', (e) => e.textContent);
  check(ctx.includes(lines[5]) && ctx.trimEnd().endsWith('^'), 'the error shows the offending line with a caret');
  check((await page.$$('#run-imported')).length === 0 && (await page.$$('#results')).length === 0, 'nothing of the bad file is loaded or run');
  await page.screenshot({ path: join(artifacts, 'data-import-error.png'), fullPage: true });
  await axeCheck('data-import-error');

  // A SMARD price export.
  const smard = readFileSync(new URL('../core/tests/data/import/smard_de.csv', import.meta.url));
  await page.setInputFiles('#import-prices', { name: 'smard_de.csv', mimeType: 'text/csv', buffer: smard });
  await page.waitForFunction(() => /Loaded smard_de\.csv: \d+ values every 60 min/.test(document.querySelector('#import-status')?.textContent ?? ''), null, { timeout: 10_000 });
  check(true, `a SMARD export loads (${await page.$eval('#import-status', (e) => e.textContent)})`);
  const tooShort = await page.$eval('#use-prices-error', (e) => e.textContent);
  check(/6 hours|12 half-hours/.test(tooShort) && (await page.$$('#use-prices')).length === 0, `prices shorter than a week cannot be used (${tooShort})`);

  // A week of ENTSO-E prices priced by the week explorer's tariff, kept across a reload, then dropped.
  await page.setInputFiles('#import-prices', { name: 'entsoe-week.csv', mimeType: 'text/csv', buffer: Buffer.from(entsoeCsv()) });
  await page.waitForFunction(() => /Loaded entsoe-week\.csv: 504 values every 60 min/.test(document.querySelector('#import-status')?.textContent ?? ''), null, { timeout: 10_000 });
  await page.click('#use-prices');
  await page.waitForSelector('#use-prices-status');
  check((await page.$$('#data-prices-note')).length === 1, 'the Data page says the imported prices are in use');
  await page.screenshot({ path: join(artifacts, 'data-imported-prices.png'), fullPage: true });
  await page.click('#use-prices-week');
  await page.waitForSelector('#imported-prices-note', { timeout: 10_000 });
  const importedCaption = () => /imported prices from entsoe-week\.csv/.test(document.querySelector('#results caption')?.textContent ?? '');
  await page.waitForFunction(importedCaption, null, { timeout: 60_000 });
  const note = await page.$eval('#imported-prices-note', (e) => e.textContent);
  check(/Prices imported from entsoe-week\.csv are in use/.test(note), `the week explorer says the imported prices are in use (${note})`);
  const withImported = await checkWeek('imported prices');
  const yearSelect = await page.$eval('#prices', (s) => ({ disabled: s.disabled, title: s.title, described: document.getElementById(s.getAttribute('aria-describedby') ?? '')?.textContent ?? '' }));
  check(yearSelect.disabled && /imported/i.test(yearSelect.title) && /entsoe-week\.csv/.test(yearSelect.described), `the price year is disabled while imported prices are in use (title “${yearSelect.title}”; described by “${yearSelect.described}”)`);
  await page.screenshot({ path: join(artifacts, 'week-imported-prices.png'), fullPage: true });
  await axeCheck('week-imported-prices');
  await page.reload();
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  check(await page.evaluate(importedCaption), 'the imported prices survive a reload');
  await page.click('#embedded-prices');
  await page.waitForFunction(() => !/imported prices/.test(document.querySelector('#results caption')?.textContent ?? 'imported prices'), null, { timeout: 60_000 });
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  const embedded = await readTable();
  check((await page.$$('#imported-prices-note')).length === 0 && cost(embedded, 'psc') !== cost(withImported, 'psc'), `back to the embedded prices: other costs (${cost(withImported, 'psc')} → ${cost(embedded, 'psc')} €)`);
  check(await page.$eval('#prices', (s) => !s.disabled && !s.title), 'with the embedded prices the price year can be chosen again');
  await page.click('#nav-data');
  await page.waitForSelector('#params-form');

  // Edit the building: an invalid band is refused by the core, a valid change is used by the week explorer.
  await page.fill('#p-tmin', '24');
  await page.dispatchEvent('#p-tmin', 'change');
  await page.click('#params-apply');
  const refused = await page.$eval('#params-message', (e) => e.textContent);
  check(/^Not applied/.test(refused), `an inverted comfort band is refused (${refused})`);
  await page.fill('#p-tmin', '21');
  await page.dispatchEvent('#p-tmin', 'change');
  await page.fill('#p-hp', '15000');
  await page.dispatchEvent('#p-hp', 'change');
  await page.click('#params-apply');
  const applied = await page.$eval('#params-message', (e) => e.textContent);
  check(/^Applied/.test(applied), `valid parameters are applied (${applied})`);
  await page.click('#nav-week');
  await page.waitForSelector('#custom-params-note');
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  check(true, 'the week explorer says custom parameters are in use');
  await page.reload();
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  check((await page.$$('#custom-params-note')).length === 1, 'custom parameters survive a reload');
  await page.click('#nav-data');
  await page.waitForSelector('#params-form');
  const hp = await page.$eval('#p-hp', (e) => e.value);
  const inUse = await page.$eval('#params-in-use', (e) => e.textContent);
  check(hp === '15000' && /^Custom parameters are in use/.test(inUse), `the Data page shows the restored parameters (${hp} W; ${inUse})`);
  await page.click('#params-reset');
  check(/^Reset/.test(await page.$eval('#params-message', (e) => e.textContent)), 'parameters reset to the defaults');
  await page.reload();
  await page.waitForSelector('#params-form');
  check(/defaults are in use/.test(await page.$eval('#params-in-use', (e) => e.textContent)), 'after a reset, a reload keeps the defaults');

  // Train: a small network in the worker, the loss curve live, then PSC-ML on a week.
  await page.click('#nav-train');
  await page.waitForSelector('#train-form');
  await page.fill('#train-weeks', '1, 2');
  await page.dispatchEvent('#train-weeks', 'change');
  await page.selectOption('#train-prices', '2018');
  for (const [id, v] of [['#train-layers', '2'], ['#train-neurons', '16'], ['#train-epochs', '4']]) {
    await page.fill(id, v);
    await page.dispatchEvent(id, 'change');
  }
  // Record every status text: a small network trains faster than a poll would see the epochs.
  await page.evaluate(() => {
    const el = document.querySelector('#train-status');
    window.__statuses = [];
    new MutationObserver(() => window.__statuses.push(el.textContent)).observe(el, { childList: true, characterData: true, subtree: true });
  });
  const tTrain = Date.now();
  await page.click('#train-start');
  await page.waitForFunction(() => /^Trained/.test(document.querySelector('#train-status')?.textContent ?? ''), null, { timeout: 120_000 });
  const statuses = await page.evaluate(() => window.__statuses);
  const epochMsgs = statuses.filter((t) => /^epoch \d+ of 4: training loss/.test(t));
  check(epochMsgs.length >= 1 && statuses.some((t) => /solving training week/.test(t)), `live progress arrives (${statuses.length} updates, last epoch: ${epochMsgs.at(-1)})`);
  console.log(`training (2 weeks solved + 4 epochs) took ${Date.now() - tTrain} ms in the worker`);
  check(page.url().includes('page=train&cluster=') && page.url().includes('weeks=1,2') && page.url().includes('epochs=4') && page.url().includes('prices=2018'), `the training settings are in the URL (${new URL(page.url()).hash})`);
  check(true, `the model is trained (${await page.$eval('#train-status', (e) => e.textContent)})`);
  // PSC-ANN's colour (validation) and its darker shade (training).
  const [loss] = await readCanvases(['#5c364b', '#cc79a7'], ['loss-chart']);
  check(loss.ink > 0.02 && loss.near[0] > 50 && loss.near[1] > 50, `the loss chart shows training and validation loss (${loss.near})`);
  await page.selectOption('#apply-end-of-week', 'as-started');
  await page.click('#apply-run');
  await page.waitForSelector('#results tbody tr[data-method="psc-ann"]', { timeout: 60_000 });
  const applyCaption = await page.$eval('#results caption', (c) => c.textContent);
  check(/\(2018 prices .*end of week as-started\)/.test(applyCaption), `the model runs on the chosen price year and end of week (${applyCaption})`);
  check(page.url().includes('prices=2018&end=as-started'), `the applied end of week is in the URL (${new URL(page.url()).hash})`);
  const withModel = await checkWeek('PSC-ML applied');
  check(withModel.some((r) => r.method === 'psc-ann' && r.cost > 0), `PSC-ANN controls the week (${withModel.find((r) => r.method === 'psc-ann')?.cost} €)`);
  const [modelDownload] = await Promise.all([page.waitForEvent('download', { timeout: 10_000 }), page.click('#model-download')]);
  const modelJson = JSON.parse(readFileSync(await modelDownload.path(), 'utf8'));
  check(modelJson.kind === 'mlp', `the model downloads as JSON (kind ${modelJson.kind})`);
  await page.setInputFiles('#train-load', await modelDownload.path());
  await page.waitForFunction(() => /^Loaded the neural network model/.test(document.querySelector('#train-status')?.textContent ?? ''), null, { timeout: 10_000 });
  check(true, 'a downloaded model loads again');
  await page.setInputFiles('#train-load', { name: 'junk.json', mimeType: 'application/json', buffer: Buffer.from('{"kind":"tree"}') });
  await page.waitForFunction(() => /junk\.json is no model/.test(document.querySelector('#train-load-error')?.textContent ?? ''), null, { timeout: 10_000 });
  const refusal = await page.$eval('#train-load-error', (e) => ({ text: e.textContent, error: e.matches('.error[role="alert"]'), status: document.querySelector('#train-status').textContent }));
  check(refusal.error && !/^Loaded/.test(refusal.status), `a bad model file is refused as an error, not a status (${refusal.text})`);
  await page.click('#apply-run');
  await page.waitForSelector('#results tbody tr[data-method="psc-ann"]', { timeout: 60_000 });
  check(true, 'the loaded model controls a week');
  await page.screenshot({ path: join(artifacts, 'train.png'), fullPage: true });
  await axeCheck('train');

  // Experiments: a small custom run to the end on the worker pool, downloads, then cancel another.
  await page.click('#nav-experiments');
  await page.waitForSelector('#exp-form');
  await page.selectOption('#exp-preset', 'smoke');
  for (const [id, v] of [['#exp-weeks', '2'], ['#exp-buildings', '1'], ['#exp-training-weeks', '2'], ['#exp-runs', '1'], ['#exp-epochs', '2']]) {
    await page.fill(id, v);
    await page.dispatchEvent(id, 'change');
  }
  await page.selectOption('#exp-prices', '2018');
  await page.selectOption('#exp-end-of-week', 'valued');
  await page.evaluate(() => {
    const el = document.querySelector('#exp-status');
    window.__expStatuses = [];
    new MutationObserver(() => window.__expStatuses.push(el.textContent)).observe(el, { childList: true, characterData: true, subtree: true });
  });
  const tExp = Date.now();
  await page.click('#exp-start');
  await page.waitForSelector('#exp-results tbody tr', { timeout: 240_000 });
  const expStatuses = await page.evaluate(() => window.__expStatuses);
  const inWords = expStatuses.filter((t) => /^\d+ % — .*\(\d+ of \d+ tasks? done/.test(t));
  check(inWords.length >= 1, `progress in words (${inWords.at(-1)})`);
  console.log(`small experiment took ${Date.now() - tExp} ms`);
  const methods = await page.$$eval('#exp-results tbody tr', (rows) => rows.map((r) => r.dataset.method));
  check(methods.includes('conventional') && methods.includes('psc') && methods.includes('psc-ann'), `the results table has the methods (${methods})`);
  const expHeaders = await readHeaders('#exp-results');
  check(['saving vs. conventional', 'HP saving vs. conventional', 'Mean T_end (°C)', 'Mean Δ stored heat (kWh)', 'Mean end-of-week charge (€)'].every((h) => expHeaders.includes(h)), `the method table shows both savings and the end of the week (${expHeaders.join(' | ')})`);
  const expCaption = await page.$eval('#exp-results caption', (c) => c.textContent);
  check(/2018 prices, end of week valued/.test(expCaption) && page.url().includes('prices=2018&end=valued'), `the experiment ran the chosen price year and end of week (${expCaption}; ${new URL(page.url()).hash})`);
  const savings = await page.$$eval('#exp-table2 .savings', (s) => s.map((e) => e.textContent));
  check(savings.length > 0 && savings.every((t) => /^([+-]\d+\.\d %|–) · HP ([+-]\d+\.\d %|–)$/.test(t)), `Table 2 shows the savings on the total and the heat pump's cost (${savings.join('; ')})`);
  const t2 = await page.$$eval('#exp-table2 tbody tr', (rows) => rows.length);
  check(t2 === 1, `Table 2 has a row per test week (${t2})`);
  const [csvDownload] = await Promise.all([page.waitForEvent('download', { timeout: 10_000 }), page.click('#exp-csv')]);
  const csv = readFileSync(await csvDownload.path(), 'utf8');
  check(csvDownload.suggestedFilename() === 'records.csv' && csv.startsWith('cluster,building,week,run,method') && csv.trim().split('\n').length > methods.length, `records.csv downloads (${csv.trim().split('\n').length} lines)`);
  const csvHeader = csv.split('\n')[0].split(',');
  check(['t_end_c', 'stored_heat_change_kwh', 'end_of_week_eur'].every((h) => csvHeader.includes(h)), `records.csv has the end of the week (${csvHeader.join(',')})`);
  const [t2Download] = await Promise.all([page.waitForEvent('download', { timeout: 10_000 }), page.click('#exp-table2-csv')]);
  const t2csv = readFileSync(await t2Download.path(), 'utf8');
  check(t2Download.suggestedFilename() === 'table2.csv' && t2csv.startsWith('cluster,week,method,variant') && t2csv.trim().split('\n').length > 1, `table2.csv downloads (${t2csv.trim().split('\n').length} lines)`);
  const [jsonDownload] = await Promise.all([page.waitForEvent('download', { timeout: 10_000 }), page.click('#exp-json')]);
  const json = JSON.parse(readFileSync(await jsonDownload.path(), 'utf8'));
  check(json.summary?.methods?.length === methods.length && json.records.length > 0, `experiment.json downloads (${json.records.length} records)`);
  const [bar] = await readCanvases([], ['exp-chart']);
  check(bar.ink > 0.02, `the bar chart is drawn (${(100 * bar.ink).toFixed(1)} % ink)`);
  const [lossFig] = await readCanvases([], ['exp-loss']);
  check(lossFig.ink > 0.02, `Figure 4 (loss per epoch) is drawn (${(100 * lossFig.ink).toFixed(1)} % ink)`);
  await page.screenshot({ path: join(artifacts, 'experiments.png'), fullPage: true });
  await axeCheck('experiments');
  // On a tablet the wide tables scroll inside their own region, not the page.
  await page.setViewportSize({ width: 820, height: 1180 });
  await fitsWidth('experiments on a tablet');
  await page.setViewportSize({ width: 1100, height: 1400 });
  await page.reload();
  await page.waitForSelector('#exp-results tbody tr', { timeout: 30_000 });
  check(true, 'the last results survive a reload');
  // The full Figure 1 preset takes minutes: started and cancelled with the keyboard once it runs
  // (Tab from the top of the reloaded page, past the navigation, to the preset, Start and Cancel).
  const expWalk = await tabTo('#exp-preset');
  check(navIds.every((id) => expWalk.includes(id)), `Tab passes the navigation on the way to the form (${expWalk.join(' → ')})`);
  await page.selectOption('#exp-preset', 'figure1');
  await tabTo('#exp-start');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /tasks? done/.test(document.querySelector('#exp-status')?.textContent ?? ''), null, { timeout: 60_000 });
  check(true, 'Enter on "Run experiment" starts it');
  await tabTo('#exp-cancel');
  await page.keyboard.press('Enter');
  const cancelled = await page.$eval('#exp-status', (e) => e.textContent);
  check(page.url().includes('page=experiments&preset=figure1'), `the experiment's settings are in the URL (${new URL(page.url()).hash})`);
  check(cancelled === 'Cancelled.' && (await page.$eval('#exp-start', (b) => !b.disabled)), `an experiment can be cancelled (${cancelled})`);
  await page.click('#exp-clear');
  check((await page.$$('#exp-results')).length === 0, 'the clear button removes the stored results');

  // A figure downloads as PNG.
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 10_000 }), page.click('#nav-week').then(() => page.waitForSelector('#results tbody tr', { timeout: 60_000 })).then(() => page.click('#chart-storage-png'))]);
  check(download.suggestedFilename() === 'chart-storage.png', `a figure downloads as PNG (${download.suggestedFilename()})`);

  // Offline after the first load: the service worker answers a reload without network.
  await page.evaluate(() => navigator.serviceWorker.ready.then(() => true));
  await page.reload();
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  await page.context().setOffline(true);
  await page.reload();
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  check(true, 'the app loads and runs a week offline after the first visit');
  await page.context().setOffline(false);

  // A tablet-sized window, and an edited link on the week explorer itself runs what it names.
  await page.setViewportSize({ width: 820, height: 1180 });
  const edited = new URL(page.url());
  edited.hash = 'page=week&cluster=50&building=2&week=45';
  await page.evaluate((h) => { location.hash = h; }, edited.hash);
  await page.waitForFunction(
    () => /cluster 50 .*building 2, week 45/.test(document.querySelector('#results caption')?.textContent ?? ''),
    null,
    { timeout: 60_000 },
  );
  check(true, 'an edited link on the week explorer runs the week it names');
  await page.screenshot({ path: join(artifacts, 'week-tablet.png'), fullPage: true });
  await axeCheck('week-tablet');
  await fitsWidth('week explorer on a tablet');
} catch (e) {
  await failedWith(check, e, page, join(artifacts, 'failure.png'));
} finally {
  await browser.close();
}

check(pageErrors.length === 0, `no page errors ${pageErrors.length ? JSON.stringify(pageErrors) : ''}`);
check(failedRequests.length === 0, `no failed requests ${failedRequests.join(', ')}`);
console.log(`screenshots in ${artifacts}/`);
finish('e2e', problems);
