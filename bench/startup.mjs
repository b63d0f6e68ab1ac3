// Page start-up, in Debian's headless Chromium on localhost: for each built tree (a checkout with
// pkg/ and www/vendor/ built), the bytes the index page pulls from the server and the time from
// navigation to the first lab ready to train (its worker has answered `init`), and how many labs
// started a worker. Trees are measured in turn, round after round, in one run, so a busy machine
// weighs on all of them alike; every figure is the median over the rounds.
//   node bench/startup.mjs [--rounds N] [--settle MS] name=tree [name=tree ...]
//   e.g. node bench/startup.mjs before=/tmp/before after=.
// Bytes are counted on the server's sockets (headers included, no compression: a plain static
// server), up to the first lab's readiness and again once the page has settled (`--settle`, 5 s).
import { resolve } from 'node:path';
import { launchChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/serve.mjs';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const at = args.indexOf(`--${name}`);
  return at < 0 ? fallback : Number(args.splice(at, 2)[1]);
};
const rounds = option('rounds', 5);
const settleMs = option('settle', 5000);
const trees = args.map((arg) => {
  const [name, dir] = arg.includes('=') ? arg.split('=') : [arg, arg];
  return { name, root: resolve(dir) };
});
if (trees.length === 0 || !Number.isInteger(rounds) || rounds < 1) {
  console.error('usage: node bench/startup.mjs [--rounds N] [--settle MS] name=tree [name=tree ...]');
  process.exit(2);
}

// A server on `root` that counts the bytes written to every socket it has had.
async function countingServer(root) {
  const server = await startServer(0, { root });
  const sockets = new Set();
  server.on('connection', (socket) => sockets.add(socket));
  const sent = () => [...sockets].reduce((total, socket) => total + socket.bytesWritten, 0);
  return { server, sent, url: `http://127.0.0.1:${server.address().port}/` };
}

async function measure(browser, tree) {
  const context = await browser.newContext({ viewport: { width: 1150, height: 1000 } });
  const page = await context.newPage();
  const start = tree.sent();
  await page.goto(tree.url);
  // performance.now() counts from the navigation's start.
  const readyMs = await page.waitForFunction(() => {
    const lab = document.querySelector('snake-lab');
    return lab?.config !== undefined && performance.now();
  }, null, { polling: 10, timeout: 120000 }).then((handle) => handle.jsonValue());
  const bytesAtReady = tree.sent() - start;
  await page.waitForTimeout(settleMs);
  const bytesSettled = tree.sent() - start;
  const workers = await page.evaluate(() => [...document.querySelectorAll('snake-lab')].filter((lab) => lab.worker).length);
  await context.close();
  return { readyMs, bytesAtReady, bytesSettled, workers };
}

const median = (values) => [...values].sort((a, b) => a - b)[values.length >> 1];

const browser = await launchChromium();
const servers = await Promise.all(trees.map(async (tree) => ({ ...tree, ...(await countingServer(tree.root)), runs: [] })));
try {
  for (let round = 0; round < rounds; round++) {
    for (const tree of servers) tree.runs.push(await measure(browser, tree));
  }
  for (const { name, root, runs } of servers) {
    const pick = (key) => median(runs.map((run) => run[key]));
    console.log(JSON.stringify({
      bench: 'index page start-up', tree: name, root, rounds,
      ready_ms: Math.round(pick('readyMs')), bytes_at_ready: pick('bytesAtReady'), bytes_settled: pick('bytesSettled'),
      workers_started: pick('workers'), ready_ms_runs: runs.map((run) => Math.round(run.readyMs)),
    }));
  }
} finally {
  await browser.close();
  for (const { server } of servers) server.close();
}
