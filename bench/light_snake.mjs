// The bench_light_snake workloads through the wasm package under node: physics steps per second
// of the 6-link top-view body (empty and peg arena) and the paper's 50-trial learning run.
// node bench/light_snake.mjs   (after scripts/build-pkg.sh)
import { LightSnakeLab } from '../pkg/node.js';

const median = (v) => [...v].sort((a, b) => a - b)[v.length >> 1];

function physicsRate(arena, seed) {
  const lab = new LightSnakeLab({ env: { reward: 'approach-the-light', arena }, seed });
  const dt = lab.config().env.world.dt;
  const t0 = performance.now();
  const done = lab.advanceDecisions(200, 'greedy');
  const secs = (performance.now() - t0) / 1000;
  lab.free();
  return done.simulated_seconds / dt / secs;
}

function learningRun(seed) {
  const lab = new LightSnakeLab({ seed });
  const t0 = performance.now();
  lab.trainTrials(50);
  const secs = (performance.now() - t0) / 1000;
  lab.free();
  return secs;
}

// V8 needs a few seconds before its code is at full speed.
const warmEnd = performance.now() + 3000;
while (performance.now() < warmEnd) physicsRate('empty', 9);
for (const arena of ['empty', 'pegs']) {
  const rates = [0, 1, 2, 3, 4].map((s) => physicsRate(arena, s));
  console.log(JSON.stringify({ bench: `light-snake physics steps/s (${arena})`, target: 'wasm-node', value: Math.round(median(rates)) }));
}
const runs = [1, 2, 3].map(learningRun);
console.log(JSON.stringify({ bench: 'light-snake 50-trial learning run, s', target: 'wasm-node', value: Number(median(runs).toFixed(3)) }));
console.log(JSON.stringify({ bench: 'light-snake learning trials/s', target: 'wasm-node', value: Number((50 / median(runs)).toFixed(2)) }));
