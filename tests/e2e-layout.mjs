// The week explorer's layout on a phone, a tablet and a desktop: node tests/e2e-layout.mjs URL [ARTIFACT_DIR]
// At 390 × 844 (touch), 820 × 1180 (touch) and 1280 × 800 (mouse):
// - The first screen shows the week's result: the guided start is folded to one line of links
//   (unfolded by keyboard, remembered across a reload), and from a tablet up the results table
//   starts within the first viewport.
// - Tapping or pointing at each of the five charts shows the values at the cursor inside the
//   viewport, not over the point it explains, with every column (the "Why" too) uncut.
// - Every text drawn on a chart canvas (titles, legend, tick labels, row names, rule strips) lies
//   within the canvas, measured with the page's own font.
// - The modulation chart has one row per method (its name in the method's row).
// Exits non-zero on any failure or page error.
import { join } from 'node:path';
import { checker, cliArgs, failedWith, finish, launch, pageErrorsOf } from './harness.mjs';

const { url, artifacts } = cliArgs('e2e-layout.mjs');
const { problems, check } = checker();

const CHARTS = ['chart-price', 'chart-outside', 'chart-storage', 'chart-modulation', 'chart-demand'];
const SCREENS = [
  { width: 390, height: 844, touch: true },
  { width: 820, height: 1180, touch: true },
  { width: 1280, height: 800, touch: false },
];

const browser = await launch();

/** Texts drawn on a canvas that do not fit its width, measured with the canvas's font. */
const textsOutside = (page, id) =>
  page.$eval(`#${id}`, (canvas) => {
    const width = canvas.getBoundingClientRect().width;
    const texts = JSON.parse(canvas.getAttribute('data-texts') ?? '[]');
    const ctx = document.createElement('canvas').getContext('2d');
    const out = [];
    for (const t of texts) {
      ctx.font = `${t.font}px sans-serif`;
      const w = ctx.measureText(t.text).width;
      const left = t.centred ? t.x - w / 2 : t.x;
      if (left < -0.5 || left + w > width + 0.5) out.push(`"${t.text}" at ${left.toFixed(0)}–${(left + w).toFixed(0)} of ${width.toFixed(0)}`);
    }
    return { count: texts.length, out, texts: texts.map((t) => t.text) };
  });

for (const { width, height, touch } of SCREENS) {
  const at = `${width} px`;
  const context = await browser.newContext({ viewport: { width, height }, hasTouch: touch });
  const page = await context.newPage();
  const errors = pageErrorsOf(page);
  try {
    await page.goto(url, { waitUntil: 'load' });
    await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
    await page.waitForFunction(() => document.querySelectorAll('#results tbody tr').length >= 5, null, { timeout: 30_000 });

    // --- The first screen: the week's result, the guide folded beside it.
    const first = await page.evaluate(() => {
      const top = (sel) => document.querySelector(sel)?.getBoundingClientRect().top ?? Infinity;
      return {
        scrollY: window.scrollY,
        table: top('#results'),
        firstRow: document.querySelector('#results tbody tr')?.getBoundingClientRect().bottom ?? Infinity,
        chart: top('#chart-price'),
        guide: document.querySelector('#guide')?.getBoundingClientRect().height ?? 0,
        captionRight: document.querySelector('#results caption')?.getBoundingClientRect().right ?? Infinity,
        clientWidth: document.documentElement.clientWidth,
      };
    });
    check(first.scrollY === 0, `${at}: the page opens at its top`);
    if (width >= 820) {
      check(first.table < height, `${at}: the results table starts on the first screen (top ${Math.round(first.table)} < ${height})`);
      check(first.firstRow <= height, `${at}: its first row is on the first screen (${Math.round(first.firstRow)})`);
    } else {
      // On a phone the controls sit two columns wide and the header is shorter, so the results'
      // heading (at least its first three lines) is on the first screen; the rows follow on scrolling.
      check(first.table + 60 < height, `${at}: the results table's heading starts on the first screen (top ${Math.round(first.table)}, viewport ${height})`);
    }
    check(first.captionRight <= first.clientWidth + 0.5, `${at}: the results' heading wraps within the screen (right ${Math.round(first.captionRight)} ≤ ${first.clientWidth})`);
    console.log(`     ${at}: results table at ${Math.round(first.table)} px, first chart at ${Math.round(first.chart)} px (viewport ${height})`);
    const links = await page.$$eval('#guide-steps a', (as) => as.filter((a) => a.getBoundingClientRect().height > 0).length);
    check(links === 3, `${at}: the folded guide keeps its three links (${links}, ${Math.round(first.guide)} px high)`);
    const folded = await page.$eval('#guide-unfold', (b) => b.getAttribute('aria-expanded'));
    const foundHidden = await page.$$eval('#guide-steps p', (ps) => ps.every((p) => p.getBoundingClientRect().height === 0));
    check(folded === 'false' && foundHidden, `${at}: the guide starts folded (aria-expanded ${folded})`);
    // Unfolded from the keyboard, and remembered.
    await page.focus('#guide-unfold');
    await page.keyboard.press('Enter');
    await page.waitForFunction(() => document.querySelector('#guide-unfold')?.getAttribute('aria-expanded') === 'true', null, { timeout: 5_000 });
    const shown = await page.$$eval('#guide-steps p', (ps) => ps.every((p) => p.getBoundingClientRect().height > 0));
    check(shown, `${at}: Enter on "What the paper found" unfolds every step's text`);
    await page.reload();
    await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
    const kept = await page.$eval('#guide-unfold', (b) => b.getAttribute('aria-expanded'));
    check(kept === 'true', `${at}: unfolded stays unfolded after a reload (${kept})`);
    await page.click('#guide-unfold');
    await page.reload();
    await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
    await page.waitForFunction(() => document.querySelectorAll('#results tbody tr').length >= 5, null, { timeout: 30_000 });
    check((await page.$eval('#guide-unfold', (b) => b.getAttribute('aria-expanded'))) === 'false', `${at}: folded again, also after a reload`);

    // --- Every text drawn on a canvas fits it.
    for (const id of CHARTS) {
      const { count, out } = await textsOutside(page, id);
      check(count > 2 && out.length === 0, `${at}: ${id}: its ${count} texts lie within the canvas${out.length ? ` (cut: ${out.join('; ')})` : ''}`);
    }
    const title = await page.$eval('#chart-storage-desc', (e) => e.textContent.split(': ')[0]);
    const storage = await textsOutside(page, 'chart-storage');
    check(storage.texts.join(' ').startsWith(title), `${at}: the storage chart's whole title is drawn (${title})`);
    // The modulation: one row per method, named in it.
    const labels = await page.$$eval('#results tbody tr th[scope="row"]', (ths) => ths.map((t) => t.textContent.trim()));
    const modulation = await textsOutside(page, 'chart-modulation');
    check(labels.length >= 5 && labels.every((l) => modulation.texts.includes(l)), `${at}: the modulation chart has a row per method (${labels.join(', ')})`);
    const modDesc = await page.$eval('#chart-modulation-desc', (e) => e.textContent);
    check(labels.every((l) => modDesc.includes(`${l}: from `)), `${at}: the modulation chart's description names every method`);

    // --- The values at the cursor where the finger or pointer is.
    for (const id of CHARTS) {
      await page.$eval(`#${id}`, (c) => c.scrollIntoView({ block: 'center' }));
      const layer = await page.$(`#${id} ~ .cursor-layer`);
      const box = await layer.boundingBox();
      for (const fx of width >= 1280 ? [0.3, 0.75] : [0.6]) {
        const x = box.x + box.width * fx;
        const y = Math.min(Math.max(box.y + box.height * 0.5, 20), height - 20);
        if (touch) await page.touchscreen.tap(x, y);
        else await page.mouse.move(x, y);
        await page.waitForSelector('#readout-card:not([hidden]) #readout-table tbody tr', { timeout: 5_000 });
        const r = await page.evaluate(([x, y]) => {
          const card = document.querySelector('#readout-card');
          const c = card.getBoundingClientRect();
          // An empty reason (conventional control) has no box.
          const whys = [...card.querySelectorAll('td.why')].filter((w) => w.textContent !== '');
          const under = document.elementFromPoint(x, y);
          return {
            card: [c.left, c.top, c.right, c.bottom].map(Math.round),
            inside: c.left >= -0.5 && c.top >= -0.5 && c.right <= document.documentElement.clientWidth + 0.5 && c.bottom <= window.innerHeight + 0.5,
            covers: x >= c.left && x <= c.right && y >= c.top && y <= c.bottom,
            pointed: !!under?.closest('.cursor-layer'),
            cardFits: card.scrollWidth <= card.clientWidth + 1,
            whyFits: whys.every((w) => w.scrollWidth <= w.clientWidth + 1 && w.getBoundingClientRect().right <= c.right + 0.5 && w.getBoundingClientRect().left >= c.left - 0.5),
            why: whys.map((w) => w.textContent).join(' | ').slice(0, 80),
            rows: card.querySelectorAll('#readout-table tbody tr').length,
            time: card.querySelector('#readout-time')?.textContent ?? '',
          };
        }, [x, y]);
        const where = `${at}: ${id} at ${Math.round(x)},${Math.round(y)}`;
        check(r.inside, `${where}: the readout is inside the viewport (${r.card.join(', ')})`);
        check(!r.covers && r.pointed, `${where}: the readout does not cover the point it explains`);
        check(r.cardFits && r.whyFits, `${where}: every column of the readout is whole, "Why" too (${r.why}…)`);
        check(r.rows >= 5 && /\d{4}, \d\d:\d\d–\d\d:\d\d/.test(r.time), `${where}: every method at a dated half-hour (${r.rows} rows, ${r.time})`);
      }
    }
    await page.screenshot({ path: join(artifacts, `layout-${width}-readout.png`), fullPage: false });
    // The card closes, and the hint is back.
    await page.click('.readout-close');
    check(await page.$eval('#readout-card', (c) => c.hidden), `${at}: the readout closes`);
    check(errors.length === 0, `${at}: no page errors (${errors.join('; ')})`);
  } catch (e) {
    await failedWith(check, e, page, join(artifacts, `layout-${width}-failed.png`));
  }
  await context.close();
}
await browser.close();
finish('week explorer layout', problems);
