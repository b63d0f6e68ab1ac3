// The lab in a classroom (issue 15): a copied link opened in a fresh page replays the same run
// bit for bit and the embed code builds the same lab, for every task; every history downloads as
// CSV that matches what the charts were sent, and every canvas as PNG; every page fits a phone
// (390 px) without sideways scrolling; axe-core finds no serious or critical violation; the maze
// can be edited from the keyboard alone; the live region speaks at most every few seconds; and
// the page still draws at the display's rate while training with all of it on.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import { openPage, waitUntil } from './browser.mjs';
import { EMBEDS } from './pages.mjs';
import { animationFrames } from './frames.mjs';

const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
const PAGES = ['/', '/www/embed-example.html', '/www/embed-crawler.html', '/www/embed-light-snake.html',
  '/www/embed-snake-game.html', '/www/embed-codesign.html', '/www/embed-agent.html', '/www/embed-events.html'];

// Starts every lab on the page (a lab off screen waits to be seen) and waits until each has its
// first `info` (its worker built the lab).
async function allReady(page) {
  await page.waitForFunction(() => [...document.querySelectorAll('snake-lab')].every((l) => l.view));
  await page.evaluate(() => { for (const l of document.querySelectorAll('snake-lab')) l.start(); });
  await page.waitForFunction(() => [...document.querySelectorAll('snake-lab')]
    .every((l) => l.effectiveConfig && l.view?.info), null, { timeout: 60000 });
}

// Paused with no request in flight, so what is asked next sees the last step.
async function pause(page, lab) {
  await lab.getByRole('button', { name: 'Pause', exact: true }).click();
  await page.waitForFunction(() => { const l = document.querySelector('snake-lab'); return !l.hasAttribute('running') && !l.inFlight; });
}

// The lab's CSV files by name, through the same command the Download CSV button uses.
const csvFiles = (page) => page.evaluate(async () => Object.fromEntries(
  (await document.querySelector('snake-lab').command('historyCsv')).map(({ file, csv }) => [file, csv])));

const rows = (csv) => csv.trim().split('\n').map((line) => line.split(','));

async function copied(lab, name) {
  await lab.getByRole('button', { name, exact: true }).click();
  return lab.locator('textarea.shared').inputValue();
}

async function downloadText(page, click) {
  const [download] = await Promise.all([page.waitForEvent('download'), click()]);
  return { name: download.suggestedFilename(), text: await readFile(await download.path(), 'utf8'), path: await download.path() };
}

test('a copied maze link opened in a fresh page replays the same learning curve, bit for bit', async () => {
  const { page, problems } = await openPage(EMBEDS.maze);
  const lab = page.locator('snake-lab');
  await allReady(page);
  // A changed setting, applied: the link must carry it.
  await lab.locator('summary', { hasText: 'Settings' }).click();
  await lab.locator('input[name=learning_rate]').fill('0.3');
  await lab.locator('input[name=seed]').fill('11');
  await lab.getByRole('button', { name: 'Apply (restarts learning)' }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab').view.info.config.seed === 11);
  // Fast, but not so fast that the run outgrows the 100,000 episodes a history keeps before Pause.
  await lab.locator('select[data-act=speed]').selectOption({ label: '10k steps/s' });
  await lab.getByRole('button', { name: 'Train', exact: true }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab').view.lengthChart.length >= 40, null, { timeout: 60000 });
  await pause(page, lab);
  const link = await copied(lab, 'Copy link');
  assert.match(link, /embed-example\.html#maze=/);
  const shared = JSON.parse(new URLSearchParams(new URL(link).hash.slice(1)).get('maze'));
  assert.equal(shared.seed, 11);
  assert.equal(shared.learning.learning_rate, 0.3);
  const original = rows((await csvFiles(page))['maze-episodes.csv']);

  const { page: fresh, problems: freshProblems } = await openPage(new URL(link).pathname + new URL(link).hash);
  const freshLab = fresh.locator('snake-lab');
  await allReady(fresh);
  assert.equal(await freshLab.locator('input[name=learning_rate]').inputValue(), '0.3', 'the form shows the shared setting');
  await freshLab.locator('select[data-act=speed]').selectOption({ label: '10k steps/s' });
  await fresh.waitForFunction((n) => document.querySelector('snake-lab').view.lengthChart.length >= n, original.length - 1, { timeout: 60000 });
  await pause(fresh, freshLab);
  const replayed = rows((await csvFiles(fresh))['maze-episodes.csv']);
  assert.ok(replayed.length >= original.length);
  assert.deepEqual(replayed.slice(0, original.length), original, 'the replayed run differs');
  // The comparison can fail: another seed in the fresh page gives another curve.
  await freshLab.locator('summary', { hasText: 'Settings' }).click();
  await freshLab.locator('input[name=seed]').fill('12');
  await freshLab.getByRole('button', { name: 'Apply (restarts learning)' }).click();
  await fresh.waitForFunction(() => document.querySelector('snake-lab').view.info.config.seed === 12);
  await freshLab.getByRole('button', { name: 'Train', exact: true }).click();
  await fresh.waitForFunction((n) => document.querySelector('snake-lab').view.lengthChart.length >= n, original.length - 1, { timeout: 60000 });
  await pause(fresh, freshLab);
  const reseeded = rows((await csvFiles(fresh))['maze-episodes.csv']);
  assert.notDeepEqual(reseeded.slice(0, original.length), original, 'seed 12 gave seed 11\'s curve');
  assert.deepEqual(problems, []);
  assert.deepEqual(freshProblems, []);
  await page.close();
  await fresh.close();
});

test('a copied Snake-game link replays the tabular learner\'s curve bit for bit', async () => {
  const { page, problems } = await openPage(EMBEDS['snake-game']);
  const lab = page.locator('snake-lab');
  await allReady(page);
  await page.waitForFunction(() => document.querySelector('snake-lab').view.info.config && document.querySelector('snake-lab').stepsDone > 20000, null, { timeout: 60000 });
  await pause(page, lab);
  const link = await copied(lab, 'Copy link');
  const original = rows((await csvFiles(page))['snake-tabular-q-episodes.csv']);
  assert.ok(original.length > 50, `games played: ${original.length - 1}`);
  const { page: fresh, problems: freshProblems } = await openPage(new URL(link).pathname + new URL(link).hash);
  await allReady(fresh);
  await fresh.waitForFunction((n) => document.querySelector('snake-lab').view.frame
    && Object.values(document.querySelector('snake-lab').view.frame.learners)[0].episodes >= n, original.length - 1, { timeout: 60000 });
  await pause(fresh, fresh.locator('snake-lab'));
  const replayed = rows((await csvFiles(fresh))['snake-tabular-q-episodes.csv']);
  assert.deepEqual(replayed.slice(0, original.length), original);
  assert.deepEqual(problems, []);
  assert.deepEqual(freshProblems, []);
  await page.close();
  await fresh.close();
});

test('for every task, the link and the embed code build a lab with the same effective config', async () => {
  for (const [task, path] of Object.entries(EMBEDS)) {
    const { page, problems } = await openPage(path);
    const lab = page.locator('snake-lab');
    await allReady(page);
    const effective = () => page.evaluate(() => document.querySelector('snake-lab').effectiveConfig);
    const original = await effective();
    const link = await copied(lab, 'Copy link');
    assert.ok(new URLSearchParams(new URL(link).hash.slice(1)).has(task), `${task}: ${link}`);
    const embed = await copied(lab, 'Copy embed code');
    assert.match(embed, new RegExp(`^<script type="module" src="http://[^"]+/www/snake-lab\\.js"></script>\\n<snake-lab task="${task}"`));
    await page.close();

    const { page: linked, problems: linkedProblems } = await openPage(new URL(link).pathname + new URL(link).hash);
    await allReady(linked);
    assert.deepEqual(await linked.evaluate(() => document.querySelector('snake-lab').effectiveConfig), original, `${task}: the link's lab differs`);
    // The embed code in a page of its own (the script tag is already on this one).
    await linked.evaluate((html) => {
      document.querySelector('snake-lab').remove();
      const holder = document.createElement('div');
      holder.innerHTML = html.split('\n')[1];
      document.body.append(holder);
    }, embed);
    await allReady(linked);
    assert.deepEqual(await linked.evaluate(() => document.querySelector('snake-lab').effectiveConfig), original, `${task}: the embed code's lab differs`);
    assert.deepEqual([...problems, ...linkedProblems], [], task);
    await linked.close();
  }
});

test('Download CSV gives every history as the charts received it; PNG images gives every canvas', async () => {
  // Each task's history file and how its chart holds the same episodes: [x column, y column,
  // chart] (a chart bins past 2,000 points, so the runs here stay below that).
  const checks = {
    maze: { file: 'maze-episodes.csv', chart: 'lengthChart', x: 'episode', y: 'steps', min: 10 },
    'light-snake': { file: 'light-snake-trials.csv', chart: 'lengthChart', x: 'trial', y: 'seconds', min: 2 },
    crawler: { file: 'crawler-episodes.csv', chart: 'distanceChart', x: 'episode', y: 'distance', min: 1 },
  };
  for (const [task, { file, chart, x, y, min }] of Object.entries(checks)) {
    const { page, problems } = await openPage(EMBEDS[task]);
    const lab = page.locator('snake-lab');
    await allReady(page);
    await page.waitForFunction(([c, n]) => document.querySelector('snake-lab').view[c].length >= n, [chart, min], { timeout: 120000 });
    await pause(page, lab);
    const csv = await downloadText(page, () => lab.getByRole('button', { name: 'Download CSV' }).click());
    assert.equal(csv.name, file);
    const [header, ...body] = rows(csv.text);
    const plotted = await page.evaluate((c) => document.querySelector('snake-lab').view[c].plot.data.slice(0, 2), chart);
    assert.equal(body.length, plotted[0].length, `${task}: CSV rows vs chart points`);
    assert.deepEqual(body.map((r) => Number(r[header.indexOf(x)])), plotted[0], `${task}: ${x}`);
    assert.deepEqual(body.map((r) => Number(r[header.indexOf(y)])), plotted[1], `${task}: ${y}`);

    await lab.getByRole('button', { name: 'PNG images…' }).click();
    const buttons = lab.locator('.png-list button');
    const canvases = await page.evaluate(() => [...document.querySelector('snake-lab').shadowRoot.querySelector('.view').querySelectorAll('canvas')]
      .filter((c) => c.width > 0 && c.getClientRects().length).length);
    assert.equal(await buttons.count(), canvases, `${task}: a PNG button per canvas`);
    const png = await downloadText(page, () => buttons.first().click());
    assert.match(png.name, /\.png$/);
    assert.deepEqual([...(await readFile(png.path)).subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
    assert.deepEqual(problems, [], task);
    await page.close();
  }
  // The Snake game: one file per learner's games and its evaluations; its chart draws both
  // (an evaluation just before the episode it follows), so the two files rebuild the chart's rows.
  const { page, problems } = await openPage(EMBEDS['snake-game']);
  await allReady(page);
  // Again from the start, slow enough to pause well below the 2,000 points where the chart
  // starts to bin (the page autoplays as fast as it goes).
  const snakeLab = page.locator('snake-lab');
  await pause(page, snakeLab);
  await snakeLab.locator('select[data-act=speed]').selectOption({ label: '1k steps/s' });
  await snakeLab.getByRole('button', { name: 'Reset', exact: true }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab').view.charts['tabular-q'].length === 0);
  await snakeLab.getByRole('button', { name: 'Train', exact: true }).click();
  // Past the first greedy evaluation (every 100 games).
  await page.waitForFunction(() => document.querySelector('snake-lab').view.lastEval?.['tabular-q'], null, { timeout: 60000 });
  await pause(page, snakeLab);
  const files = await csvFiles(page);
  assert.deepEqual(Object.keys(files), ['snake-tabular-q-episodes.csv', 'snake-tabular-q-evaluations.csv']);
  const [header, ...games] = rows(files['snake-tabular-q-episodes.csv']);
  const [evalHeader, ...evals] = rows(files['snake-tabular-q-evaluations.csv']);
  const column = (table, head, name) => table.map((r) => Number(r[head.indexOf(name)]));
  const merged = [
    ...column(games, header, 'episode').map((x, i) => [x, column(games, header, 'length')[i], null]),
    ...column(evals, evalHeader, 'episode').map((x, i) => [x - 0.5, null, column(evals, evalHeader, 'length_mean')[i]]),
  ].sort((a, b) => a[0] - b[0]);
  const chart = await page.evaluate(() => {
    const c = document.querySelector('snake-lab').view.charts['tabular-q'];
    return { binSize: c.binSize, data: c.plot.data };
  });
  assert.equal(chart.binSize, 1);
  assert.ok(evals.length >= 1, 'no evaluation yet');
  assert.deepEqual(chart.data, [0, 1, 2].map((i) => merged.map((r) => r[i])));
  assert.deepEqual(problems, []);
  await page.close();
});

test('every page fits a phone (390 × 844) without sideways scrolling', async () => {
  for (const path of PAGES) {
    const { page, problems } = await openPage(path, { viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true });
    await allReady(page);
    // The first frames drawn and laid out (charts size themselves in a ResizeObserver, which
    // runs after the next animation frame's callbacks).
    await animationFrames(page, 2);
    const width = await page.evaluate(() => document.documentElement.scrollWidth);
    const name = path === '/' ? 'index' : path.replace(/.*\/|\.html$/g, '');
    await page.screenshot({ path: `test-results/phone-${name}.png`, fullPage: true });
    console.log(`PHONE ${path}: scrollWidth ${width} (screenshot test-results/phone-${name}.png)`);
    assert.ok(width <= 390, `${path}: the page is ${width} px wide at 390`);
    assert.deepEqual(problems, [], path);
    await page.close();
  }
});

test('axe-core finds no serious or critical violation on any page, in light and dark schemes', async () => {
  const found = [];
  for (const colorScheme of ['light', 'dark']) {
    for (const path of PAGES) {
      const { page } = await openPage(path, { colorScheme });
      await allReady(page);
      await page.addScriptTag({ path: AXE });
      const violations = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations
        .filter((v) => v.impact === 'serious' || v.impact === 'critical')
        .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => JSON.stringify(n.target)).join(' ')}`));
      found.push(...violations.map((v) => `${path} (${colorScheme}): ${v}`));
      await page.close();
    }
  }
  assert.deepEqual(found, []);
});

test('the maze is edited from the keyboard alone: arrow keys move the cursor, space toggles a wall', async () => {
  const { page, problems } = await openPage('/');
  await allReady(page);
  const lab = page.locator('snake-lab[task=maze]');
  const grid = () => page.evaluate(() => document.querySelector('snake-lab[task=maze]').view.info.maze.grid);
  const before = await grid();
  const [startRow, startCol] = await page.evaluate(() => document.querySelector('snake-lab[task=maze]').view.info.maze.start);
  // Tab to the edit box, tick it with space, then back to the maze canvas.
  await lab.getByRole('button', { name: 'Reset', exact: true }).focus();
  let guard = 0;
  while (!(await page.evaluate(() => document.querySelector('snake-lab[task=maze]').shadowRoot.activeElement?.type === 'checkbox'
    && document.querySelector('snake-lab[task=maze]').shadowRoot.activeElement.closest('label').textContent.includes('edit maze')))) {
    await page.keyboard.press('Tab');
    assert.ok(++guard < 20, 'the edit box is not reachable by Tab');
  }
  await page.keyboard.press('Space');
  assert.equal(await lab.locator('.col input[type=checkbox]').first().isChecked(), true);
  await page.keyboard.press('Shift+Tab');
  assert.equal(await page.evaluate(() => document.querySelector('snake-lab[task=maze]').shadowRoot.activeElement?.className), 'maze');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('Space');
  const [row, col] = [startRow + 1, startCol + 2];
  await page.waitForFunction(([r, c, was]) => document.querySelector('snake-lab[task=maze]').view.info.maze.grid[r][c] !== was, [row, col, before[row][col]]);
  const after = await grid();
  const changed = [];
  after.forEach((line, r) => line.forEach((v, c) => { if (v !== before[r][c]) changed.push([r, c]); }));
  assert.deepEqual(changed, [[row, col]]);
  assert.match(await lab.locator('.col .announce').textContent(), new RegExp(`cursor at row ${row}, column ${col}: (wall|open)`));
  // The canvas says what it shows.
  assert.match(await lab.locator('canvas.maze').getAttribute('aria-label'), /^maze and robot: .*the robot is at row \d+, column \d+, facing (up|right|down|left)/);
  // A link copied now carries the edited maze; pasted into this tab, it rebuilds the lab on it.
  const link = await copied(lab, 'Copy link');
  const { page: fresh, problems: freshProblems } = await openPage(new URL(link).pathname + new URL(link).hash);
  await fresh.waitForFunction(() => document.querySelector('snake-lab[task=maze]')?.view?.info);
  assert.deepEqual(await fresh.evaluate(() => document.querySelector('snake-lab[task=maze]').view.info.maze.grid), after);
  await fresh.close();
  await lab.getByRole('button', { name: 'Reset', exact: true }).click();
  await page.waitForFunction((g) => JSON.stringify(document.querySelector('snake-lab[task=maze]').view.info.maze.grid) === g, JSON.stringify(before));
  await page.evaluate((hash) => { location.hash = hash; }, new URL(link).hash);
  await page.waitForFunction((g) => JSON.stringify(document.querySelector('snake-lab[task=maze]').view.info.maze.grid) === g, JSON.stringify(after));
  assert.deepEqual([...problems, ...freshProblems], []);
  await page.close();
});

test('while training with everything on, the live region speaks at most every 5 s while the status line follows every frame', async () => {
  const { page, problems } = await openPage('/');
  await allReady(page);
  const lab = page.locator('snake-lab[task=maze]');
  await lab.locator('select[data-act=speed]').selectOption({ label: '1k steps/s' });
  // Count what the visible status line and the live region each show, as they change.
  await page.evaluate(() => {
    const root = document.querySelector('snake-lab[task=maze]').shadowRoot;
    window.statusChanges = { visible: 0, spoken: [] };
    new MutationObserver(() => { window.statusChanges.visible++; }).observe(root.querySelector('.status'), { childList: true, characterData: true, subtree: true });
    new MutationObserver(() => { window.statusChanges.spoken.push(performance.now()); }).observe(root.querySelector('.announce'), { childList: true, characterData: true, subtree: true });
  });
  await lab.getByRole('button', { name: 'Train', exact: true }).click();
  // Until the live region has spoken three times: two gaps between announcements, however long
  // a loaded machine takes to get there (the frame rate meanwhile is bench/frames.mjs's).
  const { visible, spoken } = await waitUntil('the live region spoke three times', async () => {
    const changes = await page.evaluate(() => window.statusChanges);
    return changes.spoken.length >= 3 ? changes : null;
  }, { timeout: 60000, interval: 100 });
  const gaps = spoken.slice(1).map((t, i) => t - spoken[i]);
  console.log(`index page, maze training at 1k steps/s with share/export/a11y on: status line changed ${visible} times, live region ${spoken.length} times, gaps ${gaps.map(Math.round).join(', ')} ms`);
  for (const gap of gaps) assert.ok(gap >= 4900, `the live region spoke again after ${gap} ms`);
  // The status line changes with the frames, many times per announcement.
  assert.ok(visible > 5 * spoken.length, `the visible status changed ${visible} times, the live region ${spoken.length}`);
  assert.deepEqual(problems, []);
  await page.close();
});
