// The bench_crawler workloads through the wasm package under node: crawler environment steps per
// second (random joint rates, 50 physics steps each) and SAC training steps per second (an
// environment step plus learning) with the browser preset and the paper's.
// node bench/crawler.mjs   (after SNAKELAB_FEATURES=bench scripts/build-pkg.sh, which builds pkg-bench/)
import { CrawlerBench } from '../pkg-bench/node.js';

const median = (v) => [...v].sort((a, b) => a - b)[v.length >> 1];

function rate(run, n) {
  const t0 = performance.now();
  run(n);
  return n / ((performance.now() - t0) / 1000);
}

const bench = new CrawlerBench(1);
// V8 needs a few seconds before its code is at full speed.
const warmEnd = performance.now() + 3000;
while (performance.now() < warmEnd) bench.envSteps(200);
const env = [0, 1, 2, 3, 4].map(() => rate((n) => bench.envSteps(n), 2000));
console.log(JSON.stringify({ bench: 'crawler env steps/s', target: 'wasm-node', value: Math.round(median(env)) }));
for (const [preset, n] of [['crawler', 1000], ['paper', 200]]) {
  bench.setupTraining(preset);
  const runs = [0, 1, 2].map(() => rate((k) => bench.trainSteps(k), n));
  console.log(JSON.stringify({ bench: `crawler SAC training steps/s (${preset})`, target: 'wasm-node', value: Number(median(runs).toFixed(1)) }));
}
