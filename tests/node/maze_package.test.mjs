// The npm package in pkg/ imports in Node 20, trains the maze robot, reproduces the native
// learning curve for the same seed, and throws readable errors for bad input without losing
// what it learned.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { MazeLab, version } from '../../pkg/node.js';

const golden = readFileSync(new URL('../fixtures/maze_curve_seed7.txt', import.meta.url), 'utf8')
  .split('\n').filter((l) => /^\d/.test(l));

function historyRows(lab) {
  const flat = lab.historySince(0);
  const rows = [];
  for (let i = 0; i < flat.length; i += 5) rows.push(flat.slice(i, i + 5));
  return rows;
}

test('imports from node and reports its version', () => {
  assert.match(version(), /^\d+\.\d+\.\d+$/);
});

test('training in wasm reproduces the native learning curve for seed 7', () => {
  const lab = new MazeLab({ seed: 7 });
  while (lab.historySince(0).length < 40 * 5) lab.advance(997, false);
  const rows = historyRows(lab).slice(0, 40);
  const lines = rows.map(([ep, steps, reward, reached]) => {
    const r = Number.isInteger(reward) ? reward.toFixed(1) : String(reward);
    return `${ep} ${steps} ${r} ${reached === 1}`;
  });
  assert.deepEqual(lines, golden);
});

test('a trained table beats the untrained one and exports as JSON and C', () => {
  const lab = new MazeLab({ seed: 3, env: { encoding: 'position' }, learning: { learning_rate: 0.2, epsilon: { start: 1.0 } } });
  assert.equal(lab.greedyStepsToGoal(), undefined);
  while (lab.historySince(0).length < 200 * 5) lab.advance(5000, false);
  assert.equal(lab.greedyStepsToGoal(), lab.shortest().actions);
  const json = lab.exportJson();
  const copy = new MazeLab({ env: { encoding: 'position' } });
  copy.importJson(json);
  assert.deepEqual(copy.qTable(), lab.qTable());
  assert.match(lab.exportC(), /static inline int act\(int state\)/);
});

test('bad input throws an Error with the reason, and the lab keeps working', () => {
  assert.throws(() => new MazeLab({ learning: { learning_rate: -1 } }), { message: /learning_rate.*must be in \[0, 1\], got -1/ });
  assert.throws(() => new MazeLab({ maze: 'paper-printed' }), { message: /goal \(14,11\) is not reachable.*\(13,11\)/ });
  assert.throws(() => new MazeLab({ maze: { custom: { grid: [[0, 0], [0]], start: [0, 0], goal: [0, 1] } } }), { message: /ragged rows/ });
  const lab = new MazeLab({ seed: 1 });
  lab.advance(3000, false);
  const before = lab.qTable();
  assert.throws(() => lab.importJson('{"format":"snakelab-policy","version":1,"task":"maze/position","kind":"q-table","shape":[720,3],"data":{}}'),
    { message: /for task 'maze\/position', not 'maze\/sensors'/ });
  assert.throws(() => lab.toggleWall(13, 11), { message: /not reachable/ });
  assert.throws(() => lab.toggleWall(99, 0), { message: /outside/ });
  assert.deepEqual(lab.qTable(), before);
  lab.advance(10, false);
  assert.equal(lab.pose().length, 8);
});
