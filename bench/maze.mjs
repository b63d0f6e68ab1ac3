// The bench_maze workload through the wasm package under node: Q-learning updates per second.
// node bench/maze.mjs   (after scripts/build-pkg.sh)
import { MazeLab } from '../pkg/node.js';

const config = (seed) => ({
  env: { encoding: 'position', moves: 'absolute' },
  learning: { learning_rate: 0.1, discount: 0.9, epsilon: { start: 0.1, decay: 1.0, min: 0 } },
  max_steps: 10000,
  seed,
});

function run(seed) {
  const lab = new MazeLab(config(seed));
  const t0 = performance.now();
  let updates = 0;
  while (lab.historySince(0).length < 1000 * 5) updates += lab.advance(100000, false).steps;
  const secs = (performance.now() - t0) / 1000;
  const episodes = lab.historySince(0);
  // advance() may run past the 1000th episode inside its last call: count only those steps.
  let counted = 0;
  for (let i = 0; i < 1000 * 5; i += 5) counted += episodes[i + 1];
  return (counted / updates) * (updates / secs);
}

// V8 needs a few seconds before its code is at full speed.
const warmEnd = performance.now() + 3000;
while (performance.now() < warmEnd) run(0);
const rates = [];
for (let round = 0; round < 2; round++) for (const seed of [0, 1, 2]) rates.push(run(seed));
rates.sort((a, b) => a - b);
console.log(JSON.stringify({ bench: 'maze q-learning updates/s', target: 'wasm-node', value: Math.round(rates[rates.length >> 1]) }));
