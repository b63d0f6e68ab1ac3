// Shared by the browser tests (not a test file itself): the repository served on a free port
// and Debian's headless Chromium for the file's tests, and pages that collect what a user
// would see go wrong (console errors, page errors, failed requests).
import { before, after } from 'node:test';
import { mkdirSync } from 'node:fs';
import { launchChromium } from '../../scripts/chromium.mjs';
import { startServer } from '../../scripts/serve.mjs';

let server;
let browser;
let base;

before(async () => {
  server = await startServer(0);
  base = `http://127.0.0.1:${server.address().port}`;
  browser = await launchChromium();
  mkdirSync('test-results', { recursive: true });
});

after(async () => {
  await browser?.close();
  server?.close();
});

// `path` is on the repository's server, or a whole URL (a page on another server).
// `initScript`: `[fn, arg]` run in the page before any of its own scripts (page.addInitScript).
export async function openPage(path, { initScript, ...options } = {}) {
  const { page, problems } = await blankPage(options);
  if (initScript) await page.addInitScript(...initScript);
  await page.goto(new URL(path, base).href);
  return { page, problems };
}

// A page that collects problems as openPage's does, before it goes anywhere (so a test can
// route a page of its own first); `url(path)` is the path's address on the test server.
export async function blankPage(options = {}) {
  const page = await browser.newPage({ viewport: { width: 1150, height: 1000 }, ...options });
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()}`));
  return { page, problems, url: (path) => new URL(path, base).href };
}

// The README's picture of one robot: its lab as a user sees it, into target/screenshots/<task>.png
// (ignored, so a test run leaves the tree clean); scripts/publish-screenshots.sh copies them to
// the committed docs/screenshots/.
export async function robotScreenshot(locator, task) {
  mkdirSync('target/screenshots', { recursive: true });
  await locator.screenshot({ path: `target/screenshots/${task}.png` });
}

// Polls `check` (an async function run in Node, e.g. one that asks the page something) until it
// returns a truthy value, which it returns; fails after `timeout` ms with `what` and the last
// value seen. For conditions `page.waitForFunction` cannot await, such as a worker's reply.
export async function waitUntil(what, check, { timeout = 20000, interval = 50 } = {}) {
  const end = Date.now() + timeout;
  let last;
  for (;;) {
    last = await check();
    if (last) return last;
    if (Date.now() > end) throw new Error(`timed out after ${timeout} ms waiting until ${what} (last: ${JSON.stringify(last)})`);
    await new Promise((resolve) => setTimeout(resolve, interval));
  }
}
