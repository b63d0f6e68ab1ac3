// "Explain the last step" in the maze lab, as a user sees it: with the `explain` attribute, each
// Step shows the Q-learning rule with the numbers the Rust learner reported for that update (the
// frame's `explain`), the table cell it names changed by exactly new − old (and no other), the
// same table as the package's MazeLab gets in Node after as many steps, the sentence reaches the
// element's live region, the panel hides while training; axe-core finds nothing serious with it
// open; and a 390 px picture of it (target/screenshots/maze-explain-390.png). The light snake's
// decisions are explained the same way, their cell outlined.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { blankPage, robotScreenshot } from './browser.mjs';
import { MazeLab } from '../../pkg/node.js';

const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
const PAGE = `<!doctype html><html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1"><title>explain a step</title></head>
<body><main><h1>Explain a step</h1><script type="module" src="./snake-lab.js"></script>
<snake-lab task="maze" seed="3" explain></snake-lab></main></body></html>`;

// A page holding one maze lab with `explain`, served beside the element's files.
async function openLab(viewport) {
  const { page, problems, url } = await blankPage({ viewport });
  const warnings = [];
  page.on('console', (m) => { if (m.type() === 'warning') warnings.push(m.text()); });
  const address = url('/www/explain-step.html');
  await page.route(address, (route) => route.fulfill({ contentType: 'text/html', body: PAGE }));
  await page.goto(address);
  await page.waitForFunction(() => document.querySelector('snake-lab')?.view?.frame
    && document.querySelector('snake-lab').shadowRoot.querySelectorAll('table.qtable td').length === 32, null, { timeout: 60000 });
  return { page, problems, warnings };
}

// The page's view of the last step: the frame's report, its table, and what the panel shows.
const seen = (page) => page.evaluate(() => {
  const lab = document.querySelector('snake-lab');
  const root = lab.shadowRoot;
  const body = root.querySelector('.explain-body');
  const marked = [...root.querySelectorAll('table.qtable td.explained')].map((td) => {
    const tr = td.parentElement;
    return { row: [...tr.parentElement.rows].indexOf(tr), col: td.cellIndex, text: td.textContent };
  });
  return {
    explain: lab.view.frame.explain,
    table: Array.from(lab.view.frame.qTable),
    labels: lab.view.info.actionLabels,
    shown: !body.hidden,
    text: body.textContent,
    figures: [...body.querySelectorAll('[data-field]')].map((s) => ({ field: s.dataset.field, value: s.dataset.value, text: s.textContent })),
    marked,
    announced: root.querySelector('.announce').textContent,
  };
});

const fmt = (v) => String(Number(v.toFixed(3))).replace('-', '−');

async function step(page, previous) {
  await page.locator('snake-lab').getByRole('button', { name: 'Step', exact: true }).click();
  await page.waitForFunction((n) => {
    const lab = document.querySelector('snake-lab');
    return !lab.inFlight && lab.view.frame.explain?.update === n + 1;
  }, previous);
}

test('Step explains its update with the learner\'s numbers, and the named cell moved by exactly that', async () => {
  const { page, problems, warnings } = await openLab({ width: 1150, height: 1000 });
  const start = await seen(page);
  assert.equal(start.explain, null, 'nothing learned yet');
  assert.ok(start.shown && /No update yet/.test(start.text), start.text);
  let before = start.table;
  const steps = 12;
  for (let n = 0; n < steps; n++) {
    await step(page, n);
    const now = await seen(page);
    const u = now.explain;
    assert.equal(u.update, n + 1);
    // The cell it names holds old before and new after; nothing else moved.
    const cell = u.state * 3 + u.action;
    assert.equal(before[cell], u.old, `update ${u.update}: old is the cell before`);
    assert.equal(now.table[cell], u.new, `update ${u.update}: new is the cell after`);
    assert.equal(now.table[cell] - before[cell], u.new - u.old);
    const moved = now.table.map((v, i) => (v !== before[i] ? i : -1)).filter((i) => i >= 0);
    assert.ok(moved.length === 0 || (moved.length === 1 && moved[0] === cell), `only cell ${cell} changed: ${moved}`);
    // The rule's own arithmetic holds on Rust's numbers.
    assert.equal(u.new, u.old + u.alpha * (u.target - u.old));
    assert.equal(u.tdError, u.target - u.old);
    if (!u.terminated) assert.equal(u.target, u.reward + u.gamma * u.maxNext);
    // Every figure shown is one of Rust's, exactly in data-value and rounded in the text.
    assert.ok(now.figures.length >= 10, JSON.stringify(now.figures));
    for (const f of now.figures) {
      assert.equal(f.value, String(u[f.field]), `${f.field}: shown ${f.value}, reported ${u[f.field]}`);
      assert.equal(f.text.replace(/[()]/g, ''), fmt(u[f.field]), `${f.field}'s text`);
    }
    const bits = u.state.toString(2).padStart(3, '0');
    assert.ok(now.text.includes(`Q(${bits}, ${now.labels[u.action]})`), now.text);
    assert.ok(now.text.includes(u.explored ? 'Chosen by exploring' : 'Chosen greedily'), now.text);
    // The table outlines that cell (rows are the 8 sensor states, column 0 the label).
    assert.deepEqual(now.marked.map(({ row, col }) => [row, col]), [[u.state, u.action + 1]]);
    assert.ok(now.marked[0].text.startsWith(u.new.toFixed(2)), now.marked[0].text);
    before = now.table;
  }
  // The same table as the package's own learner gets after as many steps.
  const config = await page.evaluate(() => document.querySelector('snake-lab').view.info.config);
  const replica = new MazeLab(config);
  replica.advance(steps, false);
  assert.deepEqual(Array.from(replica.qTable()), before, 'the page table is the Rust learner\'s');
  // The sentence reaches the live region (it speaks at most every few seconds).
  await page.waitForFunction((n) => document.querySelector('snake-lab').shadowRoot.querySelector('.announce').textContent.startsWith(`Update ${n}:`), steps, { timeout: 8000 });
  const announced = (await seen(page)).announced;
  assert.match(announced, /Q went from .* to .*, by α 0\.05 times the error/);
  // Training hides it; pausing shows the newest update again.
  await page.locator('snake-lab').getByRole('button', { name: 'Train', exact: true }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab').shadowRoot.querySelector('.explain-body').hidden);
  assert.equal((await seen(page)).marked.length, 0, 'no cell outlined while training');
  await page.locator('snake-lab').getByRole('button', { name: 'Pause', exact: true }).click();
  await page.waitForFunction(() => { const l = document.querySelector('snake-lab'); return !l.inFlight && !l.shadowRoot.querySelector('.explain-body').hidden; });
  const paused = await seen(page);
  assert.ok(paused.explain.update > steps && paused.text.includes(`Update ${paused.explain.update}:`), paused.text);
  assert.deepEqual(problems, []);
  assert.deepEqual(warnings.filter((w) => w.includes('explain')), [], 'the explain attribute is known');
  await page.close();
});

test('the explanation panel is axe-clean and reads at 390 px', async () => {
  const { page, problems } = await openLab({ width: 390, height: 1100 });
  for (let n = 0; n < 3; n++) await step(page, n);
  await page.addScriptTag({ path: AXE });
  const violations = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations
    .filter((v) => v.impact === 'serious' || v.impact === 'critical')
    .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => JSON.stringify(n.target)).join(' ')}`));
  assert.deepEqual(violations, []);
  const width = await page.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(width <= 390, `the page is ${width} px wide at 390`);
  const panel = page.locator('snake-lab').locator('.explain');
  await panel.scrollIntoViewIfNeeded();
  const box = await panel.boundingBox();
  assert.ok(box.width <= 390 && box.x >= 0, `the panel fits: ${JSON.stringify(box)}`);
  await robotScreenshot(page.locator('snake-lab'), 'maze-explain-390');
  assert.deepEqual(problems, []);
  await page.close();
});

test('the light snake explains each decision\'s update and outlines its cell', async () => {
  const { page, problems, url } = await blankPage({ viewport: { width: 1150, height: 1000 } });
  const address = url('/www/explain-light-snake.html');
  await page.route(address, (route) => route.fulfill({ contentType: 'text/html', body: PAGE.replace('task="maze" seed="3"', 'task="light-snake" seed="2"') }));
  await page.goto(address);
  await page.waitForFunction(() => document.querySelector('snake-lab')?.view?.frame
    && document.querySelector('snake-lab').shadowRoot.querySelectorAll('table.qtable td').length === 105, null, { timeout: 60000 });
  let before = await page.evaluate(() => Array.from(document.querySelector('snake-lab').view.frame.qTable));
  for (let n = 0; n < 3; n++) {
    await step(page, n);
    // The view draws at its next animation frame.
    await page.waitForFunction((k) => document.querySelector('snake-lab').shadowRoot.querySelector('.explain-body').textContent.startsWith(`Update ${k}:`), n + 1);
    const now = await page.evaluate(() => {
      const lab = document.querySelector('snake-lab');
      const rows = [...lab.shadowRoot.querySelectorAll('table.qtable tbody tr')];
      const marked = rows.flatMap((tr, s) => [...tr.querySelectorAll('td')].map((td, a) => (td.classList.contains('explained') ? [s, a] : null)).filter(Boolean));
      return { u: lab.view.frame.explain, table: Array.from(lab.view.frame.qTable), marked };
    });
    const cell = now.u.state * 3 + now.u.action;
    assert.equal(before[cell], now.u.old);
    assert.equal(now.table[cell], now.u.new);
    assert.deepEqual(now.marked, [[now.u.state, now.u.action]]);
    before = now.table;
  }
  assert.deepEqual(problems, []);
  await page.close();
});
