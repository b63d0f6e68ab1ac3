// Canvases follow the theme (theme.js): with `prefers-color-scheme: dark` every task's robot
// canvases draw on a dark background (the most common pixel of each is dark), while in light
// they keep their light colours; a page's own `--snakelab-canvas-bg` restyles them in light too.
// Screenshots of the index in dark at desktop and phone sizes go to test-results/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage } from './browser.mjs';
import { animationFrames } from './frames.mjs';
import { EMBEDS } from './pages.mjs';


// Every robot canvas of the page's first lab of `task` (charts left out) that has been drawn on:
// the luminance (0 black, 1 white) of its most common pixel, transparent ones seen over the
// lab's background.
const backgrounds = (page, task) => page.evaluate((task) => {
  const lab = document.querySelector(`snake-lab[task=${task}]`);
  const labBg = getComputedStyle(lab.shadowRoot.querySelector('.lab')).backgroundColor.match(/\d+/g).map(Number);
  const out = [];
  for (const canvas of lab.shadowRoot.querySelectorAll('canvas')) {
    if (canvas.closest('.uplot') || canvas.width === 0 || canvas.height === 0) continue;
    const { data } = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
    // The maze's walls may outnumber its floor: there, only the floor cells' corners count.
    const maze = canvas.classList.contains('maze') && lab.view.info?.maze;
    const cell = lab.view.cell;
    const counted = (i) => {
      if (!maze) return true;
      const [x, y] = [(i / 4) % canvas.width, Math.floor(i / 4 / canvas.width)];
      const [r, c] = [Math.floor(y / cell), Math.floor(x / cell)];
      return x % cell === 1 && y % cell === 1 && maze.grid[r]?.[c] === 0;
    };
    const counts = new Map();
    for (let i = 0; i < data.length; i += 4) {
      if (!counted(i)) continue;
      const rgb = data[i + 3] === 0 ? labBg.slice(0, 3) : [data[i], data[i + 1], data[i + 2]];
      const key = rgb.join(',');
      counts.set(key, (counts.get(key) ?? 0) + 1);
    }
    const [mode, n] = [...counts].sort((a, b) => b[1] - a[1])[0];
    const [r, g, b] = mode.split(',').map(Number);
    out.push({ label: canvas.dataset.label ?? canvas.className, luminance: (0.2126 * r + 0.7152 * g + 0.0722 * b) / 255, pixels: n });
  }
  return out;
}, task);

async function drawn(page, task) {
  await page.evaluate((task) => document.querySelector(`snake-lab[task=${task}]`).start(), task);
  await page.waitForFunction((task) => document.querySelector(`snake-lab[task=${task}]`)?.view?.frame, task, { timeout: 90000 });
  // The first frame is drawn in onFrame or at the next animation frame; ten of the page's own
  // frames leave the views (and a style the test added) time for more draws.
  await animationFrames(page, 10);
}

for (const [task, path] of Object.entries(EMBEDS)) {
  test(`the ${task} canvases are dark in the dark scheme and light in the light one`, { timeout: 240000 }, async () => {
    for (const colorScheme of ['dark', 'light']) {
      const { page, problems } = await openPage(path, { colorScheme });
      await drawn(page, task);
      const seen = await backgrounds(page, task);
      console.log(`THEME ${task} ${colorScheme}: ${seen.map((c) => `${c.label} ${c.luminance.toFixed(2)}`).join('; ')}`);
      assert.ok(seen.length > 0, `${task}: no canvas drawn`);
      for (const c of seen) {
        if (colorScheme === 'dark') assert.ok(c.luminance < 0.3, `${task} ${c.label}: background luminance ${c.luminance.toFixed(2)} in dark`);
        else assert.ok(c.luminance > 0.7, `${task} ${c.label}: background luminance ${c.luminance.toFixed(2)} in light`);
      }
      assert.deepEqual(problems, []);
      await page.close();
    }
  });
}

test('a page\'s --snakelab-canvas-bg restyles the canvases in the light scheme', { timeout: 120000 }, async () => {
  const { page, problems } = await openPage(EMBEDS['snake-game'], { colorScheme: 'light' });
  await page.addStyleTag({ content: 'snake-lab { --snakelab-canvas-bg: #102030; }' });
  await drawn(page, 'snake-game');
  const seen = await backgrounds(page, 'snake-game');
  assert.ok(seen.length > 0 && seen.every((c) => c.luminance < 0.2), JSON.stringify(seen));
  assert.deepEqual(problems, []);
  await page.close();
});

test('screenshots of the index in dark, desktop and phone', { timeout: 240000 }, async () => {
  for (const [name, options] of [['desktop', {}], ['phone', { viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true }]]) {
    const { page, problems } = await openPage('/', { colorScheme: 'dark', ...options });
    await page.waitForFunction(() => [...document.querySelectorAll('snake-lab')].every((l) => l.view));
    await page.evaluate(() => { for (const l of document.querySelectorAll('snake-lab')) l.start(); });
    await page.waitForFunction(() => [...document.querySelectorAll('snake-lab')].every((l) => l.view?.frame), null, { timeout: 120000 });
    // Every lab has drawn its first frame; a few animation frames more let the charts and
    // canvases paint it before the screenshot (no sleep: the page's own frames).
    await animationFrames(page, 10);
    await page.screenshot({ path: `test-results/dark-${name}.png`, fullPage: true });
    console.log(`SCREENSHOT test-results/dark-${name}.png`);
    assert.deepEqual(problems, []);
    await page.close();
  }
});
