// The npm package's DeepLab trains SAC and DQN from Node, reproduces the native run for the
// same seed bit for bit (the golden files of tests/determinism/learners.rs), round-trips its
// policy, and throws readable errors for bad configs and inputs without losing its policy.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { DeepLab } from '../../pkg/node.js';

const golden = (name) => readFileSync(new URL(`../fixtures/${name}`, import.meta.url), 'utf8').split('\n');

function f64Bits(x) {
  const view = new DataView(new ArrayBuffer(8));
  view.setFloat64(0, x);
  return view.getBigUint64(0).toString(16).padStart(16, '0');
}

function episodeLines(lab) {
  const flat = lab.historySince(0);
  const lines = [];
  for (let i = 0; i < flat.length; i += 5) lines.push(`episode ${flat[i]} ${flat[i + 1]} ${f64Bits(flat[i + 2])}`);
  return lines;
}

test('SAC on Pendulum in wasm gives the native run\'s episode returns for seed 3', () => {
  const lab = new DeepLab({
    task: 'pendulum', seed: 3,
    sac: { hidden: [64, 64], batch_size: 64, learning_starts: 100, learning_rate: 1e-3 },
  });
  lab.advance(800, false);
  assert.deepEqual(episodeLines(lab), golden('sac_pendulum_seed3.txt').filter((l) => l.startsWith('episode')));
  assert.equal(lab.stats().updates, 700);
  lab.free();
});

test('DQN on CartPole in wasm gives the native run\'s episodes for seed 3', () => {
  const lab = new DeepLab({
    task: 'cartpole', seed: 3,
    dqn: { hidden: [64, 64], batch_size: 32, buffer_size: 2000, learning_starts: 200, train_frequency: 1, target_network_frequency: 100, total_timesteps: 3000, learning_rate: 1e-3 },
  });
  lab.advance(3000, false);
  assert.deepEqual(episodeLines(lab), golden('dqn_cartpole_seed3.txt').filter((l) => l.startsWith('episode')));
  lab.free();
});

test('an exported policy loads into another lab and acts the same', () => {
  const a = new DeepLab({ sac: { hidden: [16, 16], learning_starts: 50, batch_size: 32 }, seed: 1 });
  a.advance(300, false);
  const b = new DeepLab({ sac: { hidden: [16, 16] }, seed: 2 });
  b.importJson(a.exportJson());
  const obs = new Float32Array([0.2, -0.9, 1.5]);
  assert.deepEqual(b.policyAction(obs), a.policyAction(obs));
  assert.deepEqual(b.evaluate(2, 5), a.evaluate(2, 5));
  a.free();
  b.free();
});

test('bad configs and inputs throw readable errors and keep the policy', () => {
  assert.throws(() => new DeepLab({ sac: { batch_size: -1 } }), /invalid config.*-1/);
  assert.throws(() => new DeepLab({ sac: { buffer_size: 10, batch_size: 64 } }), /batch_size.*larger than the replay capacity/);
  assert.throws(() => new DeepLab({ task: 'cartpole', algo: 'sac' }), /SAC needs continuous actions/);
  const lab = new DeepLab({ sac: { hidden: [8, 8] } });
  assert.throws(() => lab.policyAction(new Float32Array([1, 2])), /wrong shape for observation: expected 3 numbers, got 2 numbers/);
  const before = lab.exportJson();
  const cartpole = new DeepLab({ task: 'cartpole', dqn: { hidden: [8] } });
  assert.throws(() => lab.importJson(cartpole.exportJson()), /for task 'cartpole', not 'pendulum'/);
  assert.equal(lab.exportJson(), before);
  assert.equal(lab.advance(10, false).steps, 10);
  lab.free();
  cartpole.free();
});

test('a config is read from the JS value: absent, undefined and null optional fields are defaults', () => {
  const lab = new DeepLab({ sac: { hidden: [8, 8], target_entropy: null }, max_steps: null, algo: undefined, preset: undefined });
  assert.equal(lab.config().max_steps, null);
  assert.equal(lab.advance(5, false).steps, 5);
  const bare = Object.assign(Object.create(null), { seed: 2, sac: { hidden: [8] } });
  assert.equal(new DeepLab(bare).config().seed, 2);
  assert.throws(() => new DeepLab({ max_steps: NaN }), /invalid config at `max_steps`: must be a finite number, got NaN/);
  assert.throws(() => new DeepLab({ sac: { target_entropy: NaN } }), /`sac.target_entropy`: must be a finite number/);
  assert.throws(() => new DeepLab(new Map([['seed', 1]])), /config must be a plain object, got Map/);
  assert.throws(() => new DeepLab({ dqn: { hidden: [8] } }), /`dqn` is given but the learner is SAC/);
  assert.throws(() => new DeepLab({ sac: { hidden: [8], nope: 1 } }), /invalid config at `sac.nope`: unknown field `nope`/);
  lab.free();
});
