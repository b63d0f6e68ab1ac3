// The co-design page works as a user sees it, in Debian's headless Chromium: a tiny schedule runs
// to completion on a pool of 2 job workers (the page's frame intervals meanwhile are
// bench/chromium_codesign.mjs's to report, not gated on here); the gallery and the three Fig. 2 panels show
// every design; the CSV and JSON downloads contain every
// design; Pause keeps the finished designs and Train resumes, and so does a reload; and the run
// is the same design for design, return for return, with 1 worker, with 2, and with a pause or a
// reload in the middle.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { openPage, robotScreenshot } from './browser.mjs';
import { animationFrames } from './frames.mjs';

// 2 random designs, then 4 proposed ones, 2 per round; 4 episodes of 60 steps each (past SAC's
// 200 warm-up steps, so every design also trains).
const TINY = { initial_designs: 2, designs: 4, batch: 2, episodes: 4, episode_steps: 60, seed: 3 };
const TOTAL = TINY.initial_designs + TINY.designs;

const view = (page) => page.evaluate(() => {
  const lab = document.querySelector('snake-lab[task=codesign]');
  const root = lab.shadowRoot;
  const v = lab.view;
  return {
    state: v.frame?.state ?? null,
    progress: v.frame?.progress ?? null,
    designs: v.designs,
    cards: root.querySelectorAll('.cd-card').length,
    error: root.querySelector('.error').hidden ? null : root.querySelector('.error').textContent,
    text: root.querySelector('.cd-progress-text').textContent,
    rho: root.querySelector('.cd-rho').textContent,
    returnPoints: v.returnChart.plot.data.slice(1).flat().filter((y) => y != null).length,
    spreadPoints: v.spreadChart.plot.data[1].filter((y) => y != null).length,
    worlds: [...root.querySelectorAll('canvas.cd-world')].map((c) => c.toDataURL()),
    top: root.querySelector('canvas.cd-top').toDataURL(),
  };
});

// Opens the embed page, applies the schedule and worker count from the settings form.
async function openWith(schedule, workers) {
  const { page, problems } = await openPage('/www/embed-codesign.html');
  await page.waitForFunction(() => document.querySelector('snake-lab[task=codesign]')?.view?.info);
  const lab = page.locator('snake-lab[task=codesign]');
  await lab.locator('summary', { hasText: 'Settings' }).click();
  for (const [name, value] of Object.entries(schedule)) await lab.locator(`input[name=${name}]`).fill(String(value));
  await lab.locator('input[name=workers]').fill(String(workers));
  await lab.getByRole('button', { name: 'Apply (starts a new run)' }).click();
  await page.waitForFunction(([w, n]) => {
    const info = document.querySelector('snake-lab[task=codesign]').view.info;
    return info.workers === w && info.config.designs === n;
  }, [workers, schedule.designs]);
  await lab.locator('summary', { hasText: 'Settings' }).click();
  return { page, problems, lab };
}

const train = (lab) => lab.getByRole('button', { name: 'Train', exact: true }).click();
const untilDesigns = (page, n) => page.waitForFunction((k) => document.querySelector('snake-lab[task=codesign]').view.designs.length >= k, n, { timeout: 120000 });

// A fresh 2-worker run of TINY, trained until its first 2 designs are finished.
async function twoDesignsIn() {
  const opened = await openWith(TINY, 2);
  await train(opened.lab);
  await untilDesigns(opened.page, 2);
  return opened;
}
const untilDone = (page) => page.waitForFunction(() => document.querySelector('snake-lab[task=codesign]').view.frame?.state === 'done', null, { timeout: 240000 });

async function downloadText(page, lab, name) {
  const [download] = await Promise.all([page.waitForEvent('download'), lab.getByRole('button', { name }).click()]);
  return readFile(await download.path(), 'utf8');
}

let twoWorkerDesigns;

test('a tiny schedule runs to completion on 2 workers, draws Fig. 2 and exports every design', async () => {
  const { page, problems, lab } = await openWith(TINY, 2);
  const before = await view(page);
  await train(lab);
  // Both workers train a design at once, and both worlds draw it (polled every animation frame:
  // tiny jobs come and go quickly).
  await page.waitForFunction(() => {
    const lab = document.querySelector('snake-lab[task=codesign]');
    const seen = (window.seenBusy ??= new Set());
    lab.view.frame?.slots.forEach((s, i) => s?.pose && seen.add(i));
    if (/2 of 2 workers busy/.test(lab.shadowRoot.querySelector('.cd-progress-text').textContent)) seen.add('both');
    return seen.size === 3;
  }, null, { polling: 'raf', timeout: 60000 });
  await untilDone(page);
  const done = await view(page);
  assert.equal(done.error, null);
  assert.equal(done.designs.length, TOTAL);
  assert.deepEqual(done.designs.map((d) => d.index), [0, 1, 2, 3, 4, 5]);
  assert.deepEqual(done.designs.map((d) => d.kind), ['initial', 'initial', 'optimised', 'random', 'optimised', 'random']);
  assert.equal(done.cards, TOTAL);
  assert.equal(done.returnPoints, TOTAL, 'Fig. 2a shows every design');
  assert.equal(done.spreadPoints, TOTAL, 'Fig. 2b shows every top design');
  assert.match(done.rho, /Pearson ρ = −?\d\.\d{3} over the top 6/);
  assert.ok(done.top !== before.top, 'Fig. 2c did not draw');
  assert.match(done.text, /6 \/ 6 designs · .*finished in/);
  await page.screenshot({ path: 'test-results/codesign-page.png', fullPage: true });
  await robotScreenshot(page.locator('snake-lab'), 'codesign');

  // CSV: a row per design and episode.
  const csv = (await downloadText(page, lab, 'Export CSV')).trim().split('\n');
  assert.match(csv[0], /^index,kind,l0_mm,.*,return$/);
  assert.equal(csv.length, 1 + TOTAL * TINY.episodes, `CSV rows: ${csv.length}`);
  assert.deepEqual([...new Set(csv.slice(1).map((row) => Number(row.split(',')[0])))], [0, 1, 2, 3, 4, 5]);
  const json = JSON.parse(await downloadText(page, lab, 'Export JSON'));
  assert.deepEqual(json.designs.map((d) => d.index), [0, 1, 2, 3, 4, 5]);
  for (const d of json.designs) assert.equal(d.returns.length, TINY.episodes);
  assert.deepEqual(json.designs, done.designs);
  twoWorkerDesigns = done.designs;
  assert.deepEqual(problems, []);
  await page.close();
});

test('1 worker gives the same designs and returns as 2', async () => {
  assert.ok(twoWorkerDesigns, 'needs the 2-worker run above');
  const { page, problems, lab } = await openWith(TINY, 1);
  await train(lab);
  await untilDone(page);
  const done = await view(page);
  assert.equal(done.error, null);
  assert.deepEqual(done.designs, twoWorkerDesigns);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the learner menu runs CrossQ: the run says so and its designs train apart from SAC\'s', async () => {
  assert.ok(twoWorkerDesigns, 'needs the 2-worker run above');
  const { page, problems } = await openPage('/www/embed-codesign.html');
  await page.waitForFunction(() => document.querySelector('snake-lab[task=codesign]')?.view?.info);
  const lab = page.locator('snake-lab[task=codesign]');
  await lab.locator('summary', { hasText: 'Settings' }).click();
  for (const [name, value] of Object.entries(TINY)) await lab.locator(`input[name=${name}]`).fill(String(value));
  await lab.locator('select[name=learner]').selectOption('crossq');
  await lab.getByRole('button', { name: 'Apply (starts a new run)' }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab[task=codesign]').view.info.config.learner === 'crossq');
  await train(lab);
  await untilDone(page);
  const done = await view(page);
  assert.equal(done.error, null);
  assert.equal(done.designs.length, TOTAL);
  // The same seed and schedule: the initial designs are the same bodies, trained by another learner.
  assert.deepEqual(done.designs[0].design, twoWorkerDesigns[0].design);
  assert.notDeepEqual(done.designs.map((d) => d.returns), twoWorkerDesigns.map((d) => d.returns));
  assert.equal(await lab.locator('select[name=learner]').inputValue(), 'crossq');
  assert.deepEqual(problems, []);
  await page.close();
});

test('Pause keeps the finished designs, Train resumes (here on 1 worker), and the run ends as if never paused', async () => {
  assert.ok(twoWorkerDesigns, 'needs the 2-worker run above');
  const { page, problems, lab } = await twoDesignsIn();
  await lab.getByRole('button', { name: 'Pause' }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab[task=codesign]').view.frame?.state === 'stopped');
  const paused = await view(page);
  assert.ok(paused.designs.length >= 2 && paused.designs.length < TOTAL, `designs at pause: ${paused.designs.length}`);
  assert.match(paused.text, /paused — Train resumes/);
  // A second of the page's own frames (60 at 60 Hz) in which nothing may change.
  await animationFrames(page, 60);
  const still = await view(page);
  assert.deepEqual(still.designs, paused.designs, 'designs changed while paused');
  assert.equal(still.progress.designs_done, paused.designs.length);
  // The rest of the run on one worker: the pool size changes the pace, not the run.
  await lab.locator('summary', { hasText: 'Settings' }).click();
  await lab.locator('input[name=workers]').fill('1');
  await lab.locator('input[name=workers]').press('Tab');
  await page.waitForFunction(() => document.querySelector('snake-lab[task=codesign]').shadowRoot.querySelectorAll('canvas.cd-world').length === 1);
  await train(lab);
  await untilDone(page);
  const done = await view(page);
  assert.equal(done.error, null);
  assert.deepEqual(done.designs.slice(0, paused.designs.length), paused.designs, 'a finished design was lost or changed');
  assert.deepEqual(done.designs, twoWorkerDesigns);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a reload keeps the finished designs (saved in IndexedDB) and Train continues the same run', async () => {
  assert.ok(twoWorkerDesigns, 'needs the 2-worker run above');
  const { page, problems } = await twoDesignsIn();
  // Saving is throttled (it encodes every transition): wait for a completed write.
  await page.waitForFunction(() => document.querySelector('snake-lab[task=codesign]').view.frame.savedDesigns >= 2, null, { timeout: 60000 });
  await page.reload();
  // The saved rounds replay in slices at once on load, the designs coming back round by round.
  await page.waitForFunction(() => /finished designs? restored from this browser/.test(
    document.querySelector('snake-lab[task=codesign]')?.shadowRoot?.querySelector('.cd-progress-text')?.textContent ?? ''));
  const restored = await view(page);
  assert.ok(restored.designs.length >= 2, `restored ${restored.designs.length} designs`);
  assert.deepEqual(restored.designs, twoWorkerDesigns.slice(0, restored.designs.length));
  await train(page.locator('snake-lab[task=codesign]'));
  await untilDone(page);
  assert.deepEqual((await view(page)).designs, twoWorkerDesigns);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a bad setting names the field and keeps the run', async () => {
  const { page, problems, lab } = await openWith(TINY, 2);
  await lab.locator('summary', { hasText: 'Settings' }).click();
  await lab.locator('input[name=batch]').fill('1000');
  await lab.getByRole('button', { name: 'Apply (starts a new run)' }).click();
  await page.waitForFunction(() => !document.querySelector('snake-lab[task=codesign]').shadowRoot.querySelector('.error').hidden);
  const state = await view(page);
  assert.match(state.error, /batch.*must be in \[1, 256\], got 1000/);
  assert.equal((await page.evaluate(() => document.querySelector('snake-lab[task=codesign]').view.info.config.batch)), TINY.batch);
  assert.deepEqual(problems, []);
  await page.close();
});
