// What every browser test shares: its arguments, checks that print and collect, Debian's Chromium,
// the page errors it watches and the exit status. Each test file: node tests/NAME.mjs URL [ARTIFACT_DIR].
import { chromium } from 'playwright-core';
import { mkdirSync } from 'node:fs';

/** The served app's URL and the artifact directory (created), or a usage message and exit 2. */
export function cliArgs(script) {
  const url = process.argv[2];
  const artifacts = process.argv[3] ?? 'tests/artifacts';
  if (!url) {
    console.error(`usage: node tests/${script} URL [ARTIFACT_DIR]`);
    process.exit(2);
  }
  mkdirSync(artifacts, { recursive: true });
  return { url, artifacts };
}

/** `check(ok, what)` prints `ok`/`FAIL` and keeps every failure in `problems`. */
export function checker() {
  const problems = [];
  const check = (ok, what) => {
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
    if (!ok) problems.push(what);
  };
  return { problems, check };
}

/** Headless Debian Chromium (`CHROMIUM` names another binary). */
export const launch = () =>
  chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
  });

/** Uncaught exceptions and console errors of `page`, collected as they happen. */
export function pageErrorsOf(page) {
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(`console: ${m.text()}`);
  });
  return errors;
}

/** Prints the verdict and exits non-zero if any check failed. */
export function finish(name, problems) {
  if (problems.length) {
    console.error(`${name}: ${problems.length} problem(s):\n- ${problems.join('\n- ')}`);
    process.exit(1);
  }
  console.log(`${name}: all checks passed`);
}

/** An exception that ended a test early: a failed check with its stack, and a screenshot at `path`. */
export async function failedWith(check, e, page, path) {
  check(false, `exception: ${e.stack ?? e}`);
  await page.screenshot({ path, fullPage: true }).catch(() => {});
}

/**
 * Runs the smallest `smoke` experiment (week 2, building 1, two training weeks, one run, two epochs)
 * on the Experiments page, after clearing the stored results, and waits for its table.
 */
export async function runSmallSmoke(page) {
  await page.evaluate(() => { location.hash = '#page=experiments'; });
  await page.waitForSelector('#exp-form', { timeout: 60_000 });
  await page.selectOption('#exp-preset', 'smoke');
  for (const [id, v] of [['#exp-weeks', '2'], ['#exp-buildings', '1'], ['#exp-training-weeks', '2'], ['#exp-runs', '1'], ['#exp-epochs', '2']]) {
    await page.fill(id, v);
    await page.dispatchEvent(id, 'change');
  }
  await page.click('#exp-clear');
  await page.click('#exp-start');
  await page.waitForSelector('#exp-results tbody tr', { timeout: 240_000 });
}
