// The static site works as a course would host it: scripts/build-site.sh builds site/ and
// site.zip; the zip is unpacked under a sub-path (/sub/site/) of a folder that Python's plain
// `http.server` serves (not our dev server: its own MIME types, no special headers), and in
// Chromium every page of it, the index and each embed page, loads with no console error and
// every lab on it trains: its step counter goes up after Train.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawn } from 'node:child_process';
import { mkdtempSync, readdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { openPage, waitUntil } from './browser.mjs';

const repo = fileURLToPath(new URL('../../', import.meta.url));
const EMBEDS = readdirSync(join(repo, 'www')).filter((f) => /^embed-.*\.html$/.test(f));
let dir;
let python;
let site;

before(async () => {
  execFileSync(join(repo, 'scripts/build-site.sh'), { cwd: repo, stdio: 'inherit' });
  dir = mkdtempSync(join(tmpdir(), 'snakelab-site-'));
  execFileSync('python3', ['-m', 'zipfile', '-e', join(repo, 'site.zip'), join(dir, 'sub')]);
  // Its request log (stderr) is kept quiet unless it fails to start.
  python = spawn('python3', ['-u', '-m', 'http.server', '0', '--bind', '127.0.0.1', '--directory', dir], { stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  python.stderr.on('data', (chunk) => { log = (log + chunk).slice(-2000); });
  const port = await new Promise((resolve, reject) => {
    python.once('exit', (code) => reject(new Error(`http.server exited with ${code}: ${log}`)));
    python.stdout.on('data', (chunk) => {
      const m = /port (\d+)/.exec(String(chunk));
      if (m) resolve(Number(m[1]));
    });
  });
  site = `http://127.0.0.1:${port}/sub/site/`;
});

after(() => {
  python?.kill();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

// Steps each lab on the page has run (null for a lab not ready yet).
const stepsOf = (page) => page.evaluate(() => [...document.querySelectorAll('snake-lab')].map((lab) => (lab.view?.info ? lab.stepsDone : null)));

async function trainsEveryLab(path) {
  const { page, problems } = await openPage(site + path);
  try {
    const labs = await page.locator('snake-lab').count();
    assert.ok(labs > 0, `${path} has no lab`);
    // A lab below the fold starts when seen; start them all.
    await page.waitForFunction(() => [...document.querySelectorAll('snake-lab')].every((l) => l.view));
    await page.evaluate(() => { for (const l of document.querySelectorAll('snake-lab')) l.start(); });
    await waitUntil(`every lab on ${path} is ready`, async () => (await stepsOf(page)).every((s) => s !== null), { timeout: 60000 });
    const before = await stepsOf(page);
    // A lab with autoplay is already training; Train on the others (the co-design lab's
    // Train starts its job workers).
    await page.evaluate(() => {
      for (const lab of document.querySelectorAll('snake-lab')) if (!lab.running) lab.shadowRoot.querySelector('[data-act=train]').click();
    });
    const after = await waitUntil(`every lab on ${path} trains`, async () => {
      const now = await stepsOf(page);
      return now.every((s, i) => s > before[i]) ? now : null;
    }, { timeout: 90000 });
    console.log(`${site}${path}: ${labs} labs, steps ${JSON.stringify(before)} -> ${JSON.stringify(after)}`);
    await page.screenshot({ path: `test-results/site-${path.replace(/\W+/g, '-') || 'index'}.png`, fullPage: true });
    assert.deepEqual(problems, [], `${site}${path} reported problems`);
  } finally {
    await page.close();
  }
}

test('the site from a sub-path of a plain static server: the index page trains every lab', async () => {
  await trainsEveryLab('');
});

for (const embed of EMBEDS) {
  test(`the site from a sub-path of a plain static server: www/${embed} trains`, async () => {
    await trainsEveryLab(`www/${embed}`);
  });
}
