// Time to a stable forward gait in Debian's headless Chromium, as a user gets it: the crawler lab
// (browser preset, forward reward) trains at "as fast as it goes" in the page's own worker, and
// the page's Fig. 4 trace (the greedy policy's first 100 steps from the start pose, refreshed
// after finished episodes, at most every 1.5 s) is polled. "Stable" = three refreshes in a row
// travelling at least GAIT_METRES. Prints JSON lines for bench/report.mjs (target
// "wasm-chromium") and a summary line with the seeds' runs.
// node bench/chromium_crawler.mjs [seeds=0,1] [budget=30000] [preset=browser]   (after scripts/build-pkg.sh;
// `preset` is one of the crawler page's learner menu entries: browser, crossq, paper). examples/crawler_gait.rs counts the
// same gait natively (steps, checked every third episode).
import { existsSync } from 'node:fs';
import { CHROMIUM_PATH, launchChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/serve.mjs';

if (!existsSync(CHROMIUM_PATH)) {
  // scripts/setup.sh browser installs it; scripts/bench.sh runs every bench/*.mjs.
  console.error(`skipped: no Chromium at ${CHROMIUM_PATH}`);
  process.exit(0);
}

const GAIT_METRES = 15;
const seeds = (process.argv[2] ?? '0,1').split(',').map(Number);
const budget = Number(process.argv[3] ?? 30000);
const preset = process.argv[4] ?? 'browser';
const median = (v) => [...v].sort((a, b) => a - b)[v.length >> 1];

const server = await startServer(0);
const base = `http://127.0.0.1:${server.address().port}`;
const browser = await launchChromium();
const runs = [];
try {
  for (const seed of seeds) {
    const page = await browser.newPage();
    await page.goto(`${base}/www/embed-example.html`);
    const run = await page.evaluate(async ([seed, budget, gait, preset]) => {
      document.body.insertAdjacentHTML('beforeend', `<snake-lab task="crawler" seed="${seed}" preset="${preset}" reward="forward" budget="${budget}" speed="max"></snake-lab>`);
      const lab = document.querySelector('snake-lab[task=crawler]');
      // A lab starts its worker when it stays on screen (lazy start); scrolling to it is not
      // enough while the labs above it still grow, so start it as Train would, once its view
      // has loaded.
      while (!lab.view) await new Promise((r) => setTimeout(r, 20));
      await lab.start();
      while (!lab.view?.frame) await new Promise((r) => setTimeout(r, 50));
      const t0 = performance.now();
      lab.shadowRoot.querySelector('button[data-act=train]').click();
      let streak = 0;
      let last = null;
      let found = null;
      const traces = [];
      while (!found && lab.view.frame.totalSteps < budget) {
        await new Promise((r) => setTimeout(r, 100));
        const t = lab.view.trace;
        if (t && t !== last) {
          last = t;
          traces.push([lab.view.frame.totalSteps, Number(t.distance.toFixed(2))]);
          streak = t.distance >= gait ? streak + 1 : 0;
          if (streak === 3) found = { s: (performance.now() - t0) / 1000, steps: lab.view.frame.totalSteps, distance: t.distance };
        }
      }
      lab.pause();
      return { seed, preset: lab.view.config().learner, found, frames: lab.frameStats(), traces: traces.slice(-5) };
    }, [seed, budget, GAIT_METRES, preset]);
    runs.push(run);
    console.error(JSON.stringify(run));
    await page.close();
  }
} finally {
  await browser.close();
  server.close();
}
const times = runs.map((r) => r.found?.s ?? Infinity);
console.log(JSON.stringify({ bench: `crawler s to a stable forward gait (≥ ${GAIT_METRES} m / 100 greedy steps)`, target: 'wasm-chromium', value: Number(median(times).toFixed(1)) }));
console.log(JSON.stringify({ bench: 'crawler steps to a stable forward gait', target: 'wasm-chromium', value: median(runs.map((r) => r.found?.steps ?? Infinity)) }));
