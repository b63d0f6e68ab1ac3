// The guided activities (www/tasks/activities.js) as a class meets them, in headless Chromium:
// every one opens from its link in a fresh page, builds its lab with its config and shows its
// card in the "Try this" panel, with no console error; a link followed inside the panel rebuilds
// the lab in place; `activity="…"` on the element opens one, and an unknown id is named. The
// teacher page lists every activity with its paper, link and embed code; axe-core finds no
// serious or critical violation there or on a lab with its panels open; and the pictures, at
// desktop width and 390 px (no sideways scrolling), go to docs/screenshots/teach.png and
// target/screenshots/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { mkdirSync } from 'node:fs';
import { blankPage, openPage, waitUntil } from './browser.mjs';
import { ACTIVITIES, LABS } from '../../www/tasks/activities.js';
import { activityLink } from '../../www/tasks/try-this.js';

const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');

// Whether every field `want` sets has that value in `have` (the lab's effective config).
function sets(have, want) {
  return Object.entries(want).every(([k, v]) => (v && typeof v === 'object' && !Array.isArray(v)
    ? sets(have?.[k], v) : JSON.stringify(have?.[k]) === JSON.stringify(v)));
}

// The lab's effective config once it is built, and what its "Try this" panel shows.
const labState = (page) => page.evaluate(() => {
  const lab = document.querySelector('snake-lab');
  const root = lab.shadowRoot;
  return {
    config: lab.effectiveConfig ?? null,
    card: root.querySelector('.activity-card:not([hidden]) h3')?.textContent ?? null,
    current: root.querySelector('.try-this a[aria-current]')?.dataset.activity ?? null,
    open: root.querySelector('details.try-this')?.open ?? false,
    error: root.querySelector('.error').hidden ? null : root.querySelector('.error').textContent,
  };
});

const builtWith = (page, want) => waitUntil('the lab is built with the activity', async () => {
  const s = await labState(page);
  // A refused config is shown on the lab's error line: fail at once, with it.
  if (s.error) throw new Error(`the lab shows an error: ${s.error}`);
  return s.config && sets(s.config, want) && s;
}, { timeout: 60000 });

test('every activity opens from its link in a fresh page, with no console error', { timeout: 600000 }, async () => {
  for (const activity of ACTIVITIES) {
    const { page, problems, url } = await blankPage();
    const lab = LABS.find((l) => l.task === activity.task);
    await page.goto(activityLink(activity, url(`/www/${lab.page}`)));
    // co-design's info.config is its run's config (the activity sets `run`).
    const want = activity.task === 'codesign' ? activity.config.run ?? {} : activity.config;
    const state = await builtWith(page, want);
    assert.equal(state.card, activity.title, activity.id);
    assert.equal(state.current, activity.id);
    assert.ok(state.open, `${activity.id}: the panel opens on it`);
    assert.equal(state.error, null, activity.id);
    // A moment of running: a frame or two after the build, still no error.
    await page.waitForTimeout(300);
    assert.deepEqual(problems, [], activity.id);
    await page.close();
  }
});

test('a link in the panel rebuilds the lab in place; the activity attribute opens one', async () => {
  const { page, problems } = await openPage('/www/embed-example.html');
  await builtWith(page, {});
  const lab = page.locator('snake-lab');
  await lab.locator('details.try-this summary').click();
  await lab.locator('a[data-activity=maze-position-state]').click();
  let state = await builtWith(page, { env: { encoding: 'position' } });
  assert.equal(state.card, ACTIVITIES.find((a) => a.id === 'maze-position-state').title);
  assert.match(page.url(), /activity=maze-position-state/);

  // The attribute on a page whose hash names no activity.
  await page.evaluate(() => { history.replaceState(null, '', location.pathname); });
  await page.evaluate(() => document.querySelector('snake-lab').setAttribute('activity', 'maze-gamma-zero'));
  state = await builtWith(page, { learning: { discount: 0 } });
  assert.equal(state.current, 'maze-gamma-zero');
  assert.deepEqual(problems, []);

  await page.evaluate(() => document.querySelector('snake-lab').setAttribute('activity', 'maze-nope'));
  const error = await waitUntil('the unknown activity is named', async () => (await labState(page)).error);
  assert.match(error, /activity: unknown activity 'maze-nope'/);
  await page.close();
});

test('the teacher page lists every activity with its paper, link and embed code', async () => {
  const { page, problems } = await openPage('/www/teach.html');
  await page.waitForSelector('article.activity');
  const listed = await page.$$eval('article.activity', (els) => els.map((a) => ({
    id: a.id,
    href: a.querySelector('a[data-activity]').href,
    embed: a.querySelector('textarea.embed').value,
  })));
  assert.deepEqual(listed.map((a) => a.id), LABS.flatMap((l) => ACTIVITIES.filter((a) => a.task === l.task).map((a) => a.id)));
  for (const a of listed) {
    const activity = ACTIVITIES.find((x) => x.id === a.id);
    assert.match(a.embed, new RegExp(`<snake-lab task="${activity.task}" activity="${activity.id}"></snake-lab>`));
    assert.match(a.embed, /<script type="module" src="http[^"]+\/www\/snake-lab\.js"><\/script>/);
    assert.ok(a.href.includes(`activity=${activity.id}`), a.href);
  }
  const papers = await page.$$eval('p.paper', (ps) => ps.map((p) => p.textContent));
  assert.equal(papers.length, LABS.length);
  assert.ok(papers.some((p) => p.includes('Giri')) && papers.some((p) => p.includes('Szklarski')));
  assert.equal(await page.locator('ol.outline li').count(), 6);
  assert.deepEqual(problems, []);
  await page.close();
});

async function axeViolations(page) {
  await page.addScriptTag({ path: AXE });
  return page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations
    .filter((v) => v.impact === 'serious' || v.impact === 'critical')
    .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => JSON.stringify(n.target)).join(' ')}`));
}

test('axe-core and the pictures: the teacher page and a lab with Try this and You play open, desktop and 390 px', { timeout: 120000 }, async () => {
  mkdirSync('docs/screenshots', { recursive: true });
  mkdirSync('target/screenshots', { recursive: true });
  const found = [];
  for (const [name, viewport] of [['desktop', { width: 1150, height: 1000 }], ['phone', { width: 390, height: 844 }]]) {
    for (const colorScheme of ['light', 'dark']) {
      const { page, problems } = await openPage('/www/teach.html', { viewport, colorScheme });
      await page.waitForSelector('article.activity');
      found.push(...(await axeViolations(page)).map((v) => `teach ${name} ${colorScheme}: ${v}`));
      const width = await page.evaluate(() => document.documentElement.scrollWidth);
      assert.ok(width <= viewport.width, `teach.html is ${width} px wide at ${viewport.width}`);
      if (colorScheme === 'light') {
        await page.screenshot({ path: name === 'desktop' ? 'docs/screenshots/teach.png' : 'target/screenshots/teach-phone.png' });
      }
      assert.deepEqual(problems, []);
      await page.close();

      const maze = ACTIVITIES.find((a) => a.id === 'maze-you-play');
      const opened = await blankPage({ viewport, colorScheme });
      await opened.page.goto(activityLink(maze, opened.url('/www/embed-example.html')));
      await builtWith(opened.page, {});
      const lab = opened.page.locator('snake-lab');
      await lab.locator('details.play summary').click();
      await lab.getByRole('button', { name: 'Start your game' }).click();
      await lab.locator('.play-actions button').first().click();
      await waitUntil('a move', () => opened.page.evaluate(() => document.querySelector('snake-lab').view.play.state?.steps === 1));
      found.push(...(await axeViolations(opened.page)).map((v) => `maze lab ${name} ${colorScheme}: ${v}`));
      const labWidth = await opened.page.evaluate(() => document.documentElement.scrollWidth);
      assert.ok(labWidth <= viewport.width, `the maze page is ${labWidth} px wide at ${viewport.width}`);
      if (colorScheme === 'light') {
        await lab.locator('details.try-this').screenshot({ path: `target/screenshots/try-this-${name}.png` });
        await lab.locator('details.play').screenshot({ path: `target/screenshots/play-maze-${name}.png` });
      }
      assert.deepEqual(opened.problems, []);
      await opened.page.close();
    }
  }
  assert.deepEqual(found, []);
});
