// Frame figures while training, per task, with everything on (share and export controls,
// canvases' text alternatives, autosave, CSV bookkeeping), in Debian's headless Chromium: each
// task's embed page trains at its page's speed while the page's animation-frame intervals are
// recorded for `--seconds` (8), and the main thread's work per worker reply (the element's
// onMessage: the view drawing the frame, the text alternatives, the events) is timed with
// performance.now(), with the long tasks (> 50 ms) the browser reports. One FRAMES line per
// task, with the machine's load average: on a shared machine the figures measure the
// neighbours too, so they are reported here and not gated on (tests/e2e/frames_per_task.test.mjs
// asserts what does not depend on the load). `index`: the index page (a lab of every task) with
// its maze lab training at 1k steps/s. A 60 Hz page on a quiet machine: median interval 16.7 ms,
// reply work a few ms.
//   node bench/frames.mjs [--seconds 8] [task ... | index]   (after scripts/build-pkg.sh and scripts/setup.sh browser)
import { loadavg } from 'node:os';
import { launchChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/serve.mjs';
import { frameStats, recordFrames } from '../tests/e2e/frames.mjs';
import { EMBEDS } from '../tests/e2e/pages.mjs';

const secondsAt = process.argv.indexOf('--seconds');
const seconds = secondsAt > 0 ? Number(process.argv[secondsAt + 1]) : 8;
const named = process.argv.slice(2).filter((a, i, all) => a !== '--seconds' && all[i - 1] !== '--seconds');
// What runs on each page: its path, the lab that trains and the speed it trains at (the
// page's own when null).
const PAGES = {
  ...Object.fromEntries(Object.entries(EMBEDS).map(([task, path]) => [task, { path, task, speed: null }])),
  index: { path: '/', task: 'maze', speed: '1000' },
};
const runs = named.length ? named : Object.keys(PAGES);

// Times every call of the element's onMessage (a worker reply handled on the main thread), and
// counts the long tasks.
function timeReplies() {
  window.replyMs = [];
  window.longTasks = 0;
  new PerformanceObserver((list) => { window.longTasks += list.getEntries().length; }).observe({ type: 'longtask' });
  customElements.whenDefined('snake-lab').then(() => {
    const proto = customElements.get('snake-lab').prototype;
    const handle = proto.onMessage;
    proto.onMessage = function timed(data) {
      const start = performance.now();
      try {
        return handle.call(this, data);
      } finally {
        window.replyMs.push(performance.now() - start);
      }
    };
  });
}

const quantile = (values, q) => {
  const t = [...values].sort((a, b) => a - b);
  return t.length ? Number(t[Math.min(t.length - 1, Math.floor(q * t.length))].toFixed(2)) : null;
};

const server = await startServer(0);
const base = `http://127.0.0.1:${server.address().port}`;
const browser = await launchChromium();
try {
  for (const run of runs) {
    if (!PAGES[run]) throw new Error(`unknown page '${run}': one of ${Object.keys(PAGES).join(', ')}`);
    const { path, task, speed } = PAGES[run];
    const page = await browser.newPage({ viewport: { width: 1150, height: 1000 } });
    page.on('pageerror', (e) => console.error(`${run}: page error: ${e.message}`));
    await page.addInitScript(timeReplies);
    await page.goto(`${base}${path}`);
    const sel = `snake-lab[task=${task}]`;
    await page.evaluate((sel) => document.querySelector(sel).start(), sel);
    await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, sel, { timeout: 90000 });
    await page.evaluate(([sel, speed]) => {
      const lab = document.querySelector(sel);
      if (speed) lab.setSpeed(speed);
      lab.play();
    }, [sel, speed]);
    // Past start-up (wasm compiles, first episodes) before measuring.
    await page.waitForTimeout(2000);
    await page.evaluate(() => { window.replyMs = []; window.longTasks = 0; });
    await recordFrames(page);
    await page.waitForTimeout(seconds * 1000);
    const frames = await frameStats(page);
    const { replyMs, longTasks } = await page.evaluate(() => ({ replyMs: window.replyMs, longTasks: window.longTasks }));
    const load = loadavg().map((l) => l.toFixed(2)).join(' ');
    console.log(`FRAMES ${run} (${path}, training, load ${load}): intervals median ${frames.median} ms, p95 ${frames.p95} ms, max ${frames.max} ms over ${frames.frames} frames; main thread per reply median ${quantile(replyMs, 0.5)} ms, p95 ${quantile(replyMs, 0.95)} ms, max ${quantile(replyMs, 1)} ms over ${replyMs.length} replies; ${longTasks} long tasks`);
    await page.close();
  }
} finally {
  await browser.close();
  server.close();
}
