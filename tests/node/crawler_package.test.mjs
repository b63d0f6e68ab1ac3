// The npm package's crawler (DeepLab with task "crawler") trains from Node, reproduces the
// native seeded run bit for bit (the golden file of tests/determinism/crawler.rs), gives its
// pose and Fig. 4 trace in the documented layout, and throws readable errors.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { DeepLab } from '../../pkg/node.js';

const golden = readFileSync(new URL('../fixtures/crawler_sac_seed9.txt', import.meta.url), 'utf8').split('\n');

function f64Bits(x) {
  const view = new DataView(new ArrayBuffer(8));
  view.setFloat64(0, x);
  return view.getBigUint64(0).toString(16).padStart(16, '0');
}

test('the seeded crawler run in wasm matches the native golden run', () => {
  const lab = new DeepLab({
    task: 'crawler', seed: 9, crawler: { reward: 'forward' },
    // The golden run's settings: the crawler preset with smaller networks and batches.
    sac: { ...DeepLab.sacPreset('crawler'), hidden: [32, 32], batch_size: 64, learning_starts: 200 },
  });
  lab.advance(600, false);
  const flat = lab.historySince(0);
  const lines = [];
  for (let i = 0; i < flat.length; i += 5) lines.push(`episode ${flat[i]} ${flat[i + 1]} ${f64Bits(flat[i + 2])}`);
  lab.distancesSince(0).forEach((d, i) => lines.push(`distance ${i + 1} ${f64Bits(d)}`));
  const expected = golden.filter((l) => l.startsWith('episode') || l.startsWith('distance'));
  assert.deepEqual(lines, expected);
  lab.free();
});

test('sacPreset gives a preset\'s every setting and names an unknown one', () => {
  const crawler = DeepLab.sacPreset('crawler');
  assert.deepEqual(crawler.hidden, [64, 64]);
  assert.equal(crawler.n_step, 4);
  assert.equal(DeepLab.sacPreset('paper').use_sde, true);
  assert.equal(DeepLab.sacPreset('sb3').n_step, undefined, 'a one-step preset leaves n_step out (its default, 1)');
  assert.throws(() => DeepLab.sacPreset('fast'), /unknown SAC preset 'fast'/);
});

test('pose, trace and reward switch have the documented shapes', () => {
  const lab = new DeepLab({ task: 'crawler', sac: { hidden: [8, 8], learning_starts: 20, batch_size: 16 }, seed: 1 });
  assert.equal(lab.crawlerPose().length, 6 * 3);
  lab.advance(30, false);
  const trace = lab.crawlerTrace(10);
  assert.equal(trace.steps, 10);
  assert.equal(trace.actions.length, 50);
  assert.equal(trace.angles.length, 50);
  assert.equal(trace.path.length, 22);
  assert.equal(trace.poses.length, 11 * 18);
  lab.setCrawlerReward('forward');
  assert.ok(Math.abs(lab.crawlerTrace(10).total_reward - lab.crawlerTrace(10).distance) < 1e-3);
  assert.throws(() => lab.setCrawlerReward('sideways'), /unknown crawler reward 'sideways'/);
  lab.free();
});

test('the paper preset builds the paper\'s SAC ((256, 256), gSDE) and trains', () => {
  const lab = new DeepLab({ task: 'crawler', preset: 'paper', crawler: { reward: 'paper' }, seed: 2 });
  assert.equal(lab.config().preset, 'paper');
  assert.equal(lab.advance(20, false).steps, 20);
  assert.match(lab.exportJson(), /"kind":\s*"sac-actor"[\s\S]*256/);
  lab.free();
});

test('bad configs and crawler calls on another task throw readable errors', () => {
  assert.throws(() => new DeepLab({ task: 'crawler', crawler: { max_torque: -1 } }), /max_torque.*-1/);
  assert.throws(() => new DeepLab({ task: 'crawler', crawler: { legs: 4 } }), /unknown field `legs`/);
  const pendulum = new DeepLab({ task: 'pendulum', sac: { hidden: [8, 8] } });
  assert.throws(() => pendulum.crawlerPose(), /only the crawler has this; the lab runs pendulum/);
  pendulum.free();
});
