// The light-snake lab works as a user sees it, in Debian's headless Chromium: Train changes its
// learning curve, Q-table and top view with no console errors, a full 50-trial run at full speed
// finishes (its wall time and frame intervals are printed), "Apply in the peg arena" keeps the
// table and draws both state-transition graphs, the table exports and imports back, and the
// embed attributes (seed, reward, arena, speed, autoplay) set the lab up.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { openPage, robotScreenshot } from './browser.mjs';
import { assertDrawsWhileTraining, drawsWhileTraining } from './frames.mjs';

const LAB = 'snake-lab[task=light-snake]';

// A page with its light-snake lab built and showing its first frame.
async function openLab(path) {
  const opened = await openPage(path, { acceptDownloads: true });
  // A lab starts when it stays on screen. On the index page it is the second of five, and once
  // the maze lab above it has drawn its view it can sit below the fold: scroll to it as a user
  // would, after every lab has its view (a view that loads later would move it again).
  await opened.page.waitForFunction(() => [...document.querySelectorAll('snake-lab')].every((l) => l.view));
  await opened.page.locator(LAB).scrollIntoViewIfNeeded();
  await opened.page.waitForFunction((sel) => document.querySelector(sel)?.shadowRoot?.querySelectorAll('table.qtable td').length === 105
    && document.querySelector(sel).view.frame, LAB, { timeout: 60000 }); // the index page starts five labs' wasm at once: slow on a loaded machine
  return opened;
}

const labState = (page) => page.evaluate((sel) => {
  const lab = document.querySelector(sel);
  const root = lab.shadowRoot;
  const error = root.querySelector('.error');
  const visits = (arena) => (lab.view.graphs ? lab.view.graphs[arena].visits.reduce((a, b) => a + b, 0) : 0);
  return {
    trials: lab.view.trials,
    plotted: lab.view.rewardChart.length,
    table: [...root.querySelectorAll('table.qtable td')].map((td) => td.textContent).join('|'),
    // The values themselves: the table on screen is redrawn at the next animation frame.
    q: Array.from(lab.view.frame.qTable).join(','),
    canvas: root.querySelector('canvas.arena').toDataURL(),
    graphs: [...root.querySelectorAll('canvas.graph')].map((c) => c.toDataURL()),
    visits: { empty: visits('empty'), pegs: visits('pegs') },
    pegs: lab.view.frame.pose[1],
    frozen: lab.view.frame.frozen,
    arena: lab.view.frame.arena,
    distance: root.querySelector('p.distance').textContent,
    stats: root.querySelector('.stats').textContent,
    error: error.hidden ? null : error.textContent,
    frames: lab.frameStats(),
    running: lab.hasAttribute('running'),
    speed: root.querySelector('select[data-act=speed]').selectedOptions[0].textContent,
    reward: root.querySelector('input[name=reward]:checked').value,
  };
}, LAB);

test('50 trials at full speed change the curve, the table and the view; the peg transfer keeps the table and draws both graphs', { timeout: 300000 }, async () => {
  const { page, problems } = await openLab('/');
  const lab = page.locator(LAB);
  const before = await labState(page);
  assert.equal(before.trials, 0);
  assert.equal(before.pegs, 0, 'the learning arena is empty');

  // A full learning run as the user starts it: "as fast as it goes", then Train. Timed in the
  // page from the click to the 50th trial's record, polled every animation frame.
  const run = await page.evaluate((sel) => new Promise((resolve) => {
    const el = document.querySelector(sel);
    // The worker's own time inside advance(), to tell its idle time from the machine's speed.
    let busy = 0;
    const onFrame = el.view.onFrame.bind(el.view);
    el.view.onFrame = (frame) => { busy += frame.elapsedMs ?? 0; onFrame(frame); };
    const speed = el.shadowRoot.querySelector('select[data-act=speed]');
    speed.value = String(speed.options.length - 1);
    speed.dispatchEvent(new Event('change'));
    const t0 = performance.now();
    el.shadowRoot.querySelector('button[data-act=train]').click();
    const poll = () => (el.view.trials >= 50 ? resolve({ ms: performance.now() - t0, busy }) : requestAnimationFrame(poll));
    poll();
  }), LAB);
  const trained = await labState(page);
  console.log(`50-trial learning run at full speed in Chromium: ${(run.ms / 1000).toFixed(2)} s wall, worker busy ${(run.busy / 1000).toFixed(2)} s`);
  console.log(`frame intervals while training (ms; reported, not gated): ${JSON.stringify(trained.frames)}`);
  assert.ok(trained.plotted >= 50, `trials plotted: ${trained.plotted}`);
  assert.notEqual(trained.table, before.table, 'Q-table did not change');
  assert.notEqual(trained.canvas, before.canvas, 'top view did not redraw');
  assert.ok(trained.visits.empty > 0 && trained.visits.pegs === 0, JSON.stringify(trained.visits));
  assert.equal(trained.error, null);

  // Watch it in real time for the screenshot: the poses are played back between decisions, in
  // 40 frames drawn with their steps and paced by the page's animation frames (it keeps drawing
  // while it trains).
  await lab.locator('select[data-act=speed]').selectOption({ label: 'real time' });
  assertDrawsWhileTraining(await drawsWhileTraining(page, LAB, 40), 'the light snake in real time');
  await lab.screenshot({ path: 'test-results/light-snake-trained.png' });
  await robotScreenshot(lab, 'light-snake');

  // One click: the same table among pegs, greedy, learning nothing.
  await lab.locator('select[data-act=speed]').selectOption({ label: 'as fast as it goes' });
  await lab.getByRole('button', { name: 'Apply in the peg arena' }).click();
  await page.waitForFunction((sel) => document.querySelector(sel).view.frame.frozen, LAB);
  const applied = await labState(page);
  await page.waitForFunction((sel) => (document.querySelector(sel).view.graphs?.pegs.visits.reduce((a, b) => a + b, 0) ?? 0) >= 100, LAB, { timeout: 30000 });
  await lab.locator('select[data-act=speed]').selectOption({ label: 'real time' });
  assertDrawsWhileTraining(await drawsWhileTraining(page, LAB, 40), 'the light snake among pegs in real time');
  const transfer = await labState(page);
  assert.equal(transfer.running, true, 'Apply in the peg arena did not start the lab');
  assert.equal(transfer.arena, 'pegs');
  assert.ok(transfer.pegs > 0, 'no pegs in the peg arena');
  assert.equal(transfer.q, applied.q, 'the table changed among pegs');
  assert.ok(transfer.visits.pegs >= 100 && transfer.visits.empty === applied.visits.empty, JSON.stringify(transfer.visits));
  assert.notEqual(transfer.graphs[1], before.graphs[1], 'the peg arena graph was not drawn');
  assert.notEqual(transfer.graphs[0], before.graphs[0], 'the empty arena graph was not drawn');
  const tv = Number(/: (\d\.\d+) \(/.exec(transfer.distance)?.[1]);
  assert.ok(tv >= 0 && tv <= 1, transfer.distance);
  console.log(`total variation distance, empty vs pegs (${transfer.visits.empty} vs ${transfer.visits.pegs} decisions): ${tv}`);
  await lab.getByRole('button', { name: 'Pause' }).click();
  await lab.screenshot({ path: 'test-results/light-snake-pegs.png' });

  // Export the table, start afresh, import it back.
  const [download] = await Promise.all([page.waitForEvent('download'), lab.getByRole('button', { name: 'Export JSON' }).click()]);
  const json = readFileSync(await download.path(), 'utf8');
  assert.match(json, /"task":\s*"light-snake"/);
  // The same table as the robot's Arduino header, with the paper's state function.
  const [header] = await Promise.all([page.waitForEvent('download'), lab.getByRole('button', { name: 'Export C header (Arduino)' }).click()]);
  const c = readFileSync(await header.path(), 'utf8');
  assert.match(c, /static const float Q_TABLE\[35\]\[3\]/);
  assert.match(c, /static inline int light_snake_state\(float x, float tail_deg\)/);
  await lab.getByRole('button', { name: 'Reset' }).click();
  // A fresh lab: an all-zero table.
  await page.waitForFunction((sel) => document.querySelector(sel).view.frame.qTable.every((v) => v === 0), LAB);
  await lab.locator('input[type=file]').setInputFiles({ name: 'table.json', mimeType: 'application/json', buffer: Buffer.from(json) });
  await page.waitForFunction(([sel, q]) => Array.from(document.querySelector(sel).view.frame.qTable).join(',') === q, [LAB, applied.q]);
  // The table on screen is redrawn at the next animation frame.
  await page.waitForFunction(([sel, shown]) => [...document.querySelector(sel).shadowRoot.querySelectorAll('table.qtable td')].map((td) => td.textContent).join('|') === shown,
    [LAB, transfer.table], { timeout: 10000 });
  assert.equal((await labState(page)).table, transfer.table, 'the imported table is not the one shown before');
  assert.deepEqual(problems, []);
  await page.close();
});

test('the embed attributes set seed, reward, arena, speed and autoplay; a bad setting is named', { timeout: 60000 }, async () => {
  const { page, problems } = await openLab('/www/embed-light-snake.html');
  await page.waitForFunction((sel) => document.querySelector(sel).view.frame.pose[2] > 1, LAB, { timeout: 30000 });
  const state = await labState(page);
  assert.equal(state.running, true);
  assert.equal(state.reward, 'approach-the-light');
  assert.equal(state.arena, 'pegs');
  assert.ok(state.pegs > 0);
  assert.equal(state.speed, '30× real time');
  assert.equal(await page.locator(LAB).locator('input[name=seed]').inputValue(), '5');
  assert.equal(state.error, null);
  await page.screenshot({ path: 'test-results/light-snake-embed.png', fullPage: true });

  const lab = page.locator(LAB);
  await lab.locator('summary', { hasText: 'Settings' }).click(); // beside the robot link's
  await lab.locator('input[name=learning_rate]').fill('-1');
  await lab.getByRole('button', { name: 'Apply (restarts learning)' }).click();
  await page.waitForFunction((sel) => !document.querySelector(sel).shadowRoot.querySelector('.error').hidden, LAB);
  assert.match((await labState(page)).error, /learning_rate.*-1/);
  assert.deepEqual(problems, []);
  await page.close();
});
