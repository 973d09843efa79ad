// Browser test of "compare runs" in the week explorer: node tests/e2e-compare.mjs URL [ARTIFACT_DIR]
// Pins the default run, changes the cluster, and checks that the comparison table shows the pinned
// and the current numbers (the table's before and after), that they differ and that the change
// shown is current − pinned; that the charts draw the pinned run (descriptions, readout); that the
// copied URL reproduces the comparison on a fresh load; unpin; an edited link that pins by itself;
// an invalid pin (dropped with a note, the rest of the link kept). At 390, 820 and 1280 px nothing is
// wider than the screen. Saves docs/screenshots/compare-<width>.png.
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { checker, cliArgs, failedWith, finish, launch, pageErrorsOf } from './harness.mjs';

const { url, artifacts } = cliArgs('e2e-compare.mjs');
const screenshots = 'docs/screenshots';
mkdirSync(screenshots, { recursive: true });
const { problems, check } = checker();
const browser = await launch();

/** A number as a cell shows it (`12.34`, `+0.12`, `-0.12 %`), NaN for `—`. */
const num = (text) => parseFloat(String(text).replace('−', '-'));

/** Weekly cost per method in the results table (the current run). */
const tableCosts = (page) =>
  page.$$eval('#results tbody tr', (rows) =>
    Object.fromEntries(rows.map((r) => [r.getAttribute('data-method'), r.querySelector('td.cost').textContent])),
  );

/** The comparison table's cost cells per method. */
const comparison = (page) =>
  page.$$eval('#compare tbody tr', (rows) =>
    rows.map((r) => {
      const cell = (sel) => r.querySelector(sel)?.textContent ?? '';
      return {
        method: r.getAttribute('data-method'),
        pinned: cell('td.cost.pinned'),
        current: cell('td.cost.current'),
        change: cell('td.cost.change'),
        pct: cell('td.cost.change-pct'),
        startsPinned: cell('td.starts.pinned'),
        startsCurrent: cell('td.starts.current'),
        startsChange: cell('td.starts.change'),
      };
    }),
  );

/** Waits until the comparison has every method of the table, both runs complete (the shipped model
 * may still be on its way) and its current costs are the table's. */
const settled = (page) =>
  page.waitForFunction(
    () => {
      const table = [...document.querySelectorAll('#results tbody tr')];
      const rows = [...document.querySelectorAll('#compare tbody tr')];
      const cost = (r) => table.find((t) => t.getAttribute('data-method') === r.getAttribute('data-method'))?.querySelector('td.cost')?.textContent;
      return (
        table.length >= 5 &&
        rows.length === table.length &&
        rows.every((r) => r.querySelector('td.cost.pinned')?.textContent !== '—' && r.querySelector('td.cost.current')?.textContent === cost(r))
      );
    },
    null,
    { timeout: 20_000 },
  );

const overflowOk = async (page, at) => {
  const [scroll, inner] = await page.evaluate(() => [document.documentElement.scrollWidth, window.innerWidth]);
  check(scroll <= inner, `${at}: no horizontal overflow (scrollWidth ${scroll} ≤ ${inner})`);
};

const captionHas = (page, re) =>
  page.waitForFunction((src) => new RegExp(src).test(document.querySelector('#results caption')?.textContent ?? ''), re.source, {
    timeout: 10_000,
  });

let page;
let pinnedUrl = '';
try {
  // --- The whole flow at the desktop width.
  page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const errors = pageErrorsOf(page);
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  check((await page.$$('#compare')).length === 0, 'no comparison before a run is pinned');
  check((await page.$$('#unpin')).length === 0, 'no Unpin button before a run is pinned');
  // Every method, PSC-ANN's model included (it may be fetched on first use).
  await page.waitForFunction(() => document.querySelectorAll('#results tbody tr').length >= 5, null, { timeout: 20_000 });
  const before = await tableCosts(page);

  await page.click('#pin');
  await settled(page);
  check(/[#&]pin=cluster:50,building:1,week:2,/.test(page.url()), `the pin is in the URL (${new URL(page.url()).hash})`);
  const same = await page.$eval('#pin-summary', (e) => e.textContent);
  check(same === 'pinned: the same settings as the current run', `the pin line before a change (${same})`);
  const unchanged = await comparison(page);
  check(unchanged.length >= 5 && unchanged.every((r) => r.change === '0.00' && r.pinned === r.current), 'pinned and current are equal right after pinning');

  // Change a setting: the comparison keeps the pinned numbers and shows the new ones beside them.
  await page.selectOption('#cluster', '25');
  await captionHas(page, /cluster 25 kWh/);
  await settled(page);
  const after = await tableCosts(page);
  const rows = await comparison(page);
  check(rows.length === Object.keys(after).length, `one comparison row per method (${rows.map((r) => r.method).join(', ')})`);
  for (const r of rows) {
    const [p, c, d, pct] = [num(r.pinned), num(r.current), num(r.change), num(r.pct)];
    check(r.pinned === before[r.method], `${r.method}: pinned cost is the pinned run's (${r.pinned} = ${before[r.method]})`);
    check(r.current === after[r.method], `${r.method}: current cost is the table's (${r.current} = ${after[r.method]})`);
    check(p !== c, `${r.method}: pinned and current differ (${p} vs ${c})`);
    check(Math.abs(c - p - d) <= 0.011, `${r.method}: change = current − pinned (${c} − ${p} ≈ ${d})`);
    check(Math.abs((100 * (c - p)) / p - pct) <= 0.15, `${r.method}: change % of the pinned cost (${pct} %)`);
    const [sp, sc, sd] = [num(r.startsPinned), num(r.startsCurrent), num(r.startsChange)];
    check(sc - sp === sd, `${r.method}: starts change = current − pinned (${sc} − ${sp} = ${sd})`);
  }
  const summary = await page.$eval('#pin-summary', (e) => e.textContent);
  check(summary === 'pinned: cluster 50 kWh/(m²·a)', `the pin line names only what differs (${summary})`);
  const header = await page.$$eval('#compare thead th', (ths) => ths.map((t) => t.textContent));
  check(header.includes('change vs. pinned (€)') && header.includes('change vs. pinned (%)'), 'the header says "change vs. pinned"');

  // The charts draw the pinned run, and the readout shows its values.
  const storageDesc = await page.$eval('#chart-storage-desc', (e) => e.textContent);
  check(/Dashed, lighter lines: the pinned run\./.test(storageDesc) && /PSC, T_end [^:]* \(pinned\): from /.test(storageDesc), 'the storage chart draws the pinned run');
  const modDesc = await page.$eval('#chart-modulation-desc', (e) => e.textContent);
  check(/Optimal control \(pinned\): from /.test(modDesc), 'the modulation chart draws the pinned run');
  const priceDesc = await page.$eval('#chart-price-desc', (e) => e.textContent);
  check(!/pinned/.test(priceDesc), 'the same prices are not drawn twice');
  const demandDesc = await page.$eval('#chart-demand-desc', (e) => e.textContent);
  check(/heat demand \(pinned\): from /.test(demandDesc), "the other cluster's heat demand is drawn too");
  const layer = await page.$('#chart-storage ~ .cursor-layer');
  await layer.scrollIntoViewIfNeeded();
  const box = await layer.boundingBox();
  await page.mouse.move(box.x + box.width * 0.5, box.y + box.height * 0.6);
  await page.waitForSelector('#readout-table tbody tr .pinned-value', { timeout: 5_000 });
  const readout = await page.$$eval('#readout-table tbody tr', (trs) =>
    trs.map((r) => [r.querySelector('.storage .current-value')?.textContent, r.querySelector('.storage .pinned-value')?.textContent]),
  );
  check(readout.length >= 5 && readout.every(([c, p]) => /°C$/.test(c ?? '') && /^pinned .*°C$/.test(p ?? '')), `the readout shows the pinned value beside each method's (${readout[0]})`);
  const pinnedLine = await page.$eval('#readout-pinned', (e) => e.textContent);
  check(
    /^Pinned run \(dashed\) at [A-Z][a-z]{2} \d{1,2} [A-Z][a-z]{2} \d{4}, \d\d:\d\d–\d\d:\d\d: price .* heat demand /.test(pinnedLine),
    `the readout's pinned line: its time and inputs (${pinnedLine})`,
  );

  // The copied link reproduces the comparison on a fresh load.
  pinnedUrl = page.url();
  const fresh = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const freshErrors = pageErrorsOf(fresh);
  await fresh.goto(pinnedUrl, { waitUntil: 'load' });
  await fresh.waitForSelector('#compare tbody tr', { timeout: 60_000 });
  await settled(fresh);
  const again = await comparison(fresh);
  check(JSON.stringify(again) === JSON.stringify(rows), 'a reload of the copied URL shows the same comparison');
  check((await fresh.$eval('#pin-summary', (e) => e.textContent)) === summary, 'the reloaded page names the same pin');
  check(freshErrors.length === 0, `no page errors after the reload (${freshErrors.join('; ')})`);
  await fresh.close();

  // Navigating away and back keeps the pin (the navigation's link carries it).
  await page.click('#nav-about');
  await page.waitForSelector('#nav-about[aria-current="page"]');
  await page.click('#nav-week');
  await page.waitForSelector('#compare tbody tr', { timeout: 10_000 });
  check(page.url().includes('pin=cluster:50'), 'the navigation keeps the pin');

  // Unpin.
  await page.click('#unpin');
  await page.waitForFunction(() => !document.querySelector('#compare'), null, { timeout: 5_000 });
  check(!page.url().includes('pin='), `unpinning removes the pin from the URL (${new URL(page.url()).hash})`);
  check((await page.$$('#unpin')).length === 0, 'no Unpin button once unpinned');
  const dashes = await page.$eval('#chart-storage-desc', (e) => e.textContent);
  check(!/pinned/.test(dashes), 'the charts no longer draw a pinned run');
  check(await page.evaluate(() => document.activeElement?.id === 'pin'), 'the focus goes back to the Pin button');

  // An edited link that pins a run is followed without a reload.
  const hash = new URL(page.url()).hash;
  await page.evaluate((h) => { location.hash = `${h}&pin=cluster:80,week:40`; }, hash);
  await page.waitForSelector('#compare tbody tr', { timeout: 10_000 });
  const edited = await page.$eval('#pin-summary', (e) => e.textContent);
  check(edited === 'pinned: cluster 80 kWh/(m²·a), week 40', `an edited link's pin is followed (${edited})`);

  // An invalid pin: said so and dropped, the rest of the link kept.
  const base = url.split('#')[0];
  await page.goto('about:blank');
  await page.goto(`${base}#page=week&cluster=80&week=40&pin=cluster:33,week:2`, { waitUntil: 'load' });
  await captionHas(page, /cluster 80 kWh.*week 40/);
  await page.waitForSelector('#link-note', { timeout: 10_000 });
  const note = await page.$eval('#link-note', (e) => e.textContent);
  check(/^The link's pin=cluster:33,week:2 is not a run to pin \(cluster 33 is not one of 25, 50 or 80\): the pin was dropped\.$/.test(note), `an invalid pin is named (${note})`);
  check((await page.$$('#compare')).length === 0, 'no comparison from an invalid pin');
  check(!page.url().includes('pin=') && page.url().includes('week=40'), `only the pin is dropped from the URL (${new URL(page.url()).hash})`);
  check(errors.length === 0, `no page errors (${errors.join('; ')})`);
  await page.close();

  // --- Phone, tablet and desktop: the pinned link fits the screen; screenshots.
  for (const width of [390, 820, 1280]) {
    const at = `${width} px`;
    const p = await browser.newPage({ viewport: { width, height: 900 } });
    const errs = pageErrorsOf(p);
    await p.goto(pinnedUrl, { waitUntil: 'load' });
    await p.waitForSelector('#compare tbody tr', { timeout: 60_000 });
    await settled(p);
    await p.waitForSelector('#readout', { timeout: 10_000 });
    const l = await p.$('#chart-storage ~ .cursor-layer');
    await l.scrollIntoViewIfNeeded();
    const b = await l.boundingBox();
    await p.mouse.move(b.x + b.width * 0.4, b.y + b.height * 0.6);
    await p.waitForSelector('#readout-table .pinned-value', { timeout: 5_000 });
    await overflowOk(p, at);
    const region = await p.$eval('#compare', (t) => t.closest('.table-scroll').getBoundingClientRect().right);
    check(region <= width + 1, `${at}: the comparison scrolls in its own region (right edge ${Math.round(region)})`);
    // From the pin's line to the end of the storage chart.
    const top = await p.$eval('.pin-bar', (e) => e.getBoundingClientRect().top + window.scrollY);
    const bottom = await p.$eval('#chart-storage', (e) => e.getBoundingClientRect().bottom + window.scrollY);
    await p.screenshot({
      path: join(screenshots, `compare-${width}.png`),
      fullPage: true,
      clip: { x: 0, y: Math.max(0, top - 8), width, height: bottom - top + 16 },
    });
    check(errs.length === 0, `${at}: no page errors (${errs.join('; ')})`);
    await p.close();
  }
} catch (e) {
  if (page) await failedWith(check, e, page, join(artifacts, 'compare-failure.png'));
  else check(false, `exception: ${e.stack ?? e}`);
} finally {
  await browser.close();
}
finish('compare runs', problems);
