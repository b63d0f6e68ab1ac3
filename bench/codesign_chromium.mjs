// The co-design run in Debian's headless Chromium as the page would run it: the coordinator
// (CodesignRun) on the page's thread, each job (DesignJob) in one of WORKERS module workers with
// its own wasm instance, results submitted as they arrive. Prints the wall time of the schedule
// and designs/hour as JSON lines for bench/report.mjs (target "wasm-chromium").
// node bench/codesign_chromium.mjs [WORKERS=2] [DESIGNS after the 5 initial ones=15] [EPISODES=60]
//   (after scripts/build-pkg.sh and scripts/setup.sh browser)
import { chromium } from 'playwright-core';
import { startServer } from '../scripts/serve.mjs';

const workers = Number(process.argv[2] ?? 2);
const designs = Number(process.argv[3] ?? 15);
const episodes = Number(process.argv[4] ?? 60);

const workerSource = `
import init, { DesignJob } from 'BASE/pkg/snakelab.js';
await init();
onmessage = (e) => {
  const job = new DesignJob(e.data);
  while (!job.advance(2000).done);
  const result = job.result();
  job.free();
  postMessage(result, [result.transitions.buffer]);
};
postMessage('ready');
`;

async function inPage(base, source, workers, designs, episodes) {
  const { default: init, CodesignRun } = await import(`${base}/pkg/snakelab.js`);
  await init();
  const url = URL.createObjectURL(new Blob([source], { type: 'text/javascript' }));
  const pool = await Promise.all(Array.from({ length: workers }, () => new Promise((ok, fail) => {
    const w = new Worker(url, { type: 'module' });
    w.onmessage = () => ok(w);
    w.onerror = (e) => fail(new Error(e.message));
  })));
  const run = new CodesignRun({ designs, episodes });
  const t0 = performance.now();
  const runJob = (w, spec) => new Promise((ok) => { w.onmessage = (e) => ok(e.data); w.postMessage(spec); });
  for (;;) {
    const queue = run.nextJobs();
    if (queue.length === 0) break;
    await Promise.all(pool.map(async (w) => {
      while (queue.length) run.submit(await runJob(w, queue.shift()));
    }));
  }
  const seconds = (performance.now() - t0) / 1000;
  return { seconds, done: run.designs().length, best: Math.max(...run.designs().map((d) => d.max_return)) };
}

const server = await startServer(0);
const base = `http://127.0.0.1:${server.address().port}`;
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run'],
});
try {
  const page = await browser.newPage();
  await page.goto(`${base}/www/embed-example.html`);
  const r = await page.evaluate(`(${inPage.toString()})(${JSON.stringify(base)}, ${JSON.stringify(workerSource.replace('BASE', base))}, ${workers}, ${designs}, ${episodes})`);
  const line = (bench, value, extra = {}) => console.log(JSON.stringify({ bench, target: 'wasm-chromium', value: Number(value.toFixed(2)), ...extra }));
  line(`codesign schedule 5+${designs} x ${episodes} episodes minutes, ${workers} worker(s) (lower is better)`, r.seconds / 60, { designs: r.done, best_max_return: r.best });
  if (episodes === 60) line(`codesign designs/hour default schedule, ${workers} thread(s)`, (r.done / r.seconds) * 3600);
} finally {
  await browser.close();
  server.close();
}
