// The bench_codesign workloads through the wasm package under node, one job at a time (one
// worker): node bench/codesign.mjs   (after scripts/build-pkg.sh)
import { CodesignRun, DesignJob } from '../pkg/node.js';

const line = (bench, value, extra = {}) => console.log(JSON.stringify({ bench, target: 'wasm-node', value: Number(value.toFixed(2)), ...extra }));

// Runs every job of every round in turn, as a single worker would; returns the designs done.
function runAll(run) {
  for (;;) {
    const jobs = run.nextJobs();
    if (jobs.length === 0) return run.designs().length;
    for (const spec of jobs) {
      const job = new DesignJob(spec);
      while (!job.advance(2000).done);
      run.submit(job.result());
      job.free();
    }
  }
}

// V8 needs a few seconds before its code is at full speed.
const warm = new CodesignRun({ initial_designs: 1, designs: 0, episodes: 5 });
const warmEnd = performance.now() + 3000;
while (performance.now() < warmEnd) {
  const job = new DesignJob(warm.nextJobs()[0]);
  while (!job.advance(500).done && performance.now() < warmEnd);
  job.free();
}
warm.free();

const run = new CodesignRun({});
const spec = run.nextJobs()[0];
let t0 = performance.now();
const job = new DesignJob(spec);
while (!job.advance(2000).done);
const secs = (performance.now() - t0) / 1000;
line('codesign one design job s (default schedule, lower is better)', secs, { env_steps: spec.episodes * 200 });
job.free();
run.free();

const short = new CodesignRun({ initial_designs: 2, designs: 4 });
t0 = performance.now();
const n = runAll(short);
line('codesign designs/hour default schedule, 1 thread(s)', (n / ((performance.now() - t0) / 1000)) * 3600);
short.free();
