// The static site works as a course would host it: scripts/build-site.sh builds site/ and
// site.zip; the zip is unpacked under a sub-path (/sub/site/) of a folder that Python's plain
// `http.server` serves (not our dev server: its own MIME types, no special headers), and in
// Chromium every page of it, the index and each embed page, loads with no console error and
// every lab on it trains: its step counter goes up after Train. Every relative link in it (the
// API references under docs/ too) names a file and an anchor that are there.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawn } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { openPage, waitUntil } from './browser.mjs';
import { checkLinks } from '../../scripts/check-links.mjs';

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

test('every relative href and src in the site, the API references included, resolves', () => {
  const { broken, pages, links } = checkLinks(join(dir, 'sub', 'site'));
  console.log(`site.zip: ${links} relative links in ${pages} pages checked`);
  assert.deepEqual(broken.map(({ page, url, problem }) => `${page}: ${url}: ${problem}`), []);
  // The references are there (not just links that happen to resolve): a few pages each must hold.
  assert.ok(pages > 500, `only ${pages} pages: a reference is missing`);
});

test('the index page links the three API references, which document what the issue asks', () => {
  const root = join(dir, 'sub', 'site');
  const read = (path) => readFileSync(join(root, path), 'utf8');
  const index = read('index.html');
  for (const href of ['docs/js/index.html', 'docs/rust/snakelab/index.html', 'docs/python/snakelab.html']) {
    assert.ok(index.includes(`href="${href}"`), `index.html does not link ${href}`);
  }
  // JS: every class, a config's field with its default, every event with its detail's shape.
  const declarations = readFileSync(join(repo, 'pkg/snakelab.d.ts'), 'utf8');
  for (const [, name] of declarations.matchAll(/^export class (\w+)/gm)) {
    assert.ok(existsSync(join(root, `docs/js/classes/snakelab.${name}.html`)), `no TypeDoc page for class ${name}`);
  }
  assert.match(read('docs/js/types/snakelab.MazeLabConfig.html'), /max_steps[\s\S]*Default[\s\S]*1000/);
  const events = read('docs/js/types/element.SnakeLabEventMap.html');
  for (const name of ['ready', 'episode', 'trial', 'goal', 'budgetdone', 'design', 'error']) assert.match(events, new RegExp(`id="${name}"`));
  assert.match(read('docs/js/types/element.GoalDetail.html'), /episode[\s\S]*steps/);
  // Rust and Python.
  assert.match(read('docs/rust/snakelab/index.html'), /struct\.MazeLab\.html|MazeLab/);
  const python = read('docs/python/snakelab.html');
  for (const name of ['Learner', 'Experiment', 'SnakelabEnv', 'ConfigError']) assert.match(python, new RegExp(`id="${name}"`));
});
