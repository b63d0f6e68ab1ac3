// Browser figures, in Debian's headless Chromium on the page's own wasm package: the time until
// the tabular snake agent's greedy mean length reaches 20 on 10×10 (the snake_game.mjs workload,
// evaluations included), and the maze Q-learning rate, both in a module Web Worker as the page
// trains. Prints JSON lines for bench/report.mjs with target "wasm-chromium".
// node bench/chromium.mjs   (after scripts/build-pkg.sh and scripts/setup.sh browser)
import { launchChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/serve.mjs';

const workerSource = `
import init, { SnakeGameLab, MazeLab } from 'BASE/pkg/snakelab.js';
await init();
const median = (v) => v.sort((a, b) => a - b)[v.length >> 1];
const warmEnd = performance.now() + 3000;
while (performance.now() < warmEnd) { const l = new MazeLab({ seed: 0 }); l.advance(20000, false); l.free(); }
const ms = [];
for (let seed = 0; seed < 5; seed++) {
  const l = new SnakeGameLab({ map: { board: { rows: 10, cols: 10 } }, racers: ['tabular-q'], seed, eval_every: 100, eval_games: 100 });
  const t0 = performance.now();
  const reached = () => { const r = l.evaluationsSince(0); for (let i = 0; i < r.length; i += 7) if (r[i + 2] >= 20) return true; return false; };
  while (!reached() && l.episodes() < 20000) l.train(10000);
  ms.push(performance.now() - t0);
  l.free();
}
const rates = [];
for (let round = 0; round < 10; round++) for (const seed of [0, 1, 2]) {
  const l = new MazeLab({ env: { encoding: 'position', moves: 'absolute' }, learning: { learning_rate: 0.1, discount: 0.9, epsilon: { start: 0.1, decay: 1, min: 0 } }, max_steps: 10000, seed });
  const t0 = performance.now(); let updates = 0;
  while (l.pose()[7] < 1000) updates += l.advance(2000, false).steps;
  rates.push(updates / ((performance.now() - t0) / 1000));
  l.free();
}
postMessage([
  { bench: 'snake tabular-q ms to mean length 20 (10x10)', target: 'wasm-chromium', value: Number(median(ms).toFixed(2)) },
  { bench: 'maze q-learning updates/s', target: 'wasm-chromium', value: Math.round(median(rates)) },
]);
`;

const server = await startServer(0);
const base = `http://127.0.0.1:${server.address().port}`;
const browser = await launchChromium();
try {
  const page = await browser.newPage();
  await page.goto(`${base}/www/embed-example.html`);
  const lines = await page.evaluate(async (source) => {
    const url = URL.createObjectURL(new Blob([source], { type: 'text/javascript' }));
    const worker = new Worker(url, { type: 'module' });
    return new Promise((ok, fail) => { worker.onmessage = (e) => ok(e.data); worker.onerror = (e) => fail(new Error(e.message)); });
  }, workerSource.replace('BASE', base)); // a blob module resolves only absolute URLs
  for (const line of lines) console.log(JSON.stringify(line));
} finally {
  await browser.close();
  server.close();
}
