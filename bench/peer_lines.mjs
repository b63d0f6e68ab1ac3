// Turns the Python peers' output (`shared/peers/run.sh sac` and `run.sh torch`, run on this
// machine in the same benchmark run as ours) into the JSON lines `bench/report.mjs` reads, under
// the names of our figures they stand beside, so the table's peer column is measured, not quoted.
//   shared/peers/run.sh sac | node bench/peer_lines.mjs
import { createInterface } from 'node:readline';

// SB3 SAC on Swimmer-v5 (8 observations, 2 actions, batch 256, one gradient step per
// environment step): our update benchmark uses the same shapes.
const SAC_CONFIGS = { def64: '(64,64)', def256: '(256,256)' };
// PyTorch, one thread: `UPDATE h=64x64 batch256 fwd+bwd+Adam: median 1744 upd/s` and
// `INFER h=64x64 batch1 inference_mode: median 22.1 us`.
const TORCH_LINE = /^(UPDATE|INFER) h=(\d+)x(\d+) batch\d+ [^:]*: median ([\d.]+) (upd\/s|us)/;

const emit = (bench, value, peer) =>
  console.log(JSON.stringify({ bench, target: 'peer', value: Number(value.toFixed(2)), peer }));

for await (const line of createInterface({ input: process.stdin })) {
  if (line.startsWith('{')) {
    const r = JSON.parse(line);
    const name = SAC_CONFIGS[r.cfg];
    if (name && r.updates_per_s) {
      emit(`sac updates/s ${name} batch 256`, r.updates_per_s, 'SB3 SAC on Swimmer-v5, measured');
    }
    continue;
  }
  const m = TORCH_LINE.exec(line);
  if (!m) continue;
  const [, kind, h1, h2, value] = m;
  if (kind === 'UPDATE' && h1 === '64' && h2 === '64') {
    emit('mlp 10-64-64-1 fwd+bwd+adam/s batch 256', Number(value), 'PyTorch, measured');
  } else if (kind === 'INFER') {
    emit(`sac (${h1},${h2}) batch-1 inference µs (lower is better)`, Number(value), 'PyTorch MLP batch-1, measured');
  }
}
