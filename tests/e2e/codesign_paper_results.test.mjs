// The co-design lab's "Paper schedule results" show the committed repetitions of the paper's
// schedule as Rust's figures file has them: the table's rows are the file's numbers (none
// recomputed in the page), Fig. 2b plots the file's top 10, Fig. 2c is drawn, and nothing goes
// wrong in the console — at a desktop and a phone width.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { openPage, robotScreenshot } from './browser.mjs';

const figures = JSON.parse(await readFile('www/tasks/codesign/paper-schedule-results.json', 'utf8'));
// The page's number format (www/tasks/codesign/style.js): a real minus sign.
const fmt = (v, d = 1) => (Number.isFinite(v) ? `${v < 0 ? '−' : ''}${Math.abs(v).toFixed(d)}` : '–');

for (const [name, viewport] of [['desktop', { width: 1150, height: 1000 }], ['phone', { width: 390, height: 844 }]]) {
  test(`the paper schedule results show the committed figures (${name})`, async () => {
    const { page, problems } = await openPage('/www/embed-codesign.html', { viewport });
    await page.waitForFunction(() => document.querySelector('snake-lab[task=codesign]')?.view?.info);
    const lab = page.locator('snake-lab[task=codesign]');
    await lab.locator('summary', { hasText: 'Paper schedule results' }).click();
    const rows = lab.locator('table.cd-paper-table tbody tr');
    await rows.nth(figures.repetitions.length).waitFor();
    const cells = await rows.evaluateAll((trs) => trs.map((tr) => [...tr.children].map((c) => c.textContent)));
    assert.equal(cells.length, figures.repetitions.length + 1, 'a row per repetition and the pooled row');
    const expect = (c) => [`${fmt(c.optimised_mean)} ± ${fmt(c.optimised_sd)} (${c.n_optimised})`,
      `${fmt(c.random_mean)} ± ${fmt(c.random_sd)} (${c.n_random})`,
      `${fmt(c.difference)} [${fmt(c.difference_ci95.low)}, ${fmt(c.difference_ci95.high)}]`, fmt(c.permutation_p, 3)];
    figures.repetitions.forEach((r, i) => assert.deepEqual(cells[i].slice(1, 5), expect(r.comparison), `seed ${r.seed}'s row`));
    assert.deepEqual(cells.at(-1).slice(1, 5), expect(figures.pooled), 'the pooled row');
    const shown = await page.evaluate(() => {
      const root = document.querySelector('snake-lab[task=codesign]').shadowRoot;
      const canvas = root.querySelector('.cd-paper-results canvas.cd-top');
      const ctx = canvas.getContext('2d');
      const { data } = ctx.getImageData(0, 0, canvas.width, canvas.height);
      // Fig. 2c's head segments are purple (#6a3d9a): count such pixels.
      let purple = 0;
      for (let i = 0; i < data.length; i += 4) if (data[i] === 0x6a && data[i + 1] === 0x3d && data[i + 2] === 0x9a) purple++;
      return {
        purple,
        rho: root.querySelector('.cd-paper-rho').textContent,
        wide: document.documentElement.scrollWidth,
      };
    });
    assert.ok(shown.purple > 50, `Fig. 2c drew the heads (${shown.purple} purple pixels)`);
    assert.match(shown.rho, new RegExp(`ρ = ${fmt(figures.rho_top10, 3)}`));
    assert.ok(shown.wide <= viewport.width, `no sideways scrolling (${shown.wide} px)`);
    await lab.locator('.cd-paper-results').scrollIntoViewIfNeeded();
    await robotScreenshot(lab.locator('.cd-paper-results'), `codesign-paper-results-${name}`);
    assert.deepEqual(problems, []);
    await page.close();
  });
}
