// The bench_learners workloads through the wasm package under node, one JSON line per figure.
// node bench/learners.mjs   (after SNAKELAB_FEATURES=bench scripts/build-pkg.sh, which builds pkg-bench/)
import { LearnerBench } from '../pkg-bench/node.js';

// Seconds per call of f(reps), best of 9 runs (the machine is shared: the fastest run is the
// least disturbed), after V8's warm-up.
function bestOf(reps, f) {
  let best = Infinity;
  for (let i = 0; i < 9; i++) {
    const t0 = performance.now();
    f(reps);
    best = Math.min(best, (performance.now() - t0) / 1000 / reps);
  }
  return best;
}

const line = (bench, value, extra = {}) => console.log(JSON.stringify({ bench, target: 'wasm-node', value: Number(value.toFixed(2)), ...extra }));
const b = new LearnerBench();

// V8 needs a few seconds before its code is at full speed.
b.setupSac(8, 2, 64, 64);
const warmEnd = performance.now() + 3000;
while (performance.now() < warmEnd) {
  b.sacUpdates(20);
  b.matmul(256, 64, 64, 50);
}

let peak = 0;
for (const [m, n, k] of [[256, 64, 64], [256, 256, 256]]) {
  const flops = 2 * m * n * k;
  const reps = Math.max(1, Math.round(1e8 / flops));
  const gflops = flops / bestOf(reps, (r) => b.matmul(m, n, k, r)) / 1e9;
  peak = Math.max(peak, gflops);
  line(`matmul GFLOP/s ${m}x${k}·${k}x${n}`, gflops, { kernel: 'Simd128' });
}

for (const [h, reps] of [[64, 100], [256, 10]]) {
  const name = `(${h},${h})`;
  b.setupSac(8, 2, h, h);
  b.sacUpdates(2);
  const before = b.flopCount();
  b.sacUpdates(1);
  const flops = b.flopCount() - before;
  const secs = bestOf(reps, (r) => b.sacUpdates(r));
  line(`sac updates/s ${name} batch 256`, 1 / secs);
  line(`sac ${name} update GFLOP/s`, flops / secs / 1e9, { mflop_per_update: Number((flops / 1e6).toFixed(1)), fraction_of_matmul_peak: Number((flops / secs / 1e9 / peak).toFixed(2)) });
  line(`sac ${name} batch-1 inference µs (lower is better)`, bestOf(20000, (r) => b.sacInference(r)) * 1e6);
}

b.setupDqn(4, 2);
line('dqn updates/s (120,84) batch 128', 1 / bestOf(500, (r) => b.dqnUpdates(r)));
line('mlp 10-64-64-1 fwd+bwd+adam/s batch 256', 1 / bestOf(500, (r) => b.mlpSteps(r)));
b.free();
