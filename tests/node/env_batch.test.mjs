// EnvBatch steps N envs in one call and gives, bit for bit, what N separate Envs give: env i
// reset with seed + i, an ended episode reset (without a seed) in the same step.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Env, EnvBatch } from '../../pkg/node.js';
import { sample, seededRandom } from './env_checker.mjs';

for (const [name, config] of [['cartpole', {}], ['pendulum', { max_steps: 7 }], ['snake', { map: { board: { rows: 6, cols: 6 } } }], ['crawler', { max_steps: 3 }]]) {
  test(`EnvBatch of ${name} equals separate Envs, autoreset included`, () => {
    const n = 3;
    const batch = new EnvBatch(name, config, n);
    const envs = Array.from({ length: n }, () => new Env(name, config));
    const d = batch.obsLength;
    const first = batch.reset(5);
    envs.forEach((env, i) => {
      const { obs } = env.reset({ seed: 5 + i });
      assert.deepEqual(Array.from(first.subarray(i * d, (i + 1) * d)), Array.from(typeof obs === 'number' ? [obs] : obs));
    });
    const random = seededRandom(9);
    let ends = 0;
    for (let t = 0; t < (name === 'crawler' ? 7 : 40); t++) {
      const actions = envs.map((env) => sample(env.actionSpace, random));
      const flat = Float64Array.from(actions.flatMap((a) => (typeof a === 'number' ? [a] : Array.from(a))));
      const step = batch.step(flat);
      envs.forEach((env, i) => {
        const one = env.step(actions[i]);
        const ended = one.terminated || one.truncated;
        ends += ended;
        const obs = ended ? env.reset().obs : one.obs;
        assert.deepEqual(Array.from(step.obs.subarray(i * d, (i + 1) * d)), Array.from(typeof obs === 'number' ? [obs] : obs), `step ${t} env ${i}`);
        assert.ok(Object.is(step.rewards[i], one.reward));
        assert.equal(step.terminated[i], one.terminated ? 1 : 0);
        assert.equal(step.truncated[i], one.truncated ? 1 : 0);
      });
    }
    assert.ok(ends > 0, 'no episode ended: autoreset untested');
  });
}

test('EnvBatch refuses bad sizes and actions, naming them', () => {
  // 0 passes the facade's integer check and is refused by the batch itself, as a config value.
  assert.throws(() => new EnvBatch('cartpole', {}, 0), { kind: 'config', field: 'n', message: 'invalid config `n`: must be in [1, 4096], got 0' });
  assert.throws(() => new EnvBatch('cartpole', {}, 1.5), { kind: 'argument', field: 'n', message: 'new EnvBatch: `n` must be an integer in [0, 4096], got 1.5' });
  const batch = new EnvBatch('cartpole', {}, 2);
  batch.reset(0);
  assert.throws(() => batch.step([1]), /batch actions/);
  assert.throws(() => batch.step([1, 2]), /invalid action/);
  assert.throws(() => batch.step('x'), /EnvBatch.step: `actions`/);
  assert.throws(() => batch.render(2), /EnvBatch.render: `index`/);
});
