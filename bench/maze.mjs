// The bench_maze workload through the wasm package under node: Q-learning updates per second.
// node bench/maze.mjs   (after scripts/build-pkg.sh)
import { MazeLab } from '../pkg/node.js';

const config = (seed) => ({
  env: { encoding: 'position', moves: 'absolute' },
  learning: { learning_rate: 0.1, discount: 0.9, epsilon: { start: 0.1, decay: 1.0, min: 0 } },
  max_steps: 10000,
  seed,
});

// One seed's 1000 episodes, in calls of 2000 steps (a page frame's worth); the last call may
// run into episode 1001, and its steps count too, since they were timed.
function run(seed) {
  const lab = new MazeLab(config(seed));
  const t0 = performance.now();
  let updates = 0;
  while (lab.pose()[7] < 1000) updates += lab.advance(2000, false).steps;
  const rate = updates / ((performance.now() - t0) / 1000);
  lab.free(); // release the wasm memory now, not at some later GC
  return rate;
}

// V8 needs a few seconds before its code is at full speed.
const warmEnd = performance.now() + 3000;
while (performance.now() < warmEnd) run(0);
const rates = [];
for (let round = 0; round < 10; round++) for (const seed of [0, 1, 2]) rates.push(run(seed));
rates.sort((a, b) => a - b);
console.log(JSON.stringify({ bench: 'maze q-learning updates/s', target: 'wasm-node', value: Math.round(rates[rates.length >> 1]) }));
