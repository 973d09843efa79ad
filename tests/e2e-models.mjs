// Browser test of the paper on the first page: node tests/e2e-models.mjs URL [ARTIFACT_DIR]
// On a first visit (fresh profile, nothing stored), the week explorer shows five methods, PSC-ANN
// among them with the app's shipped model of the week's cluster (and says what that model was trained
// on), also after switching to another cluster; the models are files beside the page, each fetched
// when its cluster is first shown; a model that cannot be fetched leaves the other four methods, a
// message that says so and no panic; the Experiments page shows the precomputed Table 2
// and Figure 1 beside the paper's numbers before anything is run, and "Run Table 2 live" starts that
// preset in the workers (then cancelled). Exits non-zero on any failure or page error.
import { join } from 'node:path';
import { checker, cliArgs, finish, launch, pageErrorsOf } from './harness.mjs';

const { url, artifacts } = cliArgs('e2e-models.mjs');

const { problems, check } = checker();

const browser = await launch();
const context = await browser.newContext({ viewport: { width: 1280, height: 1400 } });
const page = await context.newPage();
const pageErrors = pageErrorsOf(page);
/** The model files the page itself asked for (not the service worker's precache), in order. */
const modelRequests = [];
page.on('request', (r) => {
  const file = /\/models\/([^/?#]+)$/.exec(r.url())?.[1];
  if (file && !r.serviceWorker()) modelRequests.push(file);
});

/** The week explorer's rows as {method, cost, comfort}. */
const readTable = () =>
  page.$$eval('#results tbody tr', (rows) =>
    rows.map((tr) => ({
      method: tr.dataset.method,
      cost: Number(tr.querySelector('.cost')?.textContent),
      comfort: Number(tr.querySelector('.comfort')?.textContent),
    })),
  );

const FIVE = ['conventional', 'psc', 'optimal', 'mpc', 'psc-ann'];

const checkFive = async (label) => {
  const rows = await readTable();
  const methods = rows.map((r) => r.method);
  check(
    rows.length === 5 && FIVE.every((m) => methods.includes(m)),
    `${label}: the results table has the five methods (${methods.join(', ')})`,
  );
  const ann = rows.find((r) => r.method === 'psc-ann');
  const conventional = rows.find((r) => r.method === 'conventional');
  check(ann && ann.cost > 0 && Number.isFinite(ann.cost), `${label}: PSC-ANN has a weekly cost (${ann?.cost} €)`);
  check(ann && ann.comfort === 0, `${label}: PSC-ANN keeps comfort (${ann?.comfort} K·h)`);
  check(ann && conventional && ann.cost < conventional.cost, `${label}: PSC-ANN is cheaper than conventional control (${ann?.cost} < ${conventional?.cost} €)`);
  return rows;
};

try {
  // First visit: nothing in local storage, no model trained.
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
  await page.waitForFunction(() => document.querySelectorAll('#results tbody tr').length >= 5, null, { timeout: 30_000 }).catch(() => {});
  const stored = await page.evaluate(() => Object.keys(localStorage).filter((k) => /model/i.test(k)));
  check(stored.length === 0, `first visit: no model in local storage (${stored.join(', ') || 'none'})`);
  await checkFive('first week');
  check(
    modelRequests.join(' ') === 'psc-ann-c50.json',
    `first week: the page fetched its cluster's model only (${modelRequests.join(', ') || 'none'})`,
  );
  const note = (await page.textContent('#shipped-model-note').catch(() => '')) ?? '';
  check(
    /cluster/.test(note) && /building 0/.test(note) && /week 2 is not among them/.test(note),
    `first week: the page says what the shipped model was trained on (${note.trim().slice(0, 160)}…)`,
  );
  await page.screenshot({ path: join(artifacts, 'models-week.png'), fullPage: true });

  // Another cluster: its own shipped model.
  await page.selectOption('#cluster', '80');
  const runButton = await page.$('#run');
  if (runButton && (await runButton.isEnabled())) await runButton.click();
  await page.waitForFunction(() => /cluster 80/.test(document.querySelector('#results caption')?.textContent ?? ''), null, { timeout: 60_000 });
  await page.waitForFunction(() => document.querySelectorAll('#results tbody tr').length >= 5, null, { timeout: 30_000 }).catch(() => {});
  await checkFive('cluster 80');
  const note80 = (await page.textContent('#shipped-model-note').catch(() => '')) ?? '';
  check(/80 kWh/.test(note80), `cluster 80: the note names the 80 kWh cluster's model (${note80.trim().slice(0, 80)}…)`);
  check(
    modelRequests.join(' ') === 'psc-ann-c50.json psc-ann-c80.json',
    `cluster 80: its model was fetched when it was first shown (${modelRequests.join(', ')})`,
  );

  // A model that cannot be fetched (no service worker to answer from its cache): the other
  // methods, a message saying which file failed, and no panic.
  const blocked = await browser.newContext({ viewport: { width: 1280, height: 1400 }, serviceWorkers: 'block' });
  await blocked.route('**/models/psc-ann-c25.json', (r) => r.abort());
  const broken = await blocked.newPage();
  const panics = [];
  broken.on('pageerror', (e) => panics.push(e.message));
  await broken.goto(url.replace(/#.*$/, '') + '#page=week&cluster=25', { waitUntil: 'load' });
  await broken.waitForSelector('.failures li', { timeout: 60_000 });
  const failure = (await broken.textContent('.failures li')) ?? '';
  check(
    /PSC-ANN could not run: its model could not be fetched from models\/psc-ann-c25\.json/.test(failure),
    `blocked model: the page says which file failed (${failure.trim()})`,
  );
  const shown = await broken.$$eval('#results tbody tr', (rows) => rows.map((tr) => tr.dataset.method));
  check(
    shown.join(' ') === 'conventional psc optimal mpc',
    `blocked model: the other four methods are shown (${shown.join(', ')})`,
  );
  const brokenNote = (await broken.textContent('#shipped-model-note').catch(() => '')) ?? '';
  check(/could not be loaded/.test(brokenNote), `blocked model: the note says so (${brokenNote.trim().slice(0, 100)}…)`);
  check(panics.length === 0, `blocked model: no page errors (${panics.join(' | ') || 'none'})`);
  await broken.screenshot({ path: join(artifacts, 'models-blocked.png'), fullPage: true });
  await blocked.close();

  // The Experiments page before anything is run.
  await page.goto(url.replace(/#.*$/, '') + '#page=experiments', { waitUntil: 'load' });
  await page.waitForSelector('#paper-table2 tbody tr', { timeout: 30_000 });
  check((await page.$('#exp-results')) === null, 'experiments: nothing has been run (no live results table)');
  const t2 = await page.$$eval('#paper-table2 tbody tr', (rows) =>
    rows.map((tr) => ({
      week: tr.querySelector('th').textContent.trim(),
      ours: [...tr.querySelectorAll('td.ours')].map((td) => td.textContent.trim()),
      paper: [...tr.querySelectorAll('td.paper')].map((td) => td.textContent.trim()),
    })),
  );
  check(t2.length === 21, `experiments: Table 2 has 20 weeks and the average (${t2.length} rows)`);
  const avg = t2.find((r) => r.week === 'average');
  check(
    avg && avg.paper.slice(0, 4).join(' ') === '202.44 234.90 225.30 220.05',
    `experiments: the paper's column holds its Table 2 averages (${avg?.paper.join(' ')})`,
  );
  check(
    avg && avg.ours.slice(0, 4).every((v) => Number(v) > 0),
    `experiments: our precomputed averages are beside them (${avg?.ours.join(' ')})`,
  );
  const week2 = t2.find((r) => r.week === '2');
  check(week2 && week2.paper[3] === '178.63', `experiments: week 2, the paper's PSC-ANN 178.63 € (${week2?.paper[3]})`);
  const heads = await page.$$eval('#paper-table2 thead th', (ths) => ths.map((th) => th.textContent.trim()));
  check(heads.filter((h) => h === 'paper').length === 5 && heads.filter((h) => h === 'ours').length === 5, `experiments: an ours and a paper column per method (${heads.join(' | ')})`);
  const f1 = await page.$$eval('#paper-figure1 tbody tr', (rows) =>
    rows.map((tr) => [...tr.querySelectorAll('td')].map((td) => td.textContent.trim())),
  );
  check(f1.length === 3 && f1.every((r) => r.length === 8), `experiments: Figure 1 has a row per cluster (${f1.length})`);
  check(
    f1.length === 3 && f1[0][7] === '+4.7 % *' && f1[2][7] === '+1.0 % *',
    `experiments: Figure 1's paper column gives PSC-ANN over PSC from the text (${f1.map((r) => r[7]).join(', ')})`,
  );
  await page.screenshot({ path: join(artifacts, 'models-experiments.png'), fullPage: true });

  // Run it live: one click starts the preset; then cancel.
  await page.click('#paper-run-table2');
  await page.waitForFunction(() => document.querySelector('#exp-cancel') && !document.querySelector('#exp-cancel').disabled, null, { timeout: 15_000 });
  const preset = await page.$eval('#exp-preset', (s) => s.value);
  check(preset === 'table2', `experiments: "Run Table 2 live" selects the table2 preset (${preset})`);
  check(/preset=table2/.test(await page.evaluate(() => location.hash)), 'experiments: the link names the running preset');
  await page.click('#exp-cancel');
  await page.waitForFunction(() => /Cancelled/.test(document.querySelector('#exp-status')?.textContent ?? ''), null, { timeout: 15_000 });
  check(true, 'experiments: the live run can be cancelled');
} catch (e) {
  check(false, `unexpected error: ${e.stack ?? e}`);
}
check(pageErrors.length === 0, `no page errors (${pageErrors.join(' | ') || 'none'})`);
await browser.close();
finish('e2e-models', problems);
