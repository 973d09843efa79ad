// Browser test of the Data and Train pages on a phone (390 px): node tests/e2e-data.mjs URL [ARTIFACT_DIR]
// Imports generated files through the file inputs and checks what a user can get wrong there:
// - no page wider than the screen (the Data page, and Train after "apply");
// - a binary file's error quotes a short window of its first line and does not widen the page;
// - an extra field is not blamed on a decimal comma; a week CSV in the price input names the other input;
// - two swapped rows are told as rows out of order; a week in kW loads and runs with a warning beside it;
// - a SMARD export of 2025 prices week 40 with its own days (1–7 October), said in words, not with
//   January's, and no chart describes a price as "-0";
// - the parameter form: 1e12 W stays 1e12, T min 24 is named as the form labels it and highlighted,
//   0 starts are refused, and custom parameters reach the Experiments page (a smoke run changes);
// - Train: epochs -1 is refused with a message, no empty loss chart before training, and the focus
//   stays on the form's buttons after Train and Cancel.
import { join } from 'node:path';
import { checker, cliArgs, failedWith, finish, launch, runSmallSmoke } from './harness.mjs';

const { url, artifacts } = cliArgs('e2e-data.mjs');

const { problems, check } = checker();

/** A week CSV in the project's format: `n` half-hours of January 2018; `edit(rows)` may change rows. */
const weekCsv = (n = 336, edit = (rows) => rows) => {
  const rows = [];
  const t0 = Date.UTC(2018, 0, 8);
  for (let i = 0; i < n; i++) {
    const t = new Date(t0 + i * 1800_000).toISOString().slice(0, 16);
    rows.push(`${t},${(30 + 12 * Math.sin((2 * Math.PI * i) / 48)).toFixed(2)},1.5,8000.0,1500.0`);
  }
  return ['time,price_ct_kwh,t_out_c,q_heat_w,p_el_w', ...edit(rows)].join('\n') + '\n';
};

/**
 * A German SMARD export of hourly day-ahead prices from 1 January to 10 October 2025 (CET/CEST, the
 * spring hour the clock skips left out). January costs about 50 €/MWh, October about 150, and one
 * hour a day costs −0.5 €/MWh (a price that rounds to "-0" ct/kWh).
 */
const smard2025 = () => {
  const p = (n) => String(n).padStart(2, '0');
  const summer = (utc) => utc >= Date.UTC(2025, 2, 30, 1) && utc < Date.UTC(2025, 9, 26, 1);
  const local = (utc) => new Date(utc + (summer(utc) ? 2 : 1) * 3600_000);
  const rows = ['Datum;Anfang;Ende;Deutschland/Luxemburg [€/MWh] Originalauflösungen'];
  // 00:00 CET on 1 January is 23:00 UTC on 31 December.
  for (let utc = Date.UTC(2024, 11, 31, 23); utc < Date.UTC(2025, 9, 10, 22); utc += 3600_000) {
    const [a, b] = [local(utc), local(utc + 3600_000)];
    const month = a.getUTCMonth();
    const hour = a.getUTCHours();
    const price = hour === 4 ? -0.5 : 40 + (100 * month) / 9 + 20 * Math.sin((2 * Math.PI * hour) / 24);
    rows.push(
      `${p(a.getUTCDate())}.${p(month + 1)}.${a.getUTCFullYear()};${p(hour)}:00;${p(b.getUTCHours())}:00;${price.toFixed(2).replace('.', ',')}`,
    );
  }
  return rows.join('\n') + '\n';
};

const browser = await launch();
const page = await browser.newPage({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 1 });
const pageErrors = [];
page.on('pageerror', (e) => pageErrors.push(e.message));

/** How many px the page is wider than the window (0 when it fits). */
const overflow = () => page.evaluate(() => Math.max(0, document.documentElement.scrollWidth - document.documentElement.clientWidth));
const fitsWidth = async (label) => {
  const px = await overflow();
  check(px === 0, `${label}: the page fits 390 px (${px} px too wide)`);
};
const text = (selector) => page.$eval(selector, (e) => e.textContent);
const choose = (input, name, contents) =>
  page.setInputFiles(input, { name, mimeType: 'text/csv', buffer: Buffer.isBuffer(contents) ? contents : Buffer.from(contents) });
const goTo = async (hash, selector) => {
  await page.evaluate((h) => { location.hash = h; }, hash);
  await page.waitForSelector(selector, { timeout: 60_000 });
};
/** The text description of a chart's canvas (what a screen reader gets). */
const chartDescription = (id) =>
  page.evaluate((id) => document.getElementById(document.getElementById(id).getAttribute('aria-describedby'))?.textContent ?? '', id);
const meanOf = (description) => Number(/mean (-?[\d.]+) ct\/kWh/.exec(description)?.[1]);

try {
  await page.goto(`${url}#page=data`);
  await page.waitForSelector('#year-stats tbody tr', { timeout: 60_000 });
  await page.evaluate(() => localStorage.clear());
  await fitsWidth('Data page');

  // A binary file (a 5,000-character first line of bytes) in the week input.
  const binary = Buffer.from(Array.from({ length: 5000 }, (_, i) => (i * 37) % 256).map((b) => (b === 10 || b === 13 ? 65 : b)));
  await choose('#import-week', 'photo.csv', binary);
  await page.waitForSelector('#import-error', { timeout: 10_000 });
  const context = await text('#import-error pre');
  const longest = Math.max(...context.split('\n').map((l) => l.length));
  check(longest <= 100, `a binary file's error quotes at most a short window of its line (longest line ${longest} characters)`);
  await fitsWidth('Data page with a binary file\'s error');
  await page.screenshot({ path: join(artifacts, 'data-390-binary.png'), fullPage: true });

  // An extra field on one row of a week CSV.
  await choose('#import-week', 'extra.csv', weekCsv(336, (rows) => rows.map((r, i) => (i === 4 ? `${r},7.5` : r))));
  await page.waitForFunction(() => /^extra\.csv:6:/.test(document.querySelector('#import-error .import-error')?.textContent ?? ''), null, { timeout: 10_000 });
  const extra = await text('#import-error .import-error');
  check(!/decimal comma/.test(extra) && /more values than the header has columns/.test(extra), `an extra field is not blamed on a decimal comma (${extra})`);

  // Two rows swapped: told as rows out of order at the first of them, not as missing data.
  const swap = (rows) => { const r = [...rows]; [r[50], r[51]] = [r[51], r[50]]; return r; };
  await choose('#import-week', 'swapped.csv', weekCsv(336, swap));
  await page.waitForFunction(() => /^swapped\.csv:52:1:/.test(document.querySelector('#import-error .import-error')?.textContent ?? ''), null, { timeout: 10_000 });
  const swapped = await text('#import-error .import-error');
  check(
    /rows out of order: line 52 \(2018-01-09T01:30\) comes before line 53 \(2018-01-09T01:00\); sort the file by time/.test(swapped) && !/missing data/.test(swapped),
    `swapped rows are told as out of order (${swapped})`,
  );

  // A week CSV chosen in the price input.
  await choose('#import-prices', 'week.csv', weekCsv());
  await page.waitForSelector('#import-hint', { timeout: 10_000 });
  const hint = await text('#import-hint');
  const wrong = await text('#import-error .import-error');
  check(/“Week CSV” input/.test(hint) && !/expected `;`/.test(wrong), `a week CSV in the price input names the other input (${wrong} ${hint})`);

  // A SMARD export of 2025 (January to 10 October) with week 40 in the week explorer.
  await goTo('#page=week&cluster=50&building=1&week=40&tariff=scaled&prices=2021&weather=average&end=free', '#results tbody tr');
  await goTo('#page=data', '#import-prices');
  await choose('#import-prices', 'smard-2025.csv', smard2025());
  await page.waitForFunction(() => /^Loaded smard-2025\.csv/.test(document.querySelector('#import-status')?.textContent ?? ''), null, { timeout: 20_000 });
  const loaded = await text('#import-status');
  check(
    /Wed 1 Jan – Fri 10 Oct 2025/.test(loaded) && /heating weeks 1–12, 39–40/.test(loaded) && /Week 40 of the week explorer is priced with Wed 1 Oct – Tue 7 Oct 2025/.test(loaded),
    `the export says which days it holds and which days price week 40 (${loaded})`,
  );
  await page.click('#use-prices');
  await page.waitForSelector('#use-prices-status');
  await page.click('#use-prices-week');
  await page.waitForFunction(() => /imported prices from smard-2025\.csv/.test(document.querySelector('#results caption')?.textContent ?? ''), null, { timeout: 60_000 });
  const caption40 = await text('#results caption');
  check(/week 40 .*Wed 1 Oct – Tue 7 Oct 2025/.test(caption40), `the week explorer says which days price week 40 (${caption40})`);
  const price40 = await chartDescription('chart-price');
  check(!/-0(\.0+)?(?!\d)/.test(price40), `no price is described as "-0" (${price40})`);
  await goTo('#page=week&cluster=50&building=1&week=2&tariff=scaled&prices=2021&weather=average&end=free', '#results tbody tr');
  await page.waitForFunction(() => /week 2 .*imported prices from smard-2025\.csv/.test(document.querySelector('#results caption')?.textContent ?? ''), null, { timeout: 60_000 });
  const price2 = await chartDescription('chart-price');
  check(meanOf(price40) > 1.5 * meanOf(price2), `week 40 is priced with October's prices, week 2 with January's (means ${meanOf(price40)} and ${meanOf(price2)} ct/kWh)`);
  await goTo('#page=data', '#data-embedded-prices');
  await page.click('#data-embedded-prices');

  // The parameter form.
  await page.fill('#p-hp', '1e12');
  await page.dispatchEvent('#p-hp', 'change');
  check((await page.$eval('#p-hp', (e) => e.value)) !== '1', `1e12 W typed stays 1e12 (${await page.$eval('#p-hp', (e) => e.value)})`);
  await page.fill('#p-hp', '12000');
  await page.dispatchEvent('#p-hp', 'change');
  await page.fill('#p-tmin', '24');
  await page.dispatchEvent('#p-tmin', 'change');
  await page.click('#params-apply');
  const band = await text('#params-message');
  const tminMarked = await page.$eval('#p-tmin', (e) => e.getAttribute('aria-invalid') === 'true' && e.classList.contains('invalid'));
  check(/^Not applied: Comfort band, T min \(°C\) \(24\)/.test(band) && !/_/.test(band) && tminMarked, `T min 24 is named as the form labels it and highlighted (${band}; highlighted: ${tminMarked})`);
  await page.fill('#p-tmin', '20.5');
  await page.dispatchEvent('#p-tmin', 'change');
  await page.fill('#p-starts', '0');
  await page.dispatchEvent('#p-starts', 'change');
  await page.click('#params-apply');
  const starts = await text('#params-message');
  const startsMarked = await page.$eval('#p-starts', (e) => e.getAttribute('aria-invalid') === 'true');
  check(/Max\. starts per week: a whole number of at least 1/.test(starts) && startsMarked, `0 starts are refused at their field (${starts})`);
  await page.fill('#p-starts', '28');
  await page.dispatchEvent('#p-starts', 'change');
  check(await page.$eval('#p-starts', (e) => e.getAttribute('aria-invalid') !== 'true'), 'an edited field is no longer highlighted');
  await page.screenshot({ path: join(artifacts, 'data-390-params.png'), fullPage: true });
  await fitsWidth('Data page with the parameter form\'s messages');

  // Custom parameters reach the Experiments page: the same small smoke run, before and after.
  const smoke = async () => {
    await runSmallSmoke(page);
    return page.$$eval('#exp-results tbody tr', (rows) => rows.map((r) => r.textContent).join('\n'));
  };
  const withDefaults = await smoke();
  check(/defaults are in use/.test(await text('#exp-params-note')), 'the Experiments page says the defaults are in use');
  await goTo('#page=data', '#params-form');
  await page.fill('#p-minmod', '0.5');
  await page.dispatchEvent('#p-minmod', 'change');
  await page.click('#params-apply');
  await page.waitForFunction(() => /^Applied/.test(document.querySelector('#params-message')?.textContent ?? ''));
  const withCustom = await smoke();
  const note = await text('#exp-params-note');
  check(/^Custom parameters are in use/.test(note), `the Experiments page says custom parameters are in use (${note})`);
  check(withCustom !== withDefaults, 'a smoke run with minimum modulation 0.5 differs from one with the defaults');
  await goTo('#page=data', '#params-form');
  await page.click('#params-reset');

  // Train: no empty chart, epochs -1 refused, the focus kept on the form's buttons.
  await goTo('#page=train', '#train-form');
  check((await page.$$('#loss-chart')).length === 0, 'no empty loss chart before any training');
  await page.fill('#train-weeks', '1');
  await page.dispatchEvent('#train-weeks', 'change');
  for (const [id, v] of [['#train-layers', '1'], ['#train-neurons', '8'], ['#train-epochs', '-1']]) {
    await page.fill(id, v);
    await page.dispatchEvent(id, 'change');
  }
  await page.click('#train-start');
  const refused = await text('#train-status');
  const epochsMarked = await page.$eval('#train-epochs', (e) => e.getAttribute('aria-invalid') === 'true' && e.classList.contains('invalid'));
  check(/^Not started: Epochs: a whole number of at least 1, not `-1`/.test(refused) && epochsMarked, `epochs -1 is refused at its field (${refused})`);
  // A long training to cancel.
  await page.fill('#train-epochs', '5000');
  await page.dispatchEvent('#train-epochs', 'change');
  await page.focus('#train-start');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => document.querySelector('#train-cancel') && !document.querySelector('#train-cancel').disabled);
  await page.waitForTimeout(100);
  const afterStart = await page.evaluate(() => document.activeElement?.id || document.activeElement?.tagName);
  check(afterStart === 'train-cancel', `after Train the focus is on Cancel (${afterStart})`);
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /cancelled/.test(document.querySelector('#train-status')?.textContent ?? ''));
  await page.waitForTimeout(100);
  const afterCancel = await page.evaluate(() => document.activeElement?.id || document.activeElement?.tagName);
  check(afterCancel === 'train-start', `after Cancel the focus is on Train (${afterCancel})`);
  await page.fill('#train-epochs', '3');
  await page.dispatchEvent('#train-epochs', 'change');
  await page.click('#train-start');
  await page.waitForFunction(() => /^Trained/.test(document.querySelector('#train-status')?.textContent ?? ''), null, { timeout: 120_000 });
  check((await page.$$('#loss-chart')).length === 1, 'the loss chart shows once there are epochs');
  await fitsWidth('Train page after training');
  await page.click('#apply-run');
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  await page.screenshot({ path: join(artifacts, 'train-390-applied.png'), fullPage: true });
  await fitsWidth('Train page after "apply"');

  // And the Data page with an imported week run on it.
  await goTo('#page=data', '#import-week');
  await choose('#import-week', 'good.csv', weekCsv());
  await page.waitForSelector('#run-imported', { timeout: 10_000 });
  await page.click('#run-imported');
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  await page.screenshot({ path: join(artifacts, 'data-390-imported-week.png'), fullPage: true });
  await fitsWidth('Data page with an imported week run');
  check((await page.$$('#import-warnings')).length === 0, 'a plausible week shows no warning');

  // The same kind of week with its demand and household load in kW: it loads and runs, with a
  // warning beside it that names the columns and the fix.
  const inKw = (rows) => rows.map((r) => {
    const f = r.split(',');
    f[3] = (Number(f[3]) / 1000).toFixed(1);
    f[4] = (Number(f[4]) / 1000).toFixed(1);
    return f.join(',');
  });
  await choose('#import-week', 'kw.csv', weekCsv(336, inKw));
  await page.waitForSelector('#import-warnings', { timeout: 10_000 });
  const warned = await text('#import-warnings');
  const status = await text('#import-status');
  check(
    /^Loaded kw\.csv: 336 slots/.test(status) &&
      /space-heating demand is implausibly small for this building/.test(warned) &&
      /`q_heat_w` is in W \(kW instead of W\? multiply by 1000\)/.test(warned) &&
      /`p_el_w` is in W \(kW instead of W\? multiply by 1000\)/.test(warned),
    `a week in kW is loaded with a warning beside it (${status} ${warned})`,
  );
  const styled = await page.$eval('#import-warnings', (e) => e.classList.contains('note') && getComputedStyle(e).borderLeftStyle === 'solid');
  check(styled, 'the warning is styled as a warning');
  await page.click('#run-imported');
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  check((await page.$$('#import-warnings')).length === 1, 'the warning stays beside the result of the run');
  await page.screenshot({ path: join(artifacts, 'data-390-kw-week.png'), fullPage: true });
  await fitsWidth('Data page with a warned week');
} catch (e) {
  await failedWith(check, e, page, join(artifacts, 'data-390-failure.png'));
} finally {
  await browser.close();
}

check(pageErrors.length === 0, `no page errors ${pageErrors.length ? JSON.stringify(pageErrors) : ''}`);
finish('e2e-data', problems);
