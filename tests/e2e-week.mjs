// Browser test of the week explorer's charts at phone, tablet and desktop widths:
// node tests/e2e-week.mjs URL [ARTIFACT_DIR]
// At 390, 820 and 1280 px: hovering a chart moves one cursor shared by all five charts and fills
// the readout with every method's values at that half-hour (with the decision explanations), the
// arrow keys move it, the time axis is dated, the modulation chart has its rule strips with a
// legend, a control change re-runs the week by itself (URL and table follow, no Run button), and
// nothing is wider than the screen. Saves docs/screenshots/week-<width>.png.
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { checker, cliArgs, finish, launch } from './harness.mjs';

const { url, artifacts } = cliArgs('e2e-week.mjs');
const screenshots = 'docs/screenshots';
mkdirSync(screenshots, { recursive: true });

const CHARTS = ['chart-price', 'chart-outside', 'chart-storage', 'chart-modulation', 'chart-demand'];
const { problems, check } = checker();

const browser = await launch();

const tableMethods = (page) =>
  page.$$eval('#results tbody tr', (rows) => rows.map((r) => r.getAttribute('data-method')));

try {
  for (const width of [390, 820, 1280]) {
    const page = await browser.newPage({ viewport: { width, height: 900 } });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(url, { waitUntil: 'load' });
    await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
    const at = `${width} px`;
    check((await page.$$('#run')).length === 0, `${at}: no Run button`);

    // Hover the storage chart in its middle: the cursor shows on every chart, the readout fills.
    const layer = await page.$('#chart-storage ~ .cursor-layer');
    await layer.scrollIntoViewIfNeeded();
    const box = await layer.boundingBox();
    await page.mouse.move(box.x + box.width * 0.5, box.y + box.height * 0.6);
    await page.waitForSelector('#readout-table tbody tr', { timeout: 5_000 });
    const methods = await tableMethods(page);
    const readout = await page.$$eval('#readout-table tbody tr', (rows) =>
      rows.map((r) => ({
        method: r.getAttribute('data-method'),
        storage: r.querySelector('.storage')?.textContent ?? '',
        modulation: r.querySelector('.modulation')?.textContent ?? '',
        cost: r.querySelector('.cost-so-far')?.textContent ?? '',
        why: r.querySelector('.why')?.textContent ?? '',
      })),
    );
    check(
      methods.length >= 5 && methods.every((m) => readout.some((r) => r.method === m)),
      `${at}: the readout has every method of the table (${readout.map((r) => r.method).join(', ')})`,
    );
    check(
      readout.every((r) => /°C$/.test(r.storage) && /%$/.test(r.modulation) && /€$/.test(r.cost)),
      `${at}: each readout row has storage, modulation and cost so far`,
    );
    const why = (m) => readout.find((r) => r.method === m)?.why ?? '';
    check(/price factor .*storage factor/.test(why('psc')), `${at}: PSC's price and storage factors (${why('psc')})`);
    check(/proposal .*rule: /.test(why('psc-ann')), `${at}: PSC-ANN's proposal and rule (${why('psc-ann')})`);
    check(/stored heat worth .*heat now costs/.test(why('optimal')), `${at}: optimal control's heat value and cost (${why('optimal')})`);
    const inputs = await page.$eval('#readout-inputs', (e) => e.textContent);
    check(/price .*ct\/kWh.*outside .*°C.*heat demand .*kW/.test(inputs), `${at}: the slot's price, outside temperature and demand (${inputs})`);
    const time = await page.$eval('#readout-time', (e) => e.textContent);
    check(/(Mon|Tue|Wed|Thu|Fri|Sat|Sun) \d{1,2} [A-Z][a-z]{2} \d{4}, \d\d:\d\d–\d\d:\d\d/.test(time), `${at}: the readout names the date and time (${time})`);
    const lines = await page.$$eval('.cursor-line', (ls) => ls.map((l) => getComputedStyle(l).display !== 'none' && l.getBoundingClientRect().height > 20));
    check(lines.length === CHARTS.length && lines.every(Boolean), `${at}: one cursor line on each of the ${CHARTS.length} charts`);
    const xs = await page.$$eval('.cursor-line', (ls) => ls.map((l) => Math.round(l.getBoundingClientRect().left)));
    check(Math.max(...xs) - Math.min(...xs) <= 2, `${at}: the cursors line up (${xs.join(', ')})`);

    // Keyboard: focus the price chart's cursor, arrow right moves it half an hour.
    await page.focus('#chart-price ~ .cursor-layer');
    const before = await page.$eval('#chart-price ~ .cursor-layer', (e) => Number(e.getAttribute('aria-valuenow')));
    await page.keyboard.press('ArrowRight');
    const after = await page.$eval('#chart-price ~ .cursor-layer', (e) => Number(e.getAttribute('aria-valuenow')));
    const time2 = await page.$eval('#readout-time', (e) => e.textContent);
    check(after === before + 1 && time2 !== time, `${at}: ArrowRight moves the cursor a slot (${before} → ${after}, ${time2})`);
    const valuetext = await page.$eval('#chart-price ~ .cursor-layer', (e) => e.getAttribute('aria-valuetext'));
    check(/\d{4}, \d\d:\d\d/.test(valuetext ?? ''), `${at}: the cursor says its time to screen readers (${valuetext})`);

    // Dates on the axis (the charts' descriptions say what the axis shows) and the rule strips.
    const desc = await page.$eval('#chart-price-desc', (e) => e.textContent);
    check(/along the week (Mon|Tue|Wed|Thu|Fri|Sat|Sun) \d{1,2} [A-Z][a-z]{2} \d{4} – /.test(desc), `${at}: the time axis is dated (${desc.slice(0, 100)}…)`);
    const modDesc = await page.$eval('#chart-modulation-desc', (e) => e.textContent);
    check(/Strip under the plot, PSC-ANN: rule that decided/.test(modDesc), `${at}: the modulation chart has a rule strip for PSC-ANN`);
    const legend = await page.$$eval('#rule-legend li', (ls) => ls.map((l) => l.textContent.trim()));
    check(legend.includes('proposal stood') && legend.length >= 2, `${at}: the rule strips have a legend (${legend.join(', ')})`);
    const leads = await page.$$eval('.chart-lead', (ls) => ls.length);
    check(leads === CHARTS.length, `${at}: a "what am I looking at" line above each chart (${leads})`);

    // A control change re-runs the week by itself: URL and table follow.
    const oldCaption = await page.$eval('#results caption', (c) => c.textContent);
    await page.selectOption('#week', '40');
    await page.waitForFunction(() => /, week 40\b/.test(document.querySelector('#results caption')?.textContent ?? ''), null, { timeout: 10_000 });
    check(page.url().includes('week=40'), `${at}: the URL follows the change (${new URL(page.url()).hash})`);
    const newCaption = await page.$eval('#results caption', (c) => c.textContent);
    check(newCaption !== oldCaption, `${at}: the table shows the new week`);
    await page.selectOption('#end-of-week', 'valued');
    await page.waitForFunction(() => /end of week valued\)/.test(document.querySelector('#results caption')?.textContent ?? ''), null, { timeout: 10_000 });
    check(page.url().includes('end=valued'), `${at}: a second change re-runs too`);
    // The profile: the authors' code re-runs the week, stays in the URL and says what it changes.
    await page.selectOption('#profile', 'authors-code');
    await page.waitForFunction(() => /profile authors-code\)/.test(document.querySelector('#results caption')?.textContent ?? ''), null, { timeout: 10_000 });
    const profileHint = await page.$eval('#profile', (e) => e.title);
    check(page.url().includes('profile=authors-code') && /225 W/.test(profileHint), `${at}: the profile is in the URL and explained (${profileHint.slice(0, 60)}…)`);
    await page.selectOption('#profile', 'paper');
    await page.waitForFunction(() => /end of week valued\)/.test(document.querySelector('#results caption')?.textContent ?? ''), null, { timeout: 10_000 });

    // Nothing wider than the screen; axis text readable (the canvas keeps its pixels per CSS px).
    const overflow = await page.evaluate(() => [document.documentElement.scrollWidth, window.innerWidth]);
    check(overflow[0] <= overflow[1], `${at}: no horizontal overflow (scrollWidth ${overflow[0]} ≤ ${overflow[1]})`);
    const scale = await page.$eval('#chart-storage', (c) => c.width / c.getBoundingClientRect().width);
    check(Math.abs(scale - 1) < 0.05, `${at}: the storage chart is drawn at its shown size (${scale.toFixed(2)} canvas px per CSS px)`);
    const cssHeight = await page.$eval('#chart-storage', (c) => c.getBoundingClientRect().height);
    check(cssHeight >= 220, `${at}: the storage chart is tall enough (${Math.round(cssHeight)} px)`);
    // The PNG button sits above the canvas, not on the legend drawn in it.
    const png = await page.$eval('#chart-storage-png', (b) => b.getBoundingClientRect().bottom);
    const canvasTop = await page.$eval('#chart-storage', (c) => c.getBoundingClientRect().top);
    check(png <= canvasTop + 1, `${at}: the PNG button does not cover the chart (${Math.round(png)} ≤ ${Math.round(canvasTop)})`);

    await page.mouse.move(box.x + box.width * 0.3, box.y + box.height * 0.6);
    await page.screenshot({ path: join(screenshots, `week-${width}.png`), fullPage: false });
    await page.screenshot({ path: join(artifacts, `week-${width}-full.png`), fullPage: true });
    check(errors.length === 0, `${at}: no page errors (${errors.join('; ')})`);
    await page.close();
  }
} catch (e) {
  check(false, `exception: ${e.stack ?? e}`);
} finally {
  await browser.close();
}
finish('week explorer charts', problems);
