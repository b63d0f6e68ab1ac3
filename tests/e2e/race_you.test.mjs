// "You" in the Snake game's race (www/tasks/snake-game/race-player.js, src/lab/snake_game/
// player.rs) as a student uses it, in headless Chromium: Join the race puts a board of yours
// first, on the round's seed, the race waits for each of your moves (no agent moves while you
// think), a scripted keyboard game (arrow keys to the food, then WASD straight on into a wall)
// plays on it, and when the round ends the race's results line shows "you" beside the agents with
// the length and steps Rust's frame reports for your board. At 390 px the buttons (taps) play a
// round too; that picture is target/screenshots/snake-race-you-390.png. No console errors.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, robotScreenshot, waitUntil } from './browser.mjs';
import { EMBEDS } from './pages.mjs';

const DELTAS = [[-1, 0], [0, 1], [1, 0], [0, -1]]; // up, right, down, left: the envs' headings
const ARROWS = ['ArrowUp', 'ArrowRight', 'ArrowDown', 'ArrowLeft'];
const WASD = ['w', 'd', 's', 'a'];

// The race as the page holds it: Rust's frame (every board's header and cells, by the lab's
// layout) and info. `you` is your board, the first, when you race.
const race = (page) => page.evaluate(() => {
  const { info, frame } = document.querySelector('snake-lab').view;
  const { fields, length: header } = info.layout.board;
  const boards = [];
  for (let at = 0; at < frame.boards.length;) {
    const f = (name) => frame.boards[at + fields[name]];
    const [rows, cols] = [f('rows'), f('cols')];
    boards.push({ rows, cols, length: f('length'), heading: f('heading'), end: f('end'),
      steps: f('steps_low') + f('steps_high') * 65536, cells: [...frame.boards.slice(at + header, at + header + rows * cols)] });
    at += header + rows * cols;
  }
  const joined = info.racers[0] === info.player;
  return { racers: info.racers, player: info.player, ends: info.ends, boards, you: joined ? boards[0] : null,
    waits: frame.raceWaits, seed: frame.raceSeed, lastRound: frame.lastRound, standings: frame.standings };
});

async function join(page) {
  const lab = page.locator('snake-lab');
  await page.waitForFunction(() => document.querySelector('snake-lab')?.view?.info);
  await lab.getByRole('button', { name: 'Join the race', exact: true }).click();
  const r = await waitUntil('your board joins the race', async () => { const s = await race(page); return s.you && s.waits && s; });
  return { lab, r };
}

// One move of yours (`act` presses a key or taps a button), waiting for Rust's reply: your
// board's steps go up by one, and so do those of every agent still playing (one tick).
async function move(page, act) {
  const before = await race(page);
  await act();
  const after = await waitUntil('the move comes back', async () => { const s = await race(page); return s.you.steps > before.you.steps && s; });
  assert.equal(after.you.steps, before.you.steps + 1, 'one move is one step of your board');
  // Exactly one while your game runs; the move that ends it lets the race's clock run on, so
  // the frame seen may be some ticks later.
  const moved = after.boards.map((b, i) => b.steps - before.boards[i].steps);
  const live = before.boards.map((b) => b.end === 0);
  const seen = `${after.racers.join(', ')}: steps ${before.boards.map((x) => x.steps)} -> ${after.boards.map((x) => x.steps)}`;
  if (after.you.end === 0) assert.deepEqual(moved, live.map((alive) => (alive ? 1 : 0)), `one move of every live board (${seen})`);
  else assert.ok(moved.every((m, i) => !live[i] || m >= 1), `every live board moved with your last move (${seen})`);
  return after;
}

// Sets the race's speed menu to its fastest and waits for the round you played to be scored.
async function finishRound(page, lab, seed) {
  await lab.getByLabel('race speed').selectOption({ label: '1k ticks/s' });
  return waitUntil('the round is scored', async () => { const s = await race(page); return s.lastRound?.seed === seed && s; }, { timeout: 60000 });
}

test('a keyboard race round: you join, play until you crash, and the round\'s results show you', { timeout: 120000 }, async () => {
  const { page, problems } = await openPage(EMBEDS['snake-game']);
  const { lab, r: start } = await join(page);
  assert.deepEqual(start.racers, [start.player, 'tabular-q', 'hamiltonian', 'bfs'], 'your board first, beside the agents');
  assert.equal(start.you.steps, 0);
  assert.deepEqual(start.you.cells, start.boards[1].cells, 'your board starts as the agents\' do: the same seed');
  // The race waits for you: its clock (30 ticks/s in this embed) moves no board meanwhile.
  await new Promise((resolve) => setTimeout(resolve, 600));
  const waited = await race(page);
  assert.deepEqual(waited.boards.map((b) => b.steps), start.boards.map((b) => b.steps), 'no agent moved while the race waited for you');
  assert.match(await lab.locator('.race-info').textContent(), /waiting for your move/);
  assert.equal(await page.evaluate(() => document.querySelector('snake-lab').shadowRoot.activeElement?.dataset.label), 'your board: steer with the arrow keys or W A S D');

  // Chase the food with the arrow keys (never into a wall or the body) until one piece is eaten.
  let b = start;
  for (let guard = 0; b.you.length < start.you.length + 1 && guard < 200; guard++) {
    const { rows, cols, cells } = b.you;
    const head = cells.findIndex((v) => v === 3);
    const food = cells.findIndex((v) => v === 1);
    const [hr, hc, fr, fc] = [Math.floor(head / cols), head % cols, Math.floor(food / cols), food % cols];
    const free = (d) => {
      const [r, c] = [hr + DELTAS[d][0], hc + DELTAS[d][1]];
      return r >= 0 && c >= 0 && r < rows && c < cols && cells[r * cols + c] <= 1 && d !== (b.you.heading + 2) % 4;
    };
    const dist = (d) => Math.abs(hr + DELTAS[d][0] - fr) + Math.abs(hc + DELTAS[d][1] - fc);
    const options = [0, 1, 2, 3].filter(free).sort((x, y) => dist(x) - dist(y));
    assert.ok(options.length, 'the script boxed itself in');
    b = await move(page, () => page.keyboard.press(ARROWS[options[0]]));
  }
  assert.equal(b.you.length, start.you.length + 1, 'ate once');
  // Then straight on with WASD (the key of the heading) into a wall.
  while (b.you.end === 0) b = await move(page, () => page.keyboard.press(WASD[b.you.heading]));
  const you = b.you;
  assert.equal(b.ends[you.end], 'dead: wall');
  assert.ok(!b.waits, 'your game is over: the race no longer waits');
  // A key now is no move.
  await page.keyboard.press('w');
  const done = await finishRound(page, lab, start.seed);
  const mine = done.lastRound.results.find((x) => x.name === start.player);
  assert.deepEqual(mine, { name: start.player, length: you.length, steps: you.steps, end: you.end }, 'the round\'s result is your board\'s');
  assert.equal(done.lastRound.results.length, 4, 'you beside the three agents');
  const line = await lab.locator('.race-results').textContent();
  assert.ok(line.startsWith(`last round (seed ${start.seed}): 1. `), line);
  assert.ok(line.includes(`you: length ${you.length} in ${you.steps} steps (dead: wall)`), line);
  for (const agent of ['tabular-q', 'hamiltonian', 'bfs']) assert.match(line, new RegExp(`\\d\\. ${agent}: length \\d+ in \\d+ steps`));
  const standing = done.standings.find((s) => s.name === start.player);
  assert.equal(standing.games, 1);
  assert.equal(standing.length.mean, you.length);
  // The next round waits for you again; Leave the race takes your board out.
  await waitUntil('the next round waits for you', async () => (await race(page)).waits);
  await lab.getByRole('button', { name: 'Leave the race', exact: true }).click();
  await waitUntil('your board leaves', async () => { const s = await race(page); return !s.you && s.racers.length === 3; });
  assert.deepEqual(problems, []);
  await page.close();
});

test('at 390 px the race buttons (taps) play a round beside the agents', { timeout: 120000 }, async () => {
  const { page, problems } = await openPage(EMBEDS['snake-game'], { viewport: { width: 390, height: 900 }, hasTouch: true });
  const { lab, r: start } = await join(page);
  // Two taps straight on (each one tick, as a key is), then straight on into a wall.
  const tap = (name) => () => lab.locator('.race-player').getByRole('button', { name, exact: true }).tap();
  let b = await move(page, tap('straight'));
  b = await move(page, tap('straight'));
  assert.equal(b.you.steps, 2);
  const card = lab.locator('figure.board-card.you');
  assert.ok(await card.isVisible());
  const width = await page.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(width <= 390, `the page fits 390 px (scroll width ${width})`);
  while (b.you.end === 0) b = await move(page, tap('straight'));
  const done = await finishRound(page, lab, start.seed);
  const mine = done.lastRound.results.find((x) => x.name === start.player);
  assert.deepEqual([mine.length, mine.steps], [b.you.length, b.you.steps]);
  assert.ok((await lab.locator('.race-results').textContent()).includes(`you: length ${b.you.length} in ${b.you.steps} steps`));
  // The picture: the round's results with you, and the next round waiting for your move.
  await waitUntil('the next round waits for you', async () => (await race(page)).waits);
  await lab.getByRole('button', { name: 'Pause race', exact: true }).click();
  await lab.locator('.race').scrollIntoViewIfNeeded();
  await robotScreenshot(lab.locator('.race'), 'snake-race-you-390');
  assert.deepEqual(problems, []);
  await page.close();
});
