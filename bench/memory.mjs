// Memory over time through the npm package in Node: the process's RSS and the wasm instance's
// linear memory, sampled over a long SAC run on Pendulum (default config) and over 100
// construct/train/free cycles of every lab class. Flat means the last sample is the first's,
// give or take the allocator's slack; a leak grows with steps or cycles.
//   node bench/memory.mjs   (after scripts/build-pkg.sh; MEMORY_SAC_SECONDS=300 by default: the
//   default config's run, then half as long with a small replay)
import { readFileSync } from 'node:fs';
import { initSync, CodesignRun, DeepLab, DesignJob, LightSnakeLab, MazeLab, SnakeGameLab } from '../pkg/node.js';

// pkg/node.js has initialised the module; initSync hands back the same instance's exports.
const { memory } = initSync({ module: readFileSync(new URL('../pkg/snakelab_bg.wasm', import.meta.url)) });
const MiB = 1024 * 1024;
const sample = () => ({ rss: process.memoryUsage().rss / MiB, wasm: memory.buffer.byteLength / MiB });

// One JSON line per figure for bench/report.mjs: the last sample, with the first and the max.
function report(what, samples, extra) {
  for (const key of ['rss', 'wasm']) {
    const values = samples.map((s) => s[key]);
    const round = (x) => Number(x.toFixed(1));
    console.log(JSON.stringify({
      bench: `memory ${what}: ${key} MiB (last; lower is better)`, target: 'wasm-node', value: round(values.at(-1)),
      first: round(values[0]), max: round(Math.max(...values)), samples: values.length, ...extra,
    }));
  }
}

// SAC on Pendulum for `seconds`, sampled every 10 s.
function sacRun(what, config, seconds) {
  const sac = new DeepLab(config);
  const samples = [sample()];
  let steps = 0;
  const t0 = performance.now();
  let nextSample = t0 + 10000;
  while (performance.now() - t0 < seconds * 1000) {
    sac.advance(500, false);
    steps += 500;
    if (performance.now() >= nextSample) {
      samples.push(sample());
      nextSample += 10000;
    }
  }
  samples.push(sample());
  sac.free();
  report(what, samples, { steps, seconds: Math.round((performance.now() - t0) / 1000) });
}

// SAC on Pendulum for `total` steps, sampled every 50,000.
function sacSteps(what, config, total) {
  const sac = new DeepLab(config);
  const samples = [sample()];
  const t0 = performance.now();
  for (let steps = 0; steps < total; steps += 1000) {
    sac.advance(1000, false);
    if ((steps + 1000) % 50000 === 0) samples.push(sample());
  }
  sac.free();
  report(what, samples, { steps: total, seconds: Math.round((performance.now() - t0) / 1000) });
  // The whole series, so "flat after the replay filled" can be read off.
  console.log(`${what}: every 50,000 steps, wasm MiB ${samples.map((x) => x.wasm.toFixed(1)).join(' ')}; RSS MiB ${samples.map((x) => x.rss.toFixed(1)).join(' ')}`);
}

// The default config's replay holds 1,000,000 transitions, so it grows for the whole run; with
// a 20,000 one the replay is full after 20,000 steps and anything that grows after is a leak.
const seconds = Number(process.env.MEMORY_SAC_SECONDS ?? 300);
// The full 1,000,000 steps in minutes: a (16, 16) network, batch 16, and a 20,000 replay run
// every code path of the default (acting, storing, sampling, both critics, actor, temperature,
// Polyak) at ~13k steps/s.
sacSteps('SAC Pendulum (16, 16) replay 20,000, 1M steps',
  { task: 'pendulum', sac: { hidden: [16, 16], batch_size: 16, buffer_size: 20000, learning_starts: 100 } },
  Number(process.env.MEMORY_SAC_STEPS ?? 1_000_000));
if (process.env.MEMORY_ONLY_STEPS === '1') process.exit(0);
sacRun('SAC Pendulum default config', { task: 'pendulum' }, seconds);
sacRun('SAC Pendulum replay 20,000', { task: 'pendulum', sac: { hidden: [64, 64], buffer_size: 20000 } }, seconds / 2);

// Every lab class built, trained a little and freed, 100 times.
const codesign = {
  initial_designs: 2, designs: 2, episodes: 1, env: { episode_steps: 20 },
  sac: { hidden: [16, 16], batch_size: 16, learning_starts: 10 }, pso: { particles: 4, iterations: 2 },
};
const labs = {
  MazeLab: () => { const lab = new MazeLab({ seed: 1 }); lab.advance(2000, false); lab.free(); },
  LightSnakeLab: () => { const lab = new LightSnakeLab({ seed: 1 }); lab.advanceDecisions(20, 'train'); lab.free(); },
  SnakeGameLab: () => { const lab = new SnakeGameLab({ racers: ['tabular-q', 'a-star'] }); lab.train(2000); lab.free(); },
  'DeepLab SAC Pendulum': () => { const lab = new DeepLab({ task: 'pendulum' }); lab.advance(300, false); lab.free(); },
  'DeepLab DQN CartPole': () => { const lab = new DeepLab({ task: 'cartpole' }); lab.advance(300, false); lab.free(); },
  'DeepLab SAC crawler': () => { const lab = new DeepLab({ task: 'crawler' }); lab.advance(100, false); lab.free(); },
  'CodesignRun + DesignJob': () => {
    const run = new CodesignRun(codesign);
    for (const spec of run.nextJobs()) {
      const job = new DesignJob(spec);
      while (!job.advance(50).done);
      run.submit(job.result());
      job.free();
    }
    run.free();
  },
};
for (const [name, cycle] of Object.entries(labs)) {
  const cycles = [sample()];
  for (let i = 0; i < 100; i++) {
    cycle();
    if (i % 10 === 9) cycles.push(sample());
  }
  report(`100 cycles of ${name}`, cycles, { cycles: 100 });
}
