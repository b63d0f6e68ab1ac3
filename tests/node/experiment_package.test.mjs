// Experiments through the npm package: the shared experiment (tests/fixtures/experiment) gives,
// in wasm, the summary and history the native run wrote, number for number; runs trained in
// separate labs (as the page's workers train them) and summarised with Experiment.summarizeRuns
// give that same summary, also when each lab is built from the package's plan of its run
// (`Experiment.runConfigs`, as the page builds a comparison's runs); the sweep's comparison is
// in it; bad input throws kind and field.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { Experiment, MazeLab } from '../../pkg/node.js';

const fixture = (name) => readFileSync(new URL(`../fixtures/experiment/${name}`, import.meta.url), 'utf8');
const { experiment: config, advance } = JSON.parse(fixture('config.json'));
const golden = JSON.parse(fixture('summary.json'));

test('the shared experiment gives the native summary and history in wasm', () => {
  const experiment = new Experiment(config);
  assert.equal(experiment.runCount(), 6);
  for (const steps of advance) experiment.advance(steps);
  assert.equal(experiment.steps(), 8000);
  assert.deepStrictEqual(experiment.summary(), golden);
  assert.equal(experiment.historyCsv(), fixture('history.csv'));
});

test('the summary compares the sweep\'s two settings by their finals', () => {
  const [comparison] = golden.comparisons;
  assert.deepEqual([comparison.a_value, comparison.b_value], config.sweep.values);
  const finals = (s) => golden.settings[s].runs.map((r) => r.final_value);
  const mean = (v) => v.reduce((a, b) => a + b, 0) / v.length;
  const { difference, interval, p } = comparison.finals;
  assert.ok(Math.abs(difference - (mean(finals(0)) - mean(finals(1)))) < 1e-9, `difference ${difference}`);
  assert.ok(interval.low <= difference && difference <= interval.high, JSON.stringify(interval));
  assert.ok(p > 0 && p <= 1, `p ${p}`);
});

test('runs trained in their own labs, summarised by summarizeRuns, give the same summary', () => {
  // As the page does it: one lab per run (one per worker there), each built from its setting's
  // config and seed, trained by the same calls; then their records summarised together.
  const runs = [];
  golden.settings.forEach((setting, index) => {
    for (const seed of config.seeds) {
      const lab = new MazeLab({ ...setting.config, seed });
      for (const steps of advance) lab.advance(steps, false);
      runs.push({ setting: index, seed, steps: 8000, ...lab.recordsSince(0) });
    }
  });
  runs.reverse();
  assert.deepStrictEqual(Experiment.summarizeRuns(config, runs), golden);
  assert.equal(Experiment.summarizeRuns(config, runs.map((r, i) => (i === 2 ? { ...r, steps: 10 } : r))).steps, 10);
});

test('labs built from runConfigs alone, trained on their own, give the golden summary', () => {
  // The page's way: it names no setting's value itself; the plan gives each run's config.
  const planned = Experiment.runConfigs(config);
  assert.deepEqual(planned.map((r) => [r.setting, r.seed]), config.sweep.values.flatMap((_, s) => config.seeds.map((seed) => [s, seed])));
  const runs = planned.map(({ setting, value, seed, config: labConfig }) => {
    assert.equal(labConfig.learning.learning_rate, value);
    assert.equal(labConfig.seed, seed);
    assert.deepEqual(value, config.sweep.values[setting]);
    const lab = new MazeLab(labConfig);
    for (const steps of advance) lab.advance(steps, false);
    return { setting, seed, steps: 8000, ...lab.recordsSince(0) };
  });
  assert.deepStrictEqual(Experiment.summarizeRuns(config, runs), golden);
  // A partial config keeps what the caller wrote; the plan fills only the swept setting's level.
  const [run] = Experiment.runConfigs({ lab: 'maze', config: { max_steps: 9 }, seeds: [4], sweep: { path: 'learning.discount', values: [0.5, 0.8] } });
  assert.deepEqual(run.config, { max_steps: 9, seed: 4, learning: { ...MazeLab.defaultConfig().learning, discount: 0.5 } });
  assert.deepEqual(refusal(() => Experiment.runConfigs({ ...config, sweep: { path: 'learning.rate', values: [1, 2] } })), { kind: 'config', field: 'sweep.path' });
  assert.deepEqual(refusal(() => Experiment.runConfigs({ ...config, sweep: { ...config.sweep, values: [0.1, 0.1] } })), { kind: 'config', field: 'sweep.values' });
  assert.deepEqual(refusal(() => Experiment.runConfigs({ ...config, sweep: { path: 'learning.discount', values: [0.5, 3] } })), { kind: 'config', field: 'config.learning.discount' });
});

test('summarizeRuns of an experiment\'s own records equals its summary()', () => {
  const small = { ...config, seeds: [4, 5], resamples: 50, permutations: 50 };
  const experiment = new Experiment(small);
  experiment.advance(1500);
  const runs = experiment.recorded();
  assert.equal(runs.length, 4);
  assert.ok(runs[0].values instanceof Float64Array);
  assert.deepStrictEqual(Experiment.summarizeRuns(small, [runs[3], runs[1], runs[0], runs[2]]), experiment.summary());
});

// What `call` threw: {kind, field} (an Error).
function refusal(call) {
  try {
    call();
  } catch (e) {
    assert.ok(e instanceof Error, `threw a non-Error: ${e}`);
    return { kind: e.kind, field: e.field };
  }
  assert.fail('the call returned');
}

test('bad experiments and bad runs are refused with kind and field', () => {
  const refused = (options) => refusal(() => new Experiment({ ...config, ...options }));
  assert.deepEqual(refused({ seeds: [] }), { kind: 'config', field: 'seeds' });
  assert.deepEqual(refused({ seeds: [1, 1] }), { kind: 'config', field: 'seeds' });
  assert.deepEqual(refused({ seeds: [-1] }), { kind: 'config-format', field: 'seeds[0]' });
  assert.deepEqual(refused({ seeds: [2 ** 53] }), { kind: 'config-format', field: 'seeds[0]' });
  assert.deepEqual(refused({ metric: 'speed' }), { kind: 'config', field: 'metric' });
  assert.deepEqual(refused({ sweep: { path: 'learning.rate', values: [1, 2] } }), { kind: 'config', field: 'sweep.path' });
  assert.deepEqual(refused({ config: { learning: { discount: 3 } } }), { kind: 'config', field: 'config.learning.discount' });
  assert.deepEqual(refused({ resamples: NaN }), { kind: 'config-format', field: 'resamples' });
  assert.deepEqual(refused({ lab: 'mace' }), { kind: 'config-format', field: 'lab' });
  assert.deepEqual(refusal(() => new Experiment(new Map())), { kind: 'config-format', field: null });

  const experiment = new Experiment({ ...config, seeds: [1] });
  for (const steps of [-1, 1.5, NaN, 1_000_001, 'many']) {
    assert.deepEqual(refusal(() => experiment.advance(steps)), { kind: 'argument', field: 'steps' }, String(steps));
  }
  experiment.advance(300);
  const runs = experiment.recorded();
  const small = { ...config, seeds: [1] };
  const bad = (change) => refusal(() => Experiment.summarizeRuns(small, change(runs.map((r) => ({ ...r })))));
  assert.deepEqual(bad((r) => 'runs'), { kind: 'argument', field: 'runs' });
  assert.deepEqual(bad((r) => r.slice(1)), { kind: 'config', field: 'runs' });
  assert.deepEqual(bad((r) => [...r, r[0]]), { kind: 'config', field: 'runs[2].seed' });
  assert.deepEqual(bad((r) => { r[1].seed = 7; return r; }), { kind: 'config', field: 'runs[1].seed' });
  assert.deepEqual(bad((r) => { r[1].seed = -1; return r; }), { kind: 'argument', field: 'runs[1].seed' });
  assert.deepEqual(bad((r) => { r[0].setting = 2; return r; }), { kind: 'config', field: 'runs[0].setting' });
  assert.deepEqual(bad((r) => { r[0].steps = 'all'; return r; }), { kind: 'argument', field: 'runs[0].steps' });
  assert.deepEqual(bad((r) => { r[0].first = 0; return r; }), { kind: 'config', field: 'runs[0].first' });
  assert.deepEqual(bad((r) => { r[0].fields = ['a', 'b', 'c', 'd']; return r; }), { kind: 'config', field: 'runs[0].fields' });
  assert.deepEqual(bad((r) => { r[0].fields = [1]; return r; }), { kind: 'argument', field: 'runs[0].fields[0]' });
  assert.deepEqual(bad((r) => { r[0].values = [...r[0].values, 1]; return r; }), { kind: 'config', field: 'runs[0].values' });
  assert.deepEqual(bad((r) => { r[0].values = ['x']; return r; }), { kind: 'argument', field: 'runs[0].values' });
  assert.deepEqual(bad((r) => [new Map()]), { kind: 'argument', field: 'runs[0]' });
  assert.deepEqual(bad((r) => new Array(65).fill(r[0])), { kind: 'argument', field: 'runs' });
  // The experiment still works after every refusal.
  experiment.advance(10);
  assert.equal(experiment.steps(), 310);
});
