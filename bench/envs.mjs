// Every robot's environment from JS: env steps per second with random actions (resetting when
// an episode ends), one step per call through `Env` and 16 environments per call through
// `EnvBatch` (each batched step counts 16 env steps). The same cases as
// examples/bench_envs.rs, which gives the native figure.
// node bench/envs.mjs   (after scripts/build-pkg.sh)
import { Env, EnvBatch } from '../pkg/node.js';

const BATCH = 16;
const CASES = [
  ['maze', 'maze', {}],
  ['light-snake (empty)', 'light-snake', {}],
  ['light-snake (pegs)', 'light-snake', { env: { arena: 'pegs' } }],
  ['snake (10x10 board)', 'snake', {}],
  ['snake (endless)', 'snake', { map: { endless: {} } }],
  ['crawler', 'crawler', {}],
  ['serpent', 'serpent', { design: new Array(8).fill(0.07) }],
  ['cartpole', 'cartpole', {}],
  ['pendulum', 'pendulum', {}],
];

// Random actions drawn ahead of time, so the figure is the env's and the boundary's, not Math.random's.
function actions(space, count) {
  if (space.type === 'Discrete') return Float64Array.from({ length: count }, () => Math.floor(Math.random() * space.n));
  const d = space.shape[0];
  return Float32Array.from({ length: count * d }, (_, i) => space.low[i % d] + (space.high[i % d] - space.low[i % d]) * Math.random());
}

// Calls `step()` (which returns the env steps it took) for `seconds`, after a warm-up; env steps/s.
function rate(step, seconds = 1) {
  const warm = performance.now() + 300;
  while (performance.now() < warm) step();
  const t0 = performance.now();
  let n = 0;
  while (performance.now() - t0 < seconds * 1000) n += step();
  return n / ((performance.now() - t0) / 1000);
}

for (const [label, name, config] of CASES) {
  const env = new Env(name, config);
  const space = env.actionSpace;
  const d = space.type === 'Discrete' ? 1 : space.shape[0];
  const pool = actions(space, 4096);
  let k = 0;
  env.reset({ seed: 1 });
  const one = rate(() => {
    const i = k++ % 4096;
    const step = env.step(space.type === 'Discrete' ? pool[i] : pool.subarray(i * d, i * d + d));
    if (step.terminated || step.truncated) env.reset();
    return 1;
  });
  console.log(JSON.stringify({ bench: `env steps/s: ${label}`, target: 'wasm-node', value: Math.round(one) }));
  env.free();

  const batch = new EnvBatch(name, config, BATCH);
  const batchPool = actions(space, 256 * BATCH);
  batch.reset(1);
  let j = 0;
  const batched = rate(() => {
    const i = j++ % 256;
    batch.step(batchPool.subarray(i * BATCH * d, (i + 1) * BATCH * d));
    return BATCH;
  });
  console.log(JSON.stringify({ bench: `env steps/s, batched x${BATCH}: ${label}`, target: 'wasm-node', value: Math.round(batched) }));
  batch.free();
}
