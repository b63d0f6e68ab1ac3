// The npm package's element, from the files `npm pack` publishes, on a page of another origin:
// the package is packed and unpacked into a folder served with `access-control-allow-origin: *`
// on one port (a CDN), and the pages are served on another port. Module workers cannot start
// from another origin, so the element starts them from blob: bootstraps; in Chromium the lab
// trains (its step counter goes up) with no console error, both
// - from `<script type="module" src="http://<cdn>/element.js">`, a maze lab and a co-design lab
//   (whose coordinator worker starts its own job worker, cross-origin too), and
// - from an app that esbuild bundled with `import { SnakeLab } from 'snakelab/element'`
//   (resolved through the package's exports map), with `SnakeLab.assets` set to the CDN's www/.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build } from 'esbuild';
import { startServer } from '../../scripts/serve.mjs';
import { openPage, waitUntil } from './browser.mjs';

const pkg = fileURLToPath(new URL('../../pkg/', import.meta.url));
let dir;
let cdn;
let pages;
let cdnBase;
let pagesBase;

before(async () => {
  dir = mkdtempSync(join(tmpdir(), 'snakelab-cross-origin-'));
  // What npm would publish: the tarball, unpacked (into package/) as a CDN serves it.
  const [{ filename }] = JSON.parse(execFileSync('npm', ['pack', '--json', '--pack-destination', dir], { cwd: pkg, encoding: 'utf8' }));
  execFileSync('tar', ['-xzf', join(dir, filename), '-C', dir]);
  cdn = await startServer(0, { root: join(dir, 'package'), headers: { 'access-control-allow-origin': '*' } });
  cdnBase = `http://127.0.0.1:${cdn.address().port}/`;

  const site = join(dir, 'pages');
  mkdirSync(join(site, 'node_modules'), { recursive: true });
  execFileSync('cp', ['-r', join(dir, 'package'), join(site, 'node_modules', 'snakelab')]);
  writeFileSync(join(site, 'script.html'), `<!doctype html><meta charset="utf-8"><link rel="icon" href="data:,">
<script type="module" src="${cdnBase}element.js"></script>
<snake-lab task="maze" seed="1" speed="max"></snake-lab>
<snake-lab task="codesign" seed="0" workers="1" initial-designs="1" designs="1" batch="1" episodes="2" episode-steps="40"></snake-lab>
`);
  writeFileSync(join(site, 'app.js'), `import { SnakeLab } from 'snakelab/element';
SnakeLab.assets = ${JSON.stringify(`${cdnBase}www/`)};
document.body.insertAdjacentHTML('beforeend', '<snake-lab task="maze" seed="1" speed="max"></snake-lab>');
`);
  await build({
    entryPoints: [join(site, 'app.js')], bundle: true, format: 'esm', platform: 'browser',
    outfile: join(site, 'bundle.js'), absWorkingDir: site, logLevel: 'silent',
  });
  writeFileSync(join(site, 'bundled.html'), `<!doctype html><meta charset="utf-8"><link rel="icon" href="data:,">
<body><script type="module" src="./bundle.js"></script></body>
`);
  pages = await startServer(0, { root: site });
  pagesBase = `http://127.0.0.1:${pages.address().port}/`;
});

after(() => {
  cdn?.close();
  pages?.close();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

const labsOf = (page) => page.evaluate(() => [...document.querySelectorAll('snake-lab')].map((lab) => ({
  ready: Boolean(lab.view?.info),
  steps: lab.stepsDone,
  error: lab.shadowRoot.querySelector('.error').hidden ? null : lab.shadowRoot.querySelector('.error').textContent,
})));

async function trainsFromTheCdn(path, count) {
  assert.notEqual(new URL(cdnBase).origin, new URL(pagesBase).origin);
  const { page, problems } = await openPage(pagesBase + path);
  try {
    await waitUntil(`${count} labs on ${path} are ready`, async () => {
      const labs = await labsOf(page);
      const failed = labs.find((l) => l.error);
      if (failed) throw new Error(`a lab failed: ${failed.error}`);
      return labs.length === count && labs.every((l) => l.ready);
    }, { timeout: 60000 });
    await page.evaluate(() => {
      for (const lab of document.querySelectorAll('snake-lab')) lab.shadowRoot.querySelector('[data-act=train]').click();
    });
    const labs = await waitUntil(`every lab on ${path} trains`, async () => {
      const now = await labsOf(page);
      return now.every((l) => l.steps > 0) ? now : null;
    }, { timeout: 90000 });
    console.log(`${path}: ${JSON.stringify(labs)}`);
    await page.screenshot({ path: `test-results/cross-origin-${path.replace('.html', '')}.png`, fullPage: true });
    assert.deepEqual(problems, []);
    // The element's stylesheet came from the CDN too: Train has style.css's `button.primary` blue.
    const trainColour = await page.evaluate(() => getComputedStyle(document.querySelector('snake-lab').shadowRoot.querySelector('[data-act=train]')).backgroundColor);
    assert.equal(trainColour, 'rgb(47, 111, 223)', 'the Train button is not styled: style.css did not load');
  } finally {
    await page.close();
  }
}

test('the element from another origin by <script type="module">: a maze lab and a co-design lab train', async () => {
  await trainsFromTheCdn('script.html', 2);
});

test('an app bundled with `import "snakelab/element"`, its files on another origin: the lab trains', async () => {
  await trainsFromTheCdn('bundled.html', 1);
});
