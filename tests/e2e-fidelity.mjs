// Fidelity to the paper's Table 2 on the Experiments page: node tests/e2e-fidelity.mjs URL [ARTIFACT_DIR]
// Before anything is run, the page shows r, MAPE, r of the savings and both averages of our shipped
// table2 run for the four methods, above the side-by-side Table 2, with the sentence on what causes
// the difference. A small Table 2 run of the user's own gets the same table; a 25 kWh run does not.
// Exits non-zero on any failure or page error.
import { join } from 'node:path';
import { checker, cliArgs, failedWith, finish, launch, pageErrorsOf } from './harness.mjs';

const { url, artifacts } = cliArgs('e2e-fidelity.mjs');

const { problems, check } = checker();

const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1280, height: 1400 } });
const pageErrors = pageErrorsOf(page);

/** The rows of a fidelity table: method and its cells as text. */
const rowsOf = (id) =>
  page.$$eval(`#${id} tbody tr`, (trs) =>
    trs.map((tr) => ({
      method: tr.dataset.method,
      cells: [...tr.querySelectorAll('th, td')].map((c) => c.textContent.trim()),
    })),
  );

/** A correlation cell is `–` or a number in [−1, 1]. */
const correlationOk = (text) => text === '–' || (Math.abs(Number(text)) <= 1 && /^[+-]\d\.\d\d$/.test(text));

try {
  await page.goto(`${url}#page=experiments`, { waitUntil: 'load' });
  await page.waitForSelector('#paper-fidelity tbody tr', { timeout: 60_000 });
  const shipped = await rowsOf('paper-fidelity');
  check(
    shipped.map((r) => r.method).join(',') === 'optimal,conventional,psc,psc-ann',
    `the shipped run's fidelity has the four methods of Table 2 (${shipped.map((r) => r.method)})`,
  );
  check(shipped.every((r) => r.cells[1] === '20'), 'each is compared on the paper\'s 20 weeks');
  check(shipped.every((r) => correlationOk(r.cells[2]) && correlationOk(r.cells[4])), `every r is in [−1, 1] (${shipped.map((r) => r.cells[2])})`);
  const conventional = shipped.find((r) => r.method === 'conventional');
  check(conventional?.cells[5] === '235.52' && conventional?.cells[6] === '234.90', `conventional control: 235.52 € ours, 234.90 € the paper's (${conventional?.cells})`);
  check(/%$/.test(conventional?.cells[3] ?? ''), `MAPE in per cent (${conventional?.cells[3]})`);
  const cause = await page.$eval('#paper-fidelity-cause', (p) => p.textContent);
  check(/annual factor/.test(cause) && /household/.test(cause), 'the cause of the difference is named');
  const above = await page.evaluate(() => {
    const f = document.getElementById('paper-fidelity');
    const t = document.getElementById('paper-table2');
    return !!(f && t && f.compareDocumentPosition(t) & Node.DOCUMENT_POSITION_FOLLOWING);
  });
  check(above, 'the fidelity table comes before the side-by-side Table 2');
  await page.screenshot({ path: join(artifacts, 'fidelity-shipped.png'), fullPage: false });

  // The user's own small Table 2 run: 1 building, weeks 2 and 42.
  await page.selectOption('#exp-preset', 'table2');
  for (const [id, v] of [['#exp-weeks', '2,42'], ['#exp-buildings', '1'], ['#exp-training-weeks', '2'], ['#exp-runs', '1'], ['#exp-epochs', '2']]) {
    await page.fill(id, v);
    await page.dispatchEvent(id, 'change');
  }
  await page.click('#exp-clear');
  await page.click('#exp-start');
  await page.waitForSelector('#exp-results tbody tr', { timeout: 300_000 });
  const own = await rowsOf('exp-fidelity');
  check(own.length === 4 && own.every((r) => r.cells[1] === '2'), `the own run's fidelity: 4 methods on 2 weeks (${JSON.stringify(own)})`);
  check(own.every((r) => correlationOk(r.cells[2])), 'its r are in [−1, 1] (two weeks: ±1)');
  const note = await page.$eval('#exp-fidelity-note', (p) => p.textContent);
  check(/not run in week\(s\) 1, 3/.test(note), `the paper's other weeks are named as not run (${note.slice(0, 160)}…)`);
  await page.screenshot({ path: join(artifacts, 'fidelity-own.png'), fullPage: true });
} catch (e) {
  await failedWith(check, e, page, join(artifacts, 'fidelity-failure.png'));
} finally {
  await browser.close();
}

check(pageErrors.length === 0, `no page errors ${pageErrors.length ? JSON.stringify(pageErrors) : ''}`);
finish('e2e-fidelity', problems);
