// Every env the package makes passes the JS env checker (tests/node/env_checker.mjs, after
// Gymnasium's check_env), and the checker itself fails on envs that break the contract.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Env } from '../../pkg/node.js';
import { checkEnv, contains } from './env_checker.mjs';

// One config per robot and arena, short time limits so episodes end inside the checker's steps.
export const CASES = [
  ['maze', { max_steps: 30 }],
  ['maze', { maze: { generated: { rows: 9, cols: 9, loops: 0.1, seed: 2 } }, env: { encoding: 'position', moves: 'absolute' }, max_steps: 40 }],
  ['light-snake', { max_steps: 3 }],
  ['light-snake', { env: { arena: 'pegs' }, max_steps: 3 }],
  ['snake', {}],
  ['snake', { map: { endless: {} } }],
  ['snake', { features: 'grid', map: { board: { rows: 6, cols: 6 } } }],
  ['crawler', { max_steps: 5 }],
  ['crawler', { crawler: { observe_rates: true }, max_steps: 5 }],
  ['serpent', { design: [0.149, 0.1, 0.05, 0, 0.02, 0.03, 0.04, 0.08], max_steps: 5 }],
  ['cartpole', {}],
  ['pendulum', { max_steps: 20 }],
];

test('the cases cover every env name', () => {
  assert.deepEqual([...new Set(CASES.map(([name]) => name))].sort(), [...Env.names()].sort());
});

for (const [name, config] of CASES) {
  test(`${name} ${JSON.stringify(config)} passes the env checker`, () => {
    const steps = name === 'light-snake' ? 8 : name === 'crawler' || name === 'serpent' ? 12 : 120;
    const { ended } = checkEnv(() => new Env(name, config), { seed: 3, steps });
    assert.ok(ended > 0, 'no episode ended: the end-of-episode checks did not run');
  });
}

test('the checker fails an env whose observation leaves its space, or whose seed does not fix it or change it', () => {
  const wrap = (env, overrides) => ({
    name: env.name, observationSpace: env.observationSpace, actionSpace: env.actionSpace,
    reset: (o) => env.reset(o), step: (a) => env.step(a), render: () => env.render(), renderLayout: () => env.renderLayout(),
    ...overrides,
  });
  const honest = () => new Env('cartpole', {});
  // Claims a narrower observation box than it returns.
  const narrow = () => {
    const env = honest();
    return wrap(env, { observationSpace: { ...env.observationSpace, low: new Float32Array(4), high: new Float32Array(4) } });
  };
  assert.throws(() => checkEnv(narrow), /outside the observation space/);
  // Ignores the seed: every reset draws anew.
  let draws = 0;
  const unseeded = () => { const env = honest(); return wrap(env, { reset: () => env.reset({ seed: draws++ }) }); };
  assert.throws(() => checkEnv(unseeded), /same seed gave two different trajectories/);
  // Ignores the seed and every valid action: every seed gives the one trajectory.
  const fixed = () => {
    const env = honest();
    return wrap(env, { reset: () => env.reset({ seed: 0 }), step: (a) => env.step(contains(env.actionSpace, a) ? 0 : a) });
  };
  assert.throws(() => checkEnv(fixed), /another seed gave the same trajectory/);
  assert.doesNotThrow(() => checkEnv(() => wrap(honest(), {})));
});

test('bad names, configs and seeds throw errors that name them', () => {
  assert.throws(() => new Env('mase'), /unknown environment 'mase' \(known: maze, light-snake/);
  assert.throws(() => new Env('maze', { max_step: 3 }), /max_step/);
  assert.throws(() => new Env('crawler', { max_steps: 0 }), /max_steps/);
  assert.throws(() => new Env('serpent', { design: [1] }), /8 segment lengths/);
  const env = new Env('pendulum');
  assert.throws(() => env.reset({ seed: -1 }), /Env.reset: `seed`/);
  assert.throws(() => env.reset(5), /options/);
  assert.ok(contains(env.observationSpace, env.reset({ seed: 1 }).obs));
});
