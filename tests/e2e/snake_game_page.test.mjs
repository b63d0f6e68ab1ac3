// The Snake game's page works as a user sees it, in Debian's headless Chromium: the race boards
// move on their own clock, Train makes the tabular agent's curve grow and its Q-values change,
// a 20-game leaderboard runs to completion in the worker with its progress shown, all with no
// console errors; and the one-tag embed example races and trains on its own.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { openPage, waitUntil, robotScreenshot } from './browser.mjs';

const SELECTOR = 'snake-lab[task=snake-game]';

const labState = (page, selector = SELECTOR) => page.evaluate((sel) => {
  const lab = document.querySelector(sel);
  const root = lab.shadowRoot;
  return {
    boards: [...root.querySelectorAll('canvas.board')].map((c) => c.toDataURL()),
    names: [...root.querySelectorAll('.board-card .name')].map((n) => n.textContent),
    badges: [...root.querySelectorAll('.board-card .badge')].map((n) => n.textContent),
    lengths: [...root.querySelectorAll('.board-card .length')].map((n) => n.textContent),
    episodes: lab.view?.lengthChart?.length ?? 0,
    q: root.querySelector('table.snake-q')?.textContent ?? '',
    leaderboard: [...root.querySelectorAll('table.leaderboard tbody tr')].map((tr) => [...tr.cells].map((td) => td.textContent)),
    lbStatus: root.querySelector('.lb-status')?.textContent ?? '',
    error: root.querySelector('.error').hidden ? null : root.querySelector('.error').textContent,
    running: lab.hasAttribute('running'),
  };
}, selector);

// Waits until a race board differs from `boards` (their data URLs): the race's own clock ticked.
const untilABoardMoves = (page, boards) => page.waitForFunction(([sel, before]) => [...document.querySelector(sel).shadowRoot.querySelectorAll('canvas.board')]
  .some((c, i) => c.toDataURL() !== before[i]), [SELECTOR, boards], { timeout: 20000 });

// The tabular table as the worker would export it (without touching the error line).
const exportedTable = (page) => page.evaluate((sel) => document.querySelector(sel).view.lab.command('exportJson', { learner: 'tabular-q' }, { keepError: true }), SELECTOR);

test('the race moves, training changes the curve and the Q-values, a leaderboard completes', async () => {
  const { page, problems } = await openPage('/');
  // The lab is below the fold: its worker starts when it comes on screen.
  const lab = page.locator(SELECTOR);
  await lab.scrollIntoViewIfNeeded();
  await page.waitForFunction((sel) => document.querySelector(sel)?.shadowRoot?.querySelectorAll('canvas.board').length === 5, SELECTOR);
  const first = await labState(page);
  assert.deepEqual(first.names, ['tabular-q', 'hamiltonian', 'flood-fill', 'a-star', 'bfs']);
  await untilABoardMoves(page, first.boards);
  const moved = await labState(page);
  assert.ok(moved.lengths.every((t) => /length \d+ · \d+ steps/.test(t)), moved.lengths.join(' | '));
  assert.ok(moved.badges.every((t) => t.length > 0));

  // Train the learners as fast as it goes; the curve grows and Q(s, ·) leaves zero.
  await lab.locator('select[data-act=speed]').selectOption({ label: 'as fast as it goes' });
  await lab.getByRole('button', { name: 'Train', exact: true }).click();
  await page.waitForFunction((sel) => document.querySelector(sel).view.lengthChart.length >= 300, SELECTOR, { timeout: 20000 });
  const trained = await labState(page);
  assert.notEqual(trained.q, first.q, 'Q-values did not change');
  assert.match(trained.q, /★/);
  await lab.getByRole('button', { name: 'Pause', exact: true }).click();
  // A fresh round shows the trained table racing the planners.
  const beforeRestart = (await labState(page)).boards;
  await lab.getByRole('button', { name: 'Restart round' }).click();
  await untilABoardMoves(page, beforeRestart);
  await page.screenshot({ path: 'test-results/snake-game-page.png', fullPage: true });

  // A small leaderboard, computed in the worker in chunks.
  await lab.locator('input[name=games]').fill('20');
  await lab.getByRole('button', { name: 'Run leaderboard' }).click();
  await page.waitForFunction((sel) => /^done: 20 games/.test(document.querySelector(sel).shadowRoot.querySelector('.lb-status').textContent), SELECTOR, { timeout: 20000 });
  const board = await labState(page);
  assert.equal(board.leaderboard.length, 5);
  assert.deepEqual(board.leaderboard.map((r) => r[1]).sort(), [...first.names].sort());
  const ham = board.leaderboard.find((r) => r[1] === 'hamiltonian');
  assert.ok(Number(ham[2].split(' ')[0]) >= 90, `hamiltonian on 10×10: ${ham[2]}`);
  assert.equal(board.error, null);
  console.log(`leaderboard: ${board.lbStatus}\n${board.leaderboard.map((r) => r.join(' | ')).join('\n')}`);
  await lab.screenshot({ path: 'test-results/snake-game-lab.png' });
  await robotScreenshot(lab, 'snake-game');
  assert.deepEqual(problems, []);
  await page.close();
});

test('the one-tag Snake embed races and trains on its own', async () => {
  const { page, problems } = await openPage('/www/embed-snake-game.html');
  await page.waitForFunction(() => (document.querySelector('snake-lab')?.view?.lengthChart?.length ?? 0) >= 50, null, { timeout: 20000 });
  const state = await labState(page, 'snake-lab');
  assert.equal(state.running, true);
  assert.deepEqual(state.names, ['tabular-q', 'hamiltonian', 'bfs']);
  assert.equal(state.error, null);
  await page.screenshot({ path: 'test-results/embed-snake-game.png', fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

test('a bad board is named and the lab kept; DQN gets its own curve; the table exports and imports', async () => {
  const { page, problems } = await openPage('/');
  const lab = page.locator(SELECTOR);
  await lab.scrollIntoViewIfNeeded();
  await page.waitForFunction((sel) => document.querySelector(sel)?.shadowRoot?.querySelectorAll('canvas.board').length === 5, SELECTOR);
  await page.evaluate((sel) => { document.querySelector(sel).view.lengthChart.marked = true; }, SELECTOR);
  await lab.locator('summary', { hasText: 'Settings' }).click(); // beside Try this and You play
  await lab.locator('input[name=side]').fill('7');
  await lab.getByRole('button', { name: 'Apply (restarts everything)' }).click();
  await page.waitForFunction((sel) => !document.querySelector(sel).shadowRoot.querySelector('.error').hidden, SELECTOR);
  const bad = await labState(page);
  assert.match(bad.error, /hamiltonian|even/i);
  assert.equal(bad.names.length, 5, 'the old lab was replaced');
  assert.ok(await page.evaluate((sel) => document.querySelector(sel).view.lengthChart.marked, SELECTOR), 'the curves were cleared');

  await lab.locator('input[name=side]').fill('8');
  await lab.locator('input[name=agent-dqn]').check();
  await lab.getByRole('button', { name: 'Apply (restarts everything)' }).click();
  await page.waitForFunction((sel) => document.querySelector(sel).shadowRoot.querySelectorAll('canvas.board').length === 6, SELECTOR);
  assert.equal((await labState(page)).error, null);
  await lab.locator('select[data-act=speed]').selectOption({ label: 'as fast as it goes' });
  await lab.getByRole('button', { name: 'Train', exact: true }).click();
  await page.waitForFunction((sel) => (document.querySelector(sel).view.charts.dqn?.length ?? 0) >= 20, SELECTOR, { timeout: 20000 });
  await lab.getByRole('button', { name: 'Pause', exact: true }).click();
  await lab.screenshot({ path: 'test-results/snake-game-dqn.png' });

  const [download] = await Promise.all([page.waitForEvent('download'), lab.getByRole('button', { name: 'Export table JSON' }).click()]);
  const path = await download.path();
  const saved = readFileSync(path, 'utf8');
  // Into a fresh lab (same settings, an untrained table), so that an import that did nothing
  // would show: the table exports as the file once the import has landed.
  await lab.getByRole('button', { name: 'Apply (restarts everything)' }).click();
  await waitUntil('the restarted lab has an untrained table', async () => (await exportedTable(page)) !== saved);
  await lab.locator('input[type=file]').setInputFiles(path);
  await waitUntil('the imported table is the exported one', async () => (await exportedTable(page)) === saved);
  assert.equal((await labState(page)).error, null);
  // A policy file for another task: refused as a policy-file error (no field), on the error line.
  const refusal = page.evaluate((sel) => new Promise((resolve) => {
    document.querySelector(sel).addEventListener('error', (e) => resolve(e.detail), { once: true });
  }), SELECTOR);
  await lab.locator('input[type=file]').setInputFiles({ name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from('{"task":"maze"}') });
  const detail = await refusal;
  assert.deepEqual([detail.kind, detail.field, detail.fatal], ['policy-file', null, false], detail.message);
  assert.equal((await labState(page)).error, detail.message);
  assert.deepEqual(problems, []);
  await page.close();
});
