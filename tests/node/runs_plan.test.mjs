// The pure parts of a page experiment (www/runs/plan.js): the runs count and a link's seeds are
// checked and refused by name, runs are dealt out to at most the browser's cores, each run
// saves under its own key, the runs' CSV files become one with run and seed columns, and the
// records a summary reads are each run's own field in order.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { MAX_RUNS, RunRecords, assignRuns, curveEvery, mergeRunCsv, parseRuns, runSeeds, runStore, splitExperiment } from '../../www/runs/plan.js';

test('runs: a whole number 1 to MAX_RUNS, blank is 1, anything else names `runs`', () => {
  assert.equal(parseRuns(null), 1);
  assert.equal(parseRuns(' 8 '), 8);
  assert.equal(parseRuns(String(MAX_RUNS)), MAX_RUNS);
  for (const bad of ['0', '-2', '2.5', 'eight', String(MAX_RUNS + 1)]) {
    assert.throws(() => parseRuns(bad), { message: new RegExp(`^runs must be a whole number from 1 to ${MAX_RUNS}, got '${bad}'`) });
  }
});

test("a link's experiment: its seeds, checked; the task config without it", () => {
  assert.deepEqual(splitExperiment({ seed: 3, max_steps: 9 }), { task: { seed: 3, max_steps: 9 }, seeds: null });
  assert.deepEqual(splitExperiment({ seed: 3, experiment: { seeds: [3, 4, 9] } }), { task: { seed: 3 }, seeds: [3, 4, 9] });
  for (const seeds of [[], [1, 1], [1, -1], [0.5], 'x', Array.from({ length: MAX_RUNS + 1 }, (_, i) => i)]) {
    assert.throws(() => splitExperiment({ experiment: { seeds } }), /^Error: experiment\.seeds must be 1 to 64 distinct whole numbers/);
  }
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
});

test("the runs' CSV files as one, rows of every run with run and seed first", () => {
  const answers = [
    [{ file: 'maze-episodes.csv', csv: 'episode,steps\n1,40\n2,30\n' }],
    [{ file: 'maze-episodes.csv', csv: 'episode,steps\n1,50\n' }],
  ];
  assert.deepEqual(mergeRunCsv(answers, [5, 6]), [{ file: 'maze-episodes.csv', csv: 'run,seed,episode,steps\n0,5,1,40\n0,5,2,30\n1,6,1,50\n' }]);
});

test("a run's history: its seed, steps, first record and every field's values in order", () => {
  const records = new RunRecords(2, 'episode');
  records.add(0, [{ episode: 1, steps: 40, total_reward: -3 }, { episode: 2, steps: 30, total_reward: -2 }]);
  records.add(1, [{ episode: 4, steps: 9, total_reward: 1 }]);
  records.add(0, [{ episode: 3, steps: 20, total_reward: -1 }]);
  assert.deepEqual(records.histories([5, 6], [90, 12]), [
    { seed: 5, steps: 90, first: 1, fields: { steps: [40, 30, 20], total_reward: [-3, -2, -1] } },
    { seed: 6, steps: 12, first: 4, fields: { steps: [9], total_reward: [1] } },
  ]);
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
