// The Snake lab from the npm package in Node 20: the race boards' layout reads as documented,
// training reproduces the native golden run for the same seed, the leaderboard fills, tables and
// networks round-trip, and bad input throws a readable Error without losing what was learned.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { SnakeGameLab } from '../../pkg/node.js';

const HEADER = 8;

function boards(layout) {
  const out = [];
  for (let i = 0; i < layout.length; ) {
    const cells = layout[i] * layout[i + 1];
    out.push({ header: Array.from(layout.slice(i, i + HEADER)), cells: Array.from(layout.slice(i + HEADER, i + HEADER + cells)) });
    i += HEADER + cells;
  }
  return out;
}

test('race boards start alike and the layout is as documented', () => {
  const lab = new SnakeGameLab({ map: { board: { rows: 8, cols: 8 } }, racers: ['tabular-q', 'hamiltonian', 'a-star'] });
  assert.deepEqual(lab.racerNames(), ['tabular-q', 'hamiltonian', 'a-star']);
  const start = boards(lab.boards());
  assert.equal(start.length, 3);
  for (const b of start) {
    assert.deepEqual(b.cells, start[0].cells);
    assert.equal(b.header[0], 8);
    assert.equal(b.cells.filter((v) => v === 3).length, 1, 'one head');
    assert.equal(b.cells.filter((v) => v === 1).length, 1, 'one food');
    assert.equal(b.cells.filter((v) => v >= 3).length, b.header[2], 'length body cells');
  }
  let rounds = 0;
  while (rounds < 1) rounds += lab.raceStep(1000).rounds_finished;
  const standings = lab.raceStandings();
  assert.equal(standings[0].name, 'hamiltonian');
  assert.equal(standings[0].won, standings[0].games);
  lab.free();
});

test('training in wasm reproduces the native golden run for seed 5', () => {
  const golden = readFileSync(new URL('../fixtures/snake_game_seed5.txt', import.meta.url), 'utf8')
    .split('\n').filter((l) => l.startsWith('tabular-q ep ')).slice(0, 150);
  const lab = new SnakeGameLab({ map: { board: { rows: 8, cols: 8 } }, racers: ['tabular-q'], seed: 5, eval_every: 50, eval_games: 20 });
  while (lab.episodes() < 150) lab.train(1);
  const flat = lab.historySince(0);
  const lengths = [];
  for (let i = 0; i < 150 * 6; i += 6) lengths.push(`${flat[i]} ${flat[i + 1]} ${flat[i + 2]}`);
  assert.deepEqual(lengths, golden.map((l) => l.split(' ').slice(2, 5).join(' ')));
  const q = new SnakeGameLab({ racers: ['tabular-q'] }).qValues();
  assert.equal(q.length, 5, '[state, q straight, q left, q right, greedy]');
  lab.free();
});

test('the leaderboard plays in slices and the learners carry their budget', () => {
  const lab = new SnakeGameLab({ map: { board: { rows: 8, cols: 8 } }, racers: ['tabular-q', 'dqn', 'flood-fill'] });
  lab.train(20000);
  lab.train(2000, 'dqn');
  lab.leaderboardStart({ games: 6 });
  while (!lab.leaderboardPlay(2));
  const board = lab.leaderboard();
  assert.equal(board.games_played, 6);
  assert.equal(board.standings[0].name, 'flood-fill');
  assert.match(board.standings.find((r) => r.name === 'dqn').note, /training episodes, \d+ steps/);
  assert.match(lab.leaderboardMarkdown(), /\| tabular-q \|/);
  lab.free();
});

test('tables and networks round-trip; bad input throws and keeps what was learned', () => {
  const lab = new SnakeGameLab({ racers: ['tabular-q', 'dqn'] });
  lab.train(30000);
  const table = lab.exportJson();
  const net = lab.exportJson('dqn');
  const copy = new SnakeGameLab({ racers: ['tabular-q', 'dqn'] });
  copy.importJson(table);
  copy.importJson(net, 'dqn');
  assert.deepEqual(Array.from(copy.qTable()), Array.from(lab.qTable()));
  assert.throws(() => copy.importJson(net), /snake\/state-features/);
  assert.throws(() => copy.importJson('{', 'dqn'), /policy/);
  assert.deepEqual(Array.from(copy.qTable()), Array.from(lab.qTable()), 'a refused file changes nothing');
  assert.throws(() => copy.train(10, 'sarsa'), /unknown learner/);
  assert.throws(() => new SnakeGameLab({ racers: ['teleporter'] }), { kind: 'config-format', field: 'racers[0]', message: /^invalid config at `racers\[0\]`: .*unknown agent 'teleporter'/ });
  assert.throws(() => new SnakeGameLab({ map: { board: { rows: 7, cols: 7 } } }), /Hamiltonian/);
  assert.throws(() => new SnakeGameLab({ racers: ['bfs'] }).train(10, 'dqn'), /no DQN/);
  lab.free();
  copy.free();
});
