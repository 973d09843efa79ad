// Browser test of what the app says about what it did not use: node tests/e2e-links.mjs URL [ARTIFACT_DIR]
// At 390, 820 and 1280 px:
// - an edited week explorer link (`cluster=33&week=99&colour=red`) names each value it did not use
//   and what it shows instead, the selects and the URL show the values used, and the note goes
//   once the reader picks another setting;
// - the keyboard cursor's screen-reader text follows the week shown after a change of week;
// - the Train and Experiments pages name their link's bad values and unknown keys the same way;
// - an imported week CSV says why PSC-ANN is missing and runs it with the chosen cluster's shipped
//   model when asked;
// and nothing is wider than the screen.
import { join } from 'node:path';
import { checker, cliArgs, failedWith, finish, launch, pageErrorsOf } from './harness.mjs';

const { url, artifacts } = cliArgs('e2e-links.mjs');
const base = url.split('#')[0];
const { problems, check } = checker();

/** A week CSV in the project's format: a week of half-hours from Monday 8 January 2018. */
const weekCsv = () => {
  const rows = [];
  const t0 = Date.UTC(2018, 0, 8);
  for (let i = 0; i < 336; i++) {
    const t = new Date(t0 + i * 1800_000).toISOString().slice(0, 16);
    rows.push(`${t},${(30 + 12 * Math.sin((2 * Math.PI * i) / 48)).toFixed(2)},1.5,8000.0,1500.0`);
  }
  return ['time,price_ct_kwh,t_out_c,q_heat_w,p_el_w', ...rows].join('\n') + '\n';
};

const text = (page, selector) => page.$eval(selector, (e) => e.textContent);
const overflow = (page) =>
  page.evaluate(() => Math.max(0, document.documentElement.scrollWidth - document.documentElement.clientWidth));
const methods = (page) => page.$$eval('#results tbody tr', (rows) => rows.map((r) => r.getAttribute('data-method')));
/** Opens a link afresh (a new document, as a pasted link would). */
const open = async (page, hash, selector) => {
  await page.goto('about:blank');
  await page.goto(`${base}${hash}`, { waitUntil: 'load' });
  await page.waitForSelector(selector, { timeout: 60_000 });
};
const captionHas = (page, re) =>
  page.waitForFunction((src) => new RegExp(src).test(document.querySelector('#results caption')?.textContent ?? ''), re.source, {
    timeout: 30_000,
  });

const browser = await launch();
for (const width of [390, 820, 1280]) {
  const at = `${width} px`;
  const page = await browser.newPage({ viewport: { width, height: 900 } });
  const errors = pageErrorsOf(page);
  try {
    // The week explorer: every value not used is named, with what is shown instead.
    await open(page, '#page=week&cluster=33&week=99&colour=red', '#results tbody tr');
    await page.waitForSelector('#link-note', { timeout: 10_000 });
    const note = await text(page, '#link-note');
    check(
      note.includes("The link's cluster=33 is not a cluster (25, 50 or 80): showing cluster 50.") &&
        note.includes("The link's week=99 is not a heating week (1–12, 39–52): showing week 2.") &&
        note.includes("The link's colour=red is not a setting of the week explorer: it was left out."),
      `${at}: the week explorer names what of its link it did not use (${note})`,
    );
    const [cluster, week] = [await page.inputValue('#cluster'), await page.inputValue('#week')];
    check(cluster === '50' && week === '2', `${at}: the selects show what is used (cluster ${cluster}, week ${week})`);
    const hash = new URL(page.url()).hash;
    check(hash.includes('cluster=50') && hash.includes('week=2&') && !hash.includes('colour'), `${at}: the URL says what is shown (${hash})`);
    check((await overflow(page)) === 0, `${at}: the page with the note fits the screen`);
    await page.screenshot({ path: join(artifacts, `links-${width}-week.png`), fullPage: false });

    // The cursor's screen-reader text on week 2, then after a change of week.
    const layer = '#chart-price ~ .cursor-layer';
    await page.focus(layer);
    await page.keyboard.press('Home');
    await page.keyboard.press('PageUp');
    const before = await page.$eval(layer, (e) => e.getAttribute('aria-valuetext'));
    await page.selectOption('#week', '40');
    await captionHas(page, /week 40/);
    await page.waitForFunction((s) => document.querySelector(s)?.getAttribute('aria-valuetext') !== null, layer);
    const after = await page.$eval(layer, (e) => e.getAttribute('aria-valuetext'));
    const heading = await text(page, '#readout-time');
    check(
      before !== after && heading === `At ${after}` && /Oct 2021, 00:00–00:30$/.test(after ?? ''),
      `${at}: the cursor's text follows the week shown (${before} → ${after}; readout: ${heading})`,
    );
    check((await page.$$('#link-note')).length === 0, `${at}: the link's note goes once another week is chosen`);

    // The Train page: a bad number and a key it does not read.
    await open(page, '#page=train&epochs=many&week=2', '#train-status');
    const train = await text(page, '#train-status');
    check(
      train.includes("The link's epochs=many is not a whole number: showing epochs 20.") &&
        train.includes("The link's week=2 is not a setting of the Train page: it was left out."),
      `${at}: the Train page names what of its link it did not use (${train})`,
    );
    check((await page.inputValue('#train-epochs')) === '20', `${at}: the Train form shows the epochs used`);

    // The Experiments page: a preset that is none and a cluster that is none.
    await open(page, '#page=experiments&preset=nope&clusters=25,99', '#exp-status');
    const exp = await text(page, '#exp-status');
    check(
      /The link's preset=nope is not a preset \(smoke, .*\): showing preset smoke\./.test(exp) &&
        exp.includes("The link's clusters=99 is not a cluster (25, 50 or 80): left out of clusters."),
      `${at}: the Experiments page names what of its link it did not use (${exp})`,
    );
    check((await overflow(page)) === 0, `${at}: the Experiments page with the note fits the screen`);

    // The Data page: an imported week runs without PSC-ANN, says why, and runs it when asked.
    await open(page, '#page=data', '#import-week');
    await page.setInputFiles('#import-week', { name: 'week.csv', mimeType: 'text/csv', buffer: Buffer.from(weekCsv()) });
    await page.waitForSelector('#run-imported', { timeout: 10_000 });
    await page.selectOption('#import-cluster', '80');
    await page.click('#run-imported');
    await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
    const without = await methods(page);
    const why = await text(page, '#imported-model-note');
    check(!without.includes('psc-ann') && without.length === 4, `${at}: the imported week runs the four methods without a model (${without})`);
    check(
      why.startsWith("PSC-ANN is not in these results: the file names no cluster's trained model, and PSC-ANN needs one.") &&
        why.includes('80 kWh/(m²·a) cluster'),
      `${at}: the note says why PSC-ANN is missing (${why})`,
    );
    const offer = await text(page, '#run-imported-ann');
    check(/80 kWh\/\(m²·a\)/.test(offer), `${at}: the chosen cluster's model is offered (${offer})`);
    check((await overflow(page)) === 0, `${at}: the Data page with the note fits the screen`);
    await page.click('#run-imported-ann');
    await page.waitForSelector('#results tbody tr[data-method="psc-ann"]', { timeout: 60_000 });
    const ran = await text(page, '#imported-model-note');
    check(
      ran.startsWith("PSC-ANN runs the app's model of the 80 kWh/(m²·a) cluster") && (await page.$$('#run-imported-ann')).length === 0,
      `${at}: PSC-ANN runs with the shipped model, and the note says what it is (${ran})`,
    );
    check((await methods(page)).length === 5, `${at}: five methods once PSC-ANN ran`);
    await page.screenshot({ path: join(artifacts, `links-${width}-imported.png`), fullPage: true });
    check((await overflow(page)) === 0, `${at}: the Data page with PSC-ANN's row fits the screen`);
  } catch (e) {
    await failedWith(check, e, page, join(artifacts, `links-${width}-failure.png`));
  }
  check(errors.length === 0, `${at}: no page errors (${errors.join('; ')})`);
  await page.close();
}
await browser.close();
finish('e2e-links', problems);
