// The small teaching-tool items: node tests/e2e-teaching.mjs URL [ARTIFACT_DIR]
// - The guided start's "Reproduce Table 2" switches the Experiments page to the table2 preset when
//   that page is already open with another preset (from another link, and with the preset chosen in
//   the form while the link is the page's own).
// - Dates on the time axis: the week a trained model is applied to on Train (a scenario week), and
//   an imported week CSV with a time column; one with only a slot column says why it shows days.
// - The storage capacity in kWh/K beside J/K: the parameter form (following what is typed) and About.
// - Method names as people read them (PSC-ANN, not psc-ann) in every page's text, after a training
//   and a small experiment.
// Exits non-zero on any failure or page error.
import { join } from 'node:path';
import { checker, cliArgs, failedWith, finish, launch, pageErrorsOf, runSmallSmoke } from './harness.mjs';

const { url, artifacts } = cliArgs('e2e-teaching.mjs');

const { problems, check } = checker();

const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1100, height: 1400 } });
const pageErrors = pageErrorsOf(page);

/** The text of an element, or '' when there is none. */
const text = (selector) => page.$eval(selector, (e) => e.textContent).catch(() => '');
const goTo = async (hash, selector) => {
  await page.evaluate((h) => { location.hash = h; }, hash);
  await page.waitForSelector(selector, { timeout: 60_000 });
};
/** The text description of a chart's canvas (what a screen reader gets), '' without the chart. */
const chartDescription = (id) =>
  page.evaluate((id) => {
    const canvas = document.getElementById(id);
    return canvas ? (document.getElementById(canvas.getAttribute('aria-describedby'))?.textContent ?? '') : '';
  }, id);
const presetShown = () => page.$eval('#exp-preset', (s) => s.value);
const choose = (input, name, contents) => page.setInputFiles(input, { name, mimeType: 'text/csv', buffer: Buffer.from(contents) });

/** A week CSV: 336 half-hours from Monday 8 January 2018, with a time or only a slot column. */
const weekCsv = (column) => {
  const rows = [];
  const t0 = Date.UTC(2018, 0, 8);
  for (let i = 0; i < 336; i++) {
    const key = column === 'time' ? new Date(t0 + i * 1800_000).toISOString().slice(0, 16) : String(i);
    rows.push(`${key},${(30 + 12 * Math.sin((2 * Math.PI * i) / 48)).toFixed(2)},1.5,8000.0,1500.0`);
  }
  return [`${column},price_ct_kwh,t_out_c,q_heat_w,p_el_w`, ...rows].join('\n') + '\n';
};

/** Method codes (`psc-ann`, `psc`, `psc-rf-dagger`) in the page's visible text, model file names aside. */
const codesInText = () =>
  page.evaluate(() => {
    const found = document.body.innerText.match(/\bpsc(-ann|-rf|-gbdt)?(-dagger)?\b(?![-.]\w)/g) ?? [];
    return [...new Set(found)];
  });

try {
  await page.goto(`${url}#page=experiments&preset=smoke`, { waitUntil: 'load' });
  await page.evaluate(() => localStorage.clear());
  await page.reload();
  await page.waitForSelector('#exp-form', { timeout: 60_000 });
  await page.waitForSelector('#guide-step-experiments', { timeout: 10_000 });

  // The guide's third step on the open Experiments page, first from another preset's link.
  check((await presetShown()) === 'smoke', `the link opens Experiments with the smoke preset (${await presetShown()})`);
  await page.click('#guide-step-experiments');
  await page.waitForFunction(() => document.querySelector('#exp-preset')?.value === 'table2', null, { timeout: 5_000 }).catch(() => {});
  check((await presetShown()) === 'table2', `"Reproduce Table 2" on the open Experiments page selects table2 (${await presetShown()})`);
  // Then with another preset chosen in the form: the link is the page's own hash, which fires nothing.
  await page.selectOption('#exp-preset', 'figure1-small');
  await page.click('#guide-step-experiments');
  await page.waitForFunction(() => document.querySelector('#exp-preset')?.value === 'table2', null, { timeout: 5_000 }).catch(() => {});
  check((await presetShown()) === 'table2', `and again after figure1-small was chosen in the form (${await presetShown()})`);
  const weeks = await page.$eval('#exp-weeks', (e) => e.value);
  check(weeks.split(',').length === 20, `the form holds Table 2's 20 test weeks (${weeks})`);

  // The capacity in kWh/K: the parameter form and About.
  await goTo('#page=data', '#params-form');
  const capacity = await text('#p-cap-also');
  check(capacity === '= 42.0 kWh/K', `the form shows the default capacity in kWh/K too (${capacity})`);
  await page.fill('#p-cap', '3.6e7');
  await page.dispatchEvent('#p-cap', 'change');
  const typed = await text('#p-cap-also');
  check(typed === '= 10.0 kWh/K', `3.6e7 J/K typed is shown as 10.0 kWh/K (${typed})`);
  await page.click('#params-reset');

  // An imported week CSV with times: dated axes; with slots only: the page says why not.
  await choose('#import-week', 'dated.csv', weekCsv('time'));
  await page.waitForSelector('#run-imported', { timeout: 10_000 });
  const datedNote = await text('#import-axis-note');
  check(/from Mon 8 Jan 2018/.test(datedNote), `an imported week with a time column is dated (${datedNote})`);
  await page.click('#run-imported');
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  const imported = await chartDescription('chart-price');
  check(/along the week Mon 8 Jan 2018 – Sun 14 Jan 2018/.test(imported), `its price chart runs along its dates (${imported.slice(0, 120)}…)`);
  const importedCaption = await text('#results caption');
  check(/dated\.csv from Mon 8 Jan 2018/.test(importedCaption), `the results' caption gives its first day (${importedCaption})`);
  await page.screenshot({ path: join(artifacts, 'teaching-imported-week.png'), fullPage: true });
  await choose('#import-week', 'slots.csv', weekCsv('slot'));
  await page.waitForFunction(() => /slots\.csv/.test(document.querySelector('#import-status')?.textContent ?? ''), null, { timeout: 10_000 });
  const slotsNote = await text('#import-axis-note');
  check(/slot column/.test(slotsNote) && /count\s+days/.test(slotsNote) && /time column/.test(slotsNote), `one with only a slot column says why the axes count days (${slotsNote})`);

  await goTo('#page=about', '#paper-reference');
  const about = await text('#about-capacity');
  check(about === '(42.0 kWh/K)', `About gives the capacity in kWh/K from the same conversion (${about})`);

  // Train: a small network, applied to week 2 of 2021 (Friday 8 – Thursday 14 January).
  await goTo('#page=train&prices=2021', '#train-form');
  for (const [id, v] of [['#train-weeks', '1'], ['#train-layers', '1'], ['#train-neurons', '8'], ['#train-epochs', '2']]) {
    await page.fill(id, v);
    await page.dispatchEvent(id, 'change');
  }
  await page.click('#train-start');
  await page.waitForFunction(() => /^Trained/.test(document.querySelector('#train-status')?.textContent ?? ''), null, { timeout: 120_000 });
  await page.selectOption('#apply-week', '2');
  await page.click('#apply-run');
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  const applied = await chartDescription('chart-price');
  check(/along the week Fri 8 Jan 2021 – Thu 14 Jan 2021/.test(applied), `the applied week's charts run along its dates (${applied.slice(0, 120)}…)`);
  const trainCodes = await codesInText();
  check(trainCodes.length === 0, `Train shows no method codes (${trainCodes.join(', ') || 'none'})`);
  await page.screenshot({ path: join(artifacts, 'teaching-train-applied.png'), fullPage: true });

  // A small experiment: its tables and chart description name the methods as people read them.
  await runSmallSmoke(page);
  const rowNames = await page.$$eval('#exp-results tbody th', (ths) => ths.map((th) => th.textContent));
  check(rowNames.includes('PSC-ANN') && rowNames.includes('PSC') && rowNames.includes('Optimal control'), `the method table names PSC-ANN, PSC and optimal control (${[...new Set(rowNames)].join(', ')})`);
  const expCodes = await codesInText();
  check(expCodes.length === 0, `Experiments shows no method codes (${expCodes.join(', ') || 'none'})`);
  for (const [hash, selector] of [['#page=week', '#results tbody tr'], ['#page=data', '#params-form'], ['#page=about', '#paper-reference']]) {
    await goTo(hash, selector);
    const codes = await codesInText();
    check(codes.length === 0, `${hash} shows no method codes (${codes.join(', ') || 'none'})`);
  }
} catch (e) {
  await failedWith(check, e, page, join(artifacts, 'teaching-failure.png'));
} finally {
  await browser.close();
}

check(pageErrors.length === 0, `no page errors ${pageErrors.length ? JSON.stringify(pageErrors) : ''}`);
finish('e2e-teaching', problems);
