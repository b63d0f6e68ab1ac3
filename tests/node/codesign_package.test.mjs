// The npm package's CodesignRun and DesignJob, driven as a page with workers would drive them
// (job objects and results copied as postMessage copies them), reproduce the native co-design
// run for the same seed bit for bit (tests/determinism/codesign.rs's golden file), resume a
// saved run, and throw readable errors for bad designs, configs and results.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { CodesignRun, DesignJob } from '../../pkg/node.js';

const golden = readFileSync(new URL('../fixtures/codesign_fear_seed4.txt', import.meta.url), 'utf8').split('\n').filter((l) => l.startsWith('design'));
const config = {
  seed: 4, proposer: 'fear', initial_designs: 2, designs: 4, episodes: 2, env: { episode_steps: 25 },
  sac: { hidden: [16, 16], batch_size: 16, learning_starts: 10 }, pso: { particles: 8, iterations: 5 },
};

function f64Bits(x) {
  const view = new DataView(new ArrayBuffer(8));
  view.setFloat64(0, x);
  return view.getBigUint64(0).toString(16).padStart(16, '0');
}

const line = (d) => `design ${d.index} ${d.kind[0].toUpperCase()}${d.kind.slice(1)} ${d.design.map(f64Bits).join(' ')} returns ${d.returns.map(f64Bits).join(' ')}`;

// Runs each job in small advance() slices and submits the results last first.
function runRound(run) {
  const jobs = run.nextJobs();
  const results = jobs.map((spec) => {
    const job = new DesignJob(structuredClone(spec));
    assert.equal(job.lengths().length, 8);
    while (!job.advance(7).done) assert.equal(job.pose().length, 24);
    const r = structuredClone(job.result());
    job.free();
    return r;
  });
  for (const r of results.reverse()) run.submit(r);
  return jobs.length;
}

test('a co-design run in wasm gives the native run for seed 4', () => {
  const run = new CodesignRun(config);
  while (runRound(run) > 0);
  assert.ok(run.done());
  assert.deepEqual(run.designs().map(line), golden);
  const summary = run.summary();
  assert.equal(summary.optimised.length, 2);
  assert.equal(summary.top.length, 6);
  assert.match(run.exportCsv().split('\n')[0], /^index,kind,l0_mm/);
  run.free();
});

test('a run saved mid-round resumes with its finished designs and re-issues the job in flight', () => {
  const run = new CodesignRun(config);
  runRound(run);
  const [first, second] = run.nextJobs();
  const job = new DesignJob(first);
  while (!job.advance(100).done);
  run.submit(job.result());
  const resumed = CodesignRun.resume(run.saveState());
  assert.equal(resumed.designs().length, 2);
  assert.deepEqual(resumed.nextJobs().map((j) => j.id), [second.id]);
  const other = new DesignJob(second);
  while (!other.advance(100).done);
  resumed.submit(other.result());
  while (runRound(resumed) > 0);
  assert.deepEqual(resumed.designs().map(line), golden);
});

test('bad designs, configs and results throw readable errors', () => {
  const run = new CodesignRun(config);
  assert.throws(() => run.surrogate([0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.5]), /segment 7 length 0.5 m is outside the box/);
  assert.throws(() => run.surrogate([0.1, 0.1]), /8 segment lengths, got 2/);
  assert.throws(() => new CodesignRun({ batch: 0 }), /batch/);
  assert.throws(() => new CodesignRun({ nope: 1 }), /unknown field `nope`/);
  const [spec] = run.nextJobs();
  assert.throws(() => new DesignJob({ ...spec, design: [0, 0, 0, 0, 0, 0, 0, Number.NaN] }), /segment 7/);
  assert.throws(() => run.submit({ id: 99, returns: [], transitions: new Float32Array(3) }), /job 99/);
  assert.throws(() => run.submit({ id: spec.id, returns: [1, 2] }), /transitions/);
  assert.throws(() => CodesignRun.resume('{"task":"maze"}'), /saved run/);
  assert.ok(Number.isFinite(run.surrogate([0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05])));
});
