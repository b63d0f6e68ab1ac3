// Browser figures of the co-design run, in Debian's headless Chromium through the page itself
// (the <snake-lab task="codesign"> element: its coordinator worker and pool of job workers):
// designs per hour of the native benchmark's workload — the browser default schedule's settings
// with 2 initial + 4 proposed designs (3 rounds of 2, population training included) — with 1 job
// worker and with 2, one after the other, and their ratio; the page's animation-frame intervals
// while the 2 workers run; and the default schedule's time on 2 workers, extrapolated from the
// 3 measured rounds to its 10 (printed with "extrapolated": true), or measured whole with --full.
// Prints JSON lines for bench/report.mjs with target "wasm-chromium"; the whole run's line also
// gives its best design's max return, to compare schedules. `--full-only` skips the 1- and
// 2-worker short runs; `--tree DIR` serves another checkout's page and package (its www/ and
// pkg/), e.g. main's, to measure before and after with the same script.
//   node bench/chromium_codesign.mjs [--full | --full-only] [--tree DIR]
//   (after scripts/build-pkg.sh and scripts/setup.sh browser)
import { launchChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/serve.mjs';
import { frameStats, recordFrames } from '../tests/e2e/frames.mjs';

const SHORT = { 'initial-designs': 2, designs: 4 };
const DEFAULT_DESIGNS = 5 + 15; // CodesignConfig::default(): 5 initial, then 15
const BATCH = 2;

const treeAt = process.argv.indexOf('--tree');
const server = await startServer(0, treeAt > 0 ? { root: process.argv[treeAt + 1] } : {});
const base = `http://127.0.0.1:${server.address().port}`;
const browser = await launchChromium();

// Runs one schedule to the end on a fresh element; returns the run's own wall time (the
// coordinator's clock from Train to done), its designs and the page's frame intervals.
async function run(attributes) {
  const page = await browser.newPage({ viewport: { width: 1150, height: 1000 } });
  const failures = [];
  page.on('pageerror', (e) => failures.push(e.message));
  await page.goto(`${base}/www/embed-codesign.html`);
  await page.evaluate((attrs) => {
    document.querySelector('snake-lab')?.remove();
    const lab = document.createElement('snake-lab');
    for (const [k, v] of Object.entries({ task: 'codesign', ...attrs })) lab.setAttribute(k, String(v));
    document.body.append(lab);
  }, attributes);
  await page.waitForFunction(() => document.querySelector('snake-lab').view?.info);
  await recordFrames(page);
  await page.evaluate(() => document.querySelector('snake-lab').play());
  await page.waitForFunction(() => {
    const lab = document.querySelector('snake-lab');
    return lab.view.frame?.state === 'done' || !lab.shadowRoot.querySelector('.error').hidden;
  }, null, { timeout: 60 * 60 * 1000, polling: 1000 });
  const frames = await frameStats(page);
  const out = await page.evaluate(() => {
    const lab = document.querySelector('snake-lab');
    return {
      error: lab.shadowRoot.querySelector('.error').hidden ? null : lab.shadowRoot.querySelector('.error').textContent,
      ms: lab.view.frame.session.ms,
      trainMs: lab.view.frame.session.trainMs,
      designs: lab.view.designs.length,
      bestMaxReturn: Math.max(...lab.view.designs.map((d) => d.max_return)),
    };
  });
  await page.close();
  if (out.error || failures.length) throw new Error(out.error ?? failures.join('; '));
  return { ...out, frames };
}

const line = (bench, value, extra = {}) => console.log(JSON.stringify({ bench, target: 'wasm-chromium', value: Number(value.toFixed(2)), ...extra }));

// The 1- and 2-worker short runs: designs per hour, speed-up, frame intervals, and the default
// schedule's time extrapolated from them (printed unless --full runs it whole).
async function shortRuns() {
  const perHour = [];
  let frames;
  let twoWorkerMs;
  for (const workers of [1, 2]) {
    const r = await run({ ...SHORT, workers });
    perHour.push((r.designs / r.ms) * 3600e3);
    // population_seconds: the population's training between rounds, while the pool idles.
    line(`codesign designs/hour default schedule, ${workers} thread(s)`, perHour.at(-1), {
      workers, designs: r.designs, seconds: Number((r.ms / 1000).toFixed(1)), population_seconds: Number((r.trainMs / 1000).toFixed(1)),
    });
    if (workers === 2) {
      frames = r.frames;
      twoWorkerMs = r.ms;
    }
  }
  line('codesign speed-up 2 threads / 1 thread', perHour[1] / perHour[0]);
  line('codesign page frame interval ms, median, 2 workers running (lower is better)', frames.median);
  line('codesign page frame interval ms, p95, 2 workers running (lower is better)', frames.p95);
  return twoWorkerMs;
}

try {
  const fullOnly = process.argv.includes('--full-only');
  const twoWorkerMs = fullOnly ? null : await shortRuns();
  if (fullOnly || process.argv.includes('--full')) {
    const r = await run({ workers: 2 });
    line('codesign browser default schedule minutes, 2 workers (lower is better)', r.ms / 60e3, {
      designs: r.designs, extrapolated: false, best_max_return: r.bestMaxReturn,
    });
  } else {
    const rounds = (SHORT['initial-designs'] + SHORT.designs) / BATCH;
    const minutes = ((twoWorkerMs / rounds) * (DEFAULT_DESIGNS / BATCH)) / 60e3;
    line('codesign browser default schedule minutes, 2 workers (lower is better)', minutes, { designs: DEFAULT_DESIGNS, extrapolated: true, from_rounds: rounds });
  }
} finally {
  await browser.close();
  server.close();
}
