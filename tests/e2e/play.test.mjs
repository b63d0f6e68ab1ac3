// "You play" (www/tasks/play.js) as a student uses it, in headless Chromium: a scripted
// keyboard game of Snake (arrow keys and WASD on the board) eats, crashes, and reaches the
// leaderboard as the row "you" with its length and steps, as Rust replays its moves on the
// leaderboard's first game; in the maze, a keyboard drive to the goal shows its steps beside the
// shortest route and the learner's last greedy run. No console errors.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, waitUntil } from './browser.mjs';
import { EMBEDS } from './pages.mjs';

const DELTAS = [[-1, 0], [0, 1], [1, 0], [0, -1]]; // up, right, down, left: the envs' headings
const ARROWS = ['ArrowUp', 'ArrowRight', 'ArrowDown', 'ArrowLeft'];
const WASD = ['w', 'd', 's', 'a'];

// The hand game's state as the page holds it (the worker's reply: Rust's render and counts).
const handState = (page) => page.evaluate(() => {
  const { state } = document.querySelector('snake-lab').view.play;
  return state && { ...state, render: [...state.render] };
});

async function openPlay(page) {
  const lab = page.locator('snake-lab');
  await page.waitForFunction(() => document.querySelector('snake-lab')?.view?.info);
  await lab.locator('details.play summary').click();
  await lab.getByRole('button', { name: 'Start your game' }).click();
  await waitUntil('the hand game starts', () => handState(page));
  return lab;
}

// One key press on the focused board, waiting for its move to come back.
async function press(page, key) {
  const before = (await handState(page)).steps;
  await page.keyboard.press(key);
  await waitUntil(`${key} moves`, async () => (await handState(page)).steps > before);
}

test('a keyboard game of Snake reaches the leaderboard with its length', { timeout: 120000 }, async () => {
  const { page, problems } = await openPage(EMBEDS['snake-game']);
  await page.waitForFunction(() => document.querySelector('snake-lab')?.view?.info);
  // The embed's leaderboard is 200 games on its 8×8 board; 20 is done sooner.
  await page.locator('snake-lab input[name=games]').fill('20');
  const lab = await openPlay(page);
  // The board as the env rendered it: the header's fields, then a cell code per cell.
  const board = async () => {
    const s = await handState(page);
    const { fields, length: header } = s.layout.board;
    const at = (name) => s.render[fields[name]];
    const cells = s.render.slice(header, header + at('rows') * at('cols'));
    return { s, rows: at('rows'), cols: at('cols'), heading: at('heading'), length: at('length'), cells };
  };
  // Chase the food with the arrow keys (never into a wall or the body) until two pieces are eaten.
  let b = await board();
  const start = b.length;
  for (let guard = 0; b.length < start + 2 && !b.s.terminated && guard < 300; guard++) {
    const head = b.cells.findIndex((v) => v === 3);
    const food = b.cells.findIndex((v) => v === 1);
    const [hr, hc, fr, fc] = [Math.floor(head / b.cols), head % b.cols, Math.floor(food / b.cols), food % b.cols];
    const free = (d) => {
      const [r, c] = [hr + DELTAS[d][0], hc + DELTAS[d][1]];
      return r >= 0 && c >= 0 && r < b.rows && c < b.cols && (b.cells[r * b.cols + c] === 0 || b.cells[r * b.cols + c] === 1);
    };
    const dist = (d) => Math.abs(hr + DELTAS[d][0] - fr) + Math.abs(hc + DELTAS[d][1] - fc);
    const options = [0, 1, 2, 3].filter(free).sort((x, y) => dist(x) - dist(y));
    assert.ok(options.length, 'the script boxed itself in');
    await press(page, ARROWS[options[0]]);
    b = await board();
  }
  assert.ok(b.length >= start + 2, `ate twice (length ${b.length})`);
  // Then straight on with WASD (the key of the heading) into a wall.
  while (!b.s.terminated && !b.s.truncated) {
    await press(page, WASD[b.heading]);
    b = await board();
  }
  const { length, s: end } = b;
  const result = await lab.locator('.play-result').textContent();
  assert.match(result, new RegExp(`^you: length ${length} in ${end.steps} steps`));
  // The leaderboard runs on those settings with the row "you" entered from the start.
  await waitUntil('the leaderboard is done', async () => /^done/.test(await lab.locator('.lb-status').textContent()), { timeout: 90000 });
  const rows = await lab.locator('table.leaderboard tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.cells].map((td) => td.textContent)));
  const you = rows.find((r) => r[1] === 'you');
  assert.ok(you, `no row "you" in ${JSON.stringify(rows)}`);
  assert.equal(you[2], `${length.toFixed(2)} ± 0.00`, 'Rust replayed the same game to the same length');
  assert.equal(you[4], `${end.steps} ± 0`);
  assert.match(you[9], /played by hand: game 1 of 20 \(seed 0\)/);
  assert.equal(rows.length, 4, 'three agents and you');
  assert.deepEqual(problems, []);
  await page.close();
});

test('a keyboard drive to the maze goal shows its steps beside the learner\'s route', { timeout: 120000 }, async () => {
  const { page, problems } = await openPage(EMBEDS.maze);
  const lab = page.locator('snake-lab');
  await page.waitForFunction(() => document.querySelector('snake-lab')?.view?.info);
  // The learner's greedy route first: watch the greedy policy until one run has ended.
  await lab.locator('[data-act=greedy]').check();
  await waitUntil('a greedy run', () => page.evaluate(() => document.querySelector('snake-lab').view.frame?.lastGreedy), { timeout: 60000 });
  await openPlay(page);
  const { grid, goal } = await page.evaluate(() => document.querySelector('snake-lab').view.info.maze);
  const pose = async () => {
    const s = await handState(page);
    const f = s.layout.pose.fields;
    return { s, row: s.render[f.row], col: s.render[f.col], heading: s.render[f.heading] };
  };
  // A shortest route of cells by breadth-first search (the test's own), then turn and drive.
  let p = await pose();
  const key = (r, c) => `${r},${c}`;
  const prev = new Map([[key(p.row, p.col), null]]);
  const queue = [[p.row, p.col]];
  while (queue.length) {
    const [r, c] = queue.shift();
    for (const [dr, dc] of DELTAS) {
      const [nr, nc] = [r + dr, c + dc];
      if (nr < 0 || nc < 0 || nr >= grid.length || nc >= grid[0].length || grid[nr][nc] || prev.has(key(nr, nc))) continue;
      prev.set(key(nr, nc), [r, c]);
      queue.push([nr, nc]);
    }
  }
  const route = [];
  for (let at = goal; at; at = prev.get(key(...at))) route.unshift(at);
  let moves = 0;
  for (const [r, c] of route.slice(1)) {
    const want = DELTAS.findIndex(([dr, dc]) => p.row + dr === r && p.col + dc === c);
    for (let turns = 0; p.heading !== want; turns++) {
      assert.ok(turns < 2, `the arrow keys turn the robot the wrong way (heading ${p.heading}, want ${want})`);
      await press(page, (want - p.heading + 4) % 4 === 3 ? 'ArrowLeft' : 'ArrowRight');
      moves++;
      p = await pose();
    }
    await press(page, 'ArrowUp');
    moves++;
    p = await pose();
  }
  assert.ok(p.s.terminated, `reached the goal at ${p.row},${p.col}`);
  assert.equal(p.s.steps, moves);
  const { shortest, greedy } = await page.evaluate(() => ({ shortest: document.querySelector('snake-lab').view.info.shortest, greedy: document.querySelector('snake-lab').view.frame.lastGreedy }));
  const line = await lab.locator('.play-result').textContent();
  assert.ok(line.startsWith(`you reached the goal in ${moves} steps · shortest route: ${shortest.actions} actions · the learner's last greedy run`), line);
  assert.ok(line.includes(`${greedy.steps} steps`), line);
  assert.ok(moves >= shortest.actions, 'no drive beats the shortest route');
  assert.deepEqual(problems, []);
  await page.close();
});
