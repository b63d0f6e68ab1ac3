// How labs start: no worker before its lab is on screen or used, and a browser without what the
// labs need (made so here by overriding the page's feature checks before the element loads)
// sees what is missing and which browser versions have it, and no worker starts.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, waitUntil } from './browser.mjs';
import { animationFrames } from './frames.mjs';

// The labs on the index page whose box meets the viewport.
const labsOnScreen = (page) => page.evaluate(() => [...document.querySelectorAll('snake-lab')]
  .filter((lab) => { const r = lab.getBoundingClientRect(); return r.bottom > 0 && r.top < innerHeight; })
  .map((lab) => lab.getAttribute('task')));

const started = (page) => page.evaluate(() => [...document.querySelectorAll('snake-lab')]
  .filter((lab) => lab.worker).map((lab) => lab.getAttribute('task')));

test('the index page starts a worker only for the labs on screen, and one more for Train', async () => {
  const { page, problems } = await openPage('/');
  await page.waitForFunction(() => document.querySelector('snake-lab').view?.info);
  // Until every lab on screen has started its worker (the IntersectionObserver's doing), then
  // 90 of the page's own frames (1.5 s at 60 Hz) in which an eager lab off screen would start.
  const onScreen = await waitUntil('the labs on screen start', async () => {
    const [on, now] = [await labsOnScreen(page), await started(page)];
    return on.length >= 1 && on.every((t) => now.includes(t)) ? on : null;
  });
  await animationFrames(page, 90);
  assert.ok(onScreen.length < 5, `labs on screen: ${onScreen}`);
  // Every lab on screen started, and not all five: a lab the page showed for 200 ms while it was
  // still laying out (a loaded machine draws it slowly) may have started too.
  const early = await started(page);
  assert.ok(onScreen.every((t) => early.includes(t)), `on screen ${onScreen}, started ${early}`);
  assert.ok(early.length < 5 && !early.includes('snake-game'), `started at load: ${early}`);
  assert.equal(page.workers().length, early.length);

  // Train on a lab below the fold (pressed from script, so the page does not scroll) starts its
  // worker, builds its lab and trains.
  const SNAKE = 'snake-lab[task=snake-game]';
  assert.ok(!onScreen.includes('snake-game'));
  await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('[data-act=train]').click(), SNAKE);
  await waitUntil('the snake-game lab trains', () => page.evaluate((sel) => document.querySelector(sel).stepsDone > 0, SNAKE));
  assert.deepEqual(await started(page), [...early, 'snake-game']);

  // Scrolling the crawler on screen starts it.
  await page.locator('snake-lab[task=crawler]').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => document.querySelector('snake-lab[task=crawler]').view?.info);
  assert.ok((await started(page)).includes('crawler'));
  assert.deepEqual(problems, []);
});

test('start() on a lab below the fold, once its view has loaded, builds it without scrolling', async () => {
  const { page, problems } = await openPage('/www/embed-example.html');
  const result = await page.evaluate(async () => {
    const spacer = document.createElement('div');
    spacer.style.height = '3000px';
    document.body.append(spacer);
    document.body.insertAdjacentHTML('beforeend', '<snake-lab id="late" task="maze" seed="2"></snake-lab>');
    const lab = document.getElementById('late');
    while (!lab.view) await new Promise((r) => setTimeout(r, 20));
    const built = await lab.start();
    return { built, worker: Boolean(lab.worker), frame: Boolean(lab.view?.info), top: lab.getBoundingClientRect().top };
  });
  assert.ok(result.top > 1000, `the lab is below the fold (top ${result.top})`);
  assert.deepEqual([result.built, result.worker, result.frame], [true, true, true]);
  assert.deepEqual(problems, []);
});

// Opens the embed example with `override` run in the page before any of its scripts.
async function withoutFeature(override) {
  const opened = await openPage('/www/embed-example.html', { initScript: [override] });
  await opened.page.waitForFunction(() => !document.querySelector('snake-lab').shadowRoot?.querySelector('.error')?.hidden);
  const lab = await opened.page.evaluate(() => {
    const el = document.querySelector('snake-lab');
    const root = el.shadowRoot;
    return {
      message: root.querySelector('.error').textContent,
      title: root.querySelector('.title').textContent,
      worker: Boolean(el.worker),
      trainDisabled: root.querySelector('[data-act=train]').disabled,
    };
  });
  // Thirty of the page's own frames (half a second at 60 Hz) in which no worker may start.
  await animationFrames(opened.page, 30);
  assert.equal(opened.page.workers().length, 0, 'a worker started');
  assert.equal(lab.worker, false);
  assert.equal(lab.trainDisabled, true);
  assert.notEqual(lab.title, '', 'the lab is still named');
  assert.deepEqual(opened.problems, []);
  return { ...opened, message: lab.message };
}

test('a browser without wasm SIMD is told so, with the versions that have it', async () => {
  const { page, message } = await withoutFeature(() => { WebAssembly.validate = () => false; });
  assert.match(message, /This browser cannot run the lab: it lacks\n• WebAssembly SIMD \(Chrome 91, Edge 91, Firefox 89, Safari 16\.4 and later\)/);
  assert.doesNotMatch(message, /module Web Workers/);
  await page.locator('snake-lab').screenshot({ path: 'test-results/unsupported-simd.png' });
});

test('a browser without module workers is told so, with the versions that have it', async () => {
  // A Worker that, like an old browser's, never looks at the `type` option.
  const { message } = await withoutFeature(() => {
    const Classic = window.Worker;
    window.Worker = function Worker(url) { return new Classic(url); };
  });
  assert.match(message, /it lacks\n• module Web Workers \(Chrome 80, Edge 80, Firefox 114, Safari 15 and later\)/);
  assert.doesNotMatch(message, /SIMD/);
});

test('a browser lacking both is told both', async () => {
  const { message } = await withoutFeature(() => {
    WebAssembly.validate = () => false;
    window.Worker = undefined;
  });
  assert.match(message, /• WebAssembly SIMD .*\n• module Web Workers /);
});
