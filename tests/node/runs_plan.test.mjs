// The pure parts of a page experiment (www/runs/plan.js): the runs count, a link's seeds and
// sweep and the `compare` attribute are checked and refused by name, runs are dealt out to at
// most the browser's cores, each run saves under its own key (a comparison's B runs under keys
// naming it), the runs' CSV files become one with run (setting, value) and seed columns, the
// compare menu offers the config's settings, and the records a summary reads are each run's
// own field in order.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { MAX_RUNS, RunRecords, assignRuns, comparableSettings, curveEvery, mergeRunCsv, parseCompare, parseRuns, runSeeds, runStore, splitExperiment, valueAt } from '../../www/runs/plan.js';

test('runs: a whole number 1 to MAX_RUNS, blank is 1, anything else names `runs`', () => {
  assert.equal(parseRuns(null), 1);
  assert.equal(parseRuns(' 8 '), 8);
  assert.equal(parseRuns(String(MAX_RUNS)), MAX_RUNS);
  for (const bad of ['0', '-2', '2.5', 'eight', String(MAX_RUNS + 1)]) {
    assert.throws(() => parseRuns(bad), { message: new RegExp(`^runs must be a whole number from 1 to ${MAX_RUNS}, got '${bad}'`) });
  }
});

test("a link's experiment: its seeds, checked; the task config without it", () => {
  assert.deepEqual(splitExperiment({ seed: 3, max_steps: 9 }), { task: { seed: 3, max_steps: 9 }, seeds: null, compare: null });
  assert.deepEqual(splitExperiment({ seed: 3, experiment: { seeds: [3, 4, 9] } }), { task: { seed: 3 }, seeds: [3, 4, 9], compare: null });
  for (const seeds of [[], [1, 1], [1, -1], [0.5], 'x', Array.from({ length: MAX_RUNS + 1 }, (_, i) => i)]) {
    assert.throws(() => splitExperiment({ experiment: { seeds } }), /^Error: experiment\.seeds must be 1 to 64 distinct whole numbers/);
  }
  // A sweep of two values is a comparison of them, A first.
  const sweep = { path: 'learning.learning_rate', values: [0.05, 0.5] };
  assert.deepEqual(splitExperiment({ experiment: { seeds: [1, 2], sweep } }).compare, { path: 'learning.learning_rate', a: 0.05, b: 0.5 });
  for (const bad of [{ path: '', values: [1, 2] }, { path: 'x', values: [1] }, { path: 'x', values: [1, 2, 3] }, { values: [1, 2] }, 'x']) {
    assert.throws(() => splitExperiment({ experiment: { seeds: [1], sweep: bad } }), /^Error: experiment\.sweep must be \{path, values\}/);
  }
  assert.throws(() => splitExperiment({ experiment: { seeds: Array.from({ length: 33 }, (_, i) => i), sweep } }), /^Error: experiment\.seeds: 33 seeds × 2 settings are over the 64 runs/);
});

test('compare: a path and B as JSON or as a name; blank is none; anything else names `compare`', () => {
  assert.equal(parseCompare(null), null);
  assert.equal(parseCompare('  '), null);
  assert.deepEqual(parseCompare('learning.learning_rate:0.5'), { path: 'learning.learning_rate', a: undefined, b: 0.5 });
  assert.deepEqual(parseCompare(' env.slip : true '), { path: 'env.slip', a: undefined, b: true });
  assert.deepEqual(parseCompare('env.moves:four'), { path: 'env.moves', a: undefined, b: 'four' });
  assert.deepEqual(parseCompare('maze:"open"'), { path: 'maze', a: undefined, b: 'open' });
  for (const bad of ['learning.learning_rate', ':0.5', 'learning.:0.5', 'a..b:1', 'x:']) {
    assert.throws(() => parseCompare(bad), { message: `compare must be a setting's path and B's value, as 'learning.learning_rate:0.5', got '${bad}'` });
  }
});

test('the compare menu: every number, truth value and name of the config by path, not the seed', () => {
  const config = { seed: 3, max_steps: 1000, maze: 'paper', learning: { learning_rate: 0.05, decay: { every: 1 } }, env: { slip: false, walls: [1, 2] }, none: null };
  assert.deepEqual(comparableSettings(config), [
    { path: 'max_steps', value: 1000, kind: 'number' },
    { path: 'maze', value: 'paper', kind: 'string' },
    { path: 'learning.learning_rate', value: 0.05, kind: 'number' },
    { path: 'learning.decay.every', value: 1, kind: 'number' },
    { path: 'env.slip', value: false, kind: 'boolean' },
  ]);
  assert.equal(valueAt(config, 'learning.decay.every'), 1);
  assert.equal(valueAt(config, 'learning.nothing.here'), undefined);
});

test('seeds follow the first run; runs are dealt out to at most the cores', () => {
  assert.deepEqual(runSeeds(3, 4), [3, 4, 5, 6]);
  assert.deepEqual(assignRuns(8, 2), { workers: 2, workerOf: [0, 1, 0, 1, 0, 1, 0, 1] });
  assert.deepEqual(assignRuns(3, 16), { workers: 3, workerOf: [0, 1, 2] });
  assert.deepEqual(assignRuns(3, undefined), { workers: 1, workerOf: [0, 0, 0] });
});

test("run 0 keeps the lab's save key, the others get their own, none without one", () => {
  assert.deepEqual([0, 1, 7].map((run) => runStore('maze:/:0', run)), ['maze:/:0', 'maze:/:0/run1', 'maze:/:0/run7']);
  assert.equal(runStore(null, 3), null);
  // A comparison's B runs: keys that name the setting and B's value.
  const b = { path: 'learning.learning_rate', value: 0.5 };
  assert.equal(runStore('maze:/:0', 4, b), 'maze:/:0/learning.learning_rate=0.5/run4');
  assert.notEqual(runStore('maze:/:0', 4, { ...b, value: 0.3 }), runStore('maze:/:0', 4, b));
});

test("the runs' CSV files as one, rows of every run with run and seed first", () => {
  const answers = [
    [{ file: 'maze-episodes.csv', csv: 'episode,steps\n1,40\n2,30\n' }],
    [{ file: 'maze-episodes.csv', csv: 'episode,steps\n1,50\n' }],
  ];
  assert.deepEqual(mergeRunCsv(answers, [5, 6]), [{ file: 'maze-episodes.csv', csv: 'run,seed,episode,steps\n0,5,1,40\n0,5,2,30\n1,6,1,50\n' }]);
  // Comparing: each run's setting index and value (as JSON, quoted as CSV when it must be).
  const settings = [{ setting: 0, value: 0.05 }, { setting: 1, value: 'open,wide' }];
  assert.deepEqual(mergeRunCsv(answers, [5, 5], settings), [{ file: 'maze-episodes.csv', csv: 'run,setting,value,seed,episode,steps\n0,0,0.05,5,1,40\n0,0,0.05,5,2,30\n1,1,"""open,wide""",5,1,50\n' }]);
});

test("a run's history: its seed, steps, first record and every field's values in order", () => {
  const records = new RunRecords(2, 'episode');
  records.add(0, [{ episode: 1, steps: 40, total_reward: -3 }, { episode: 2, steps: 30, total_reward: -2 }]);
  records.add(1, [{ episode: 4, steps: 9, total_reward: 1 }]);
  records.add(0, [{ episode: 3, steps: 20, total_reward: -1 }]);
  assert.deepEqual(records.histories([5, 6], [90, 12]), [
    { setting: 0, seed: 5, steps: 90, first: 1, fields: { steps: [40, 30, 20], total_reward: [-3, -2, -1] } },
    { setting: 0, seed: 6, steps: 12, first: 4, fields: { steps: [9], total_reward: [1] } },
  ]);
  assert.deepEqual(records.histories([5, 5], [90, 12], [0, 1]).map((h) => [h.setting, h.seed]), [[0, 5], [1, 5]]);
  assert.deepEqual(records.at(0, 'steps', [2, 3, 4]), [30, 20, null]);
  assert.deepEqual(records.at(1, 'steps', [3, 4]), [null, 9]);
  assert.equal(records.shortest, 1);

  // Handed on in pieces, the copy has the same histories.
  const copy = new RunRecords(2, 'episode');
  copy.append(records.news());
  records.add(1, [{ episode: 5, steps: 8, total_reward: 2 }]);
  copy.append(records.news());
  assert.deepEqual(copy.histories([5, 6], [90, 12]), records.histories([5, 6], [90, 12]));
  assert.deepEqual(records.news().map((n) => n.count), [0, 0]);
  assert.throws(() => copy.append([{ first: 1, from: 0, count: 0, fields: {} }, { first: 4, from: 0, count: 0, fields: {} }]), /^Error: run 0: records from 0 after 3$/);
  assert.deepEqual([1, 120, 121, 5000].map((n) => curveEvery(n)), [1, 1, 2, 42]);
});
