// Browser test of imported prices' own calendar at 390, 820 and 1280 px: node tests/e2e-calendar.mjs URL [ARTIFACT_DIR]
// A SMARD export of January 2025 (cheap weekends) is imported on the Data page and used in the week
// explorer's week 2. Week 2 is 1 January + 7 days: Wednesday 8 – Tuesday 14 January 2025, while
// the scenario's week 2 (weather and demand) is Friday 8 – Thursday 14 January 2021. The caption,
// the readout at the cursor, the cursor's text for screen readers and the charts' descriptions
// name 2025's days and weekdays and say that weather and demand are the scenario's; the weekend
// the readout names is the one the prices are cheap on.
import { join } from 'node:path';
import { checker, cliArgs, failedWith, finish, launch, pageErrorsOf } from './harness.mjs';

const { url, artifacts } = cliArgs('e2e-calendar.mjs');
const { problems, check } = checker();

const WEEKDAYS = ['Sun', 'Mon', 'Tue', 'Wed', 'Thu', 'Fri', 'Sat'];
const MONTHS = ['Jan', 'Feb', 'Mar', 'Apr', 'May', 'Jun', 'Jul', 'Aug', 'Sep', 'Oct', 'Nov', 'Dec'];
const WEEKEND_EUR = 10;
const WORKDAY_EUR = 100;

/**
 * A German SMARD export of hourly day-ahead prices from 1 to 20 January 2025 (CET all along):
 * 10 €/MWh on Saturdays and Sundays, 100 €/MWh with a small daily wave on the other days.
 */
const smardJanuary2025 = () => {
  const p = (n) => String(n).padStart(2, '0');
  const rows = ['Datum;Anfang;Ende;Deutschland/Luxemburg [€/MWh] Originalauflösungen'];
  for (let day = 1; day <= 20; day++) {
    const weekend = [0, 6].includes(new Date(Date.UTC(2025, 0, day)).getUTCDay());
    for (let hour = 0; hour < 24; hour++) {
      const price = weekend ? WEEKEND_EUR : WORKDAY_EUR + 5 * Math.sin((2 * Math.PI * hour) / 24);
      rows.push(`${p(day)}.01.2025;${p(hour)}:00;${p((hour + 1) % 24)}:00;${price.toFixed(2).replace('.', ',')}`);
    }
  }
  return rows.join('\n') + '\n';
};

/** `Thu 9 Jan 2025` of a day of January `year`, as JavaScript's calendar has it. */
const dateOf = (year, day) => `${WEEKDAYS[new Date(Date.UTC(year, 0, day)).getUTCDay()]} ${day} ${MONTHS[0]} ${year}`;

const browser = await launch();
try {
  for (const width of [390, 820, 1280]) {
    const at = `${width} px`;
    const page = await browser.newPage({ viewport: { width, height: 900 } });
    const errors = pageErrorsOf(page);
    const text = (selector) => page.$eval(selector, (e) => e.textContent);
    try {
      await page.goto(`${url}#page=week&cluster=50&building=1&week=2&tariff=scaled&prices=2021&weather=average&end=free`);
      await page.waitForSelector('#results tbody tr', { timeout: 60_000 });
      await page.evaluate(() => { location.hash = '#page=data'; });
      await page.waitForSelector('#import-prices', { timeout: 60_000 });
      await page.setInputFiles('#import-prices', { name: 'smard-jan-2025.csv', mimeType: 'text/csv', buffer: Buffer.from(smardJanuary2025()) });
      await page.waitForFunction(() => /^Loaded smard-jan-2025\.csv/.test(document.querySelector('#import-status')?.textContent ?? ''), null, { timeout: 20_000 });
      const loaded = await text('#import-status');
      check(
        /Week 2 of the week explorer is priced with Wed 8 Jan – Tue 14 Jan 2025 .*Its charts are dated by these days, with weather and demand of week 2 of the scenario \(2021 calendar\)\./.test(loaded),
        `${at}: the import says which days price and date week 2, and where weather and demand come from (${loaded})`,
      );
      await page.click('#use-prices');
      await page.waitForSelector('#use-prices-status');
      await page.click('#use-prices-week');
      await page.waitForFunction(() => /imported prices from smard-jan-2025\.csv/.test(document.querySelector('#results caption')?.textContent ?? ''), null, { timeout: 60_000 });

      const caption = await text('#results caption');
      check(
        /week 2 \(imported prices from smard-jan-2025\.csv of Wed 8 Jan – Tue 14 Jan 2025, .*\); weather and demand of week 2 of the scenario \(2021 calendar\)$/.test(caption),
        `${at}: the caption names the prices' days and where weather and demand come from (${caption})`,
      );

      // Hover the price chart: the readout names a day of 2025 and the scenario's day of 2021.
      const layer = await page.$('#chart-price ~ .cursor-layer');
      await layer.scrollIntoViewIfNeeded();
      const box = await layer.boundingBox();
      await page.mouse.move(box.x + box.width * 0.4, box.y + box.height * 0.5);
      await page.waitForSelector('#readout-table tbody tr', { timeout: 5_000 });
      const hovered = await text('#readout-time');
      const m = /^At (\w{3}) (\d{1,2}) Jan 2025, \d\d:\d\d–\d\d:\d\d \(imported prices; weather and demand of (\w{3}) (\d{1,2}) Jan 2021, week 2 of the scenario\)$/.exec(hovered);
      check(
        m && `${m[1]} ${m[2]} Jan 2025` === dateOf(2025, Number(m[2])) && `${m[3]} ${m[4]} Jan 2021` === dateOf(2021, Number(m[4])) && m[2] === m[4],
        `${at}: the readout names the prices' day of 2025 and the scenario's day of 2021 with their weekdays (${hovered})`,
      );

      // The keys: the week's first and last half-hours, and its weekend, the cheap days.
      await page.focus('#chart-price ~ .cursor-layer');
      const readoutAt = async (keys) => {
        for (const key of keys) await page.keyboard.press(key);
        return { time: await text('#readout-time'), inputs: await text('#readout-inputs') };
      };
      const first = await readoutAt(['Home']);
      check(first.time.startsWith('At Wed 8 Jan 2025, 00:00–00:30 (imported prices; weather and demand of Fri 8 Jan 2021, '), `${at}: Home shows the week's first half-hour (${first.time})`);
      const valuetext = await page.$eval('#chart-price ~ .cursor-layer', (e) => e.getAttribute('aria-valuetext'));
      check(/^Wed 8 Jan 2025, 00:00/.test(valuetext ?? ''), `${at}: the cursor tells screen readers the prices' date (${valuetext})`);
      const last = await readoutAt(['End']);
      check(last.time.startsWith('At Tue 14 Jan 2025, 23:30–00:00 (imported prices; weather and demand of Thu 14 Jan 2021, '), `${at}: End shows the week's last half-hour (${last.time})`);
      const price = (inputs) => Number(/^price (-?[\d.]+) ct\/kWh/.exec(inputs)?.[1]);
      const saturday = await readoutAt(['Home', 'PageUp', 'PageUp', 'PageUp', 'ArrowRight']);
      const friday = await readoutAt(['PageDown']);
      check(saturday.time.startsWith('At Sat 11 Jan 2025, 00:30–01:00') && friday.time.startsWith('At Fri 10 Jan 2025, 00:30–01:00'), `${at}: three days on is Saturday 11 January 2025 (${saturday.time}; ${friday.time})`);
      check(price(saturday.inputs) < price(friday.inputs), `${at}: the Saturday the readout names is a cheap weekend day of the file (${price(saturday.inputs)} < ${price(friday.inputs)} ct/kWh)`);

      // The charts' descriptions run along 2025's days and say where weather and demand come from.
      for (const id of ['chart-price', 'chart-outside', 'chart-storage', 'chart-demand']) {
        const desc = await text(`#${id}-desc`);
        check(
          desc.includes('along the week Wed 8 Jan 2025 – Tue 14 Jan 2025: prices of these days (imported), weather and demand of week 2 of the scenario (2021 calendar).') && !/Jan 2021 –/.test(desc),
          `${at}: #${id} is described along 2025's days (${desc.slice(0, 170)}…)`,
        );
      }

      const [scroll, inner] = await page.evaluate(() => [document.documentElement.scrollWidth, window.innerWidth]);
      check(scroll <= inner, `${at}: no horizontal overflow (scrollWidth ${scroll} ≤ ${inner})`);
      await page.mouse.move(box.x + box.width * 0.4, box.y + box.height * 0.5);
      await page.screenshot({ path: join(artifacts, `calendar-${width}.png`), fullPage: false });
      check(errors.length === 0, `${at}: no page errors (${errors.join('; ')})`);
    } catch (e) {
      await failedWith(check, e, page, join(artifacts, `calendar-${width}-failure.png`));
    } finally {
      await page.close();
    }
  }
} finally {
  await browser.close();
}
finish('e2e-calendar', problems);
