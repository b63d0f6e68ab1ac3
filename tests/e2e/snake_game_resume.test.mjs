// Long work is never lost, for the Snake game: the page saves the lab (the tabular learner's
// table, DQN's networks and replay, their generators, histories and evaluations) into IndexedDB
// every few seconds, when both learners are between episodes; a reload in the middle of training
// resumes from the last save and its learning curves continue as an uninterrupted run's, episode
// for episode. After the restore the page gets one `ready` with `restored: true` and episode
// events only for episodes finished after it (events.js, "After a restore"), while the charts
// and CSV carry the whole saved history.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { blankPage, waitUntil } from './browser.mjs';
import { EVENT_NAMES } from '../../www/events.js';

const LAB = 'snake-lab[task=snake-game]';
const PAGE = '/www/test-snake-game-resume.html';
const HTML = `<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>resume</title></head>
<body><script type="module" src="./snake-lab.js"></script>
<snake-lab task="snake-game" board-size="8" seed="6" agents="tabular-q,dqn,bfs" speed="1000" race-speed="0" autoplay></snake-lab></body></html>`;
// Episodes per learner both runs are compared over (past the reload point).
const EPISODES = { 'tabular-q': 1500, dqn: 1500 };

const record = (names) => {
  window.labEvents = [];
  for (const type of names) document.addEventListener(type, (e) => window.labEvents.push({ type, detail: e.detail }));
};

// A page of the test's own on the server's origin, so reloads share the lab's IndexedDB.
async function newPage() {
  const { page, problems, url } = await blankPage();
  await page.route(`**${PAGE}`, (route) => route.fulfill({ contentType: 'text/html', body: HTML }));
  await page.addInitScript(record, EVENT_NAMES);
  await page.goto(url(PAGE));
  await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, LAB);
  return { page, problems };
}

const state = (page) => page.evaluate((sel) => {
  const lab = document.querySelector(sel);
  const { frame, info } = lab.view;
  const error = lab.shadowRoot.querySelector('.error');
  return {
    episodes: Object.fromEntries(Object.entries(frame?.learners ?? {}).map(([l, d]) => [l, d.episodes])),
    saved: frame?.saved ?? null,
    restored: info?.restored ?? null,
    error: error.hidden ? null : error.textContent,
  };
}, LAB);

const enough = (s) => Object.entries(EPISODES).every(([l, n]) => (s.episodes[l] ?? 0) >= n);

// Each learner's first EPISODES episodes as CSV rows (the lab's own export), after pausing.
async function curves(page) {
  await waitUntil('enough episodes', async () => enough(await state(page)), { timeout: 300000, interval: 200 });
  await page.locator(LAB).getByRole('button', { name: 'Pause', exact: true }).click();
  const files = await page.evaluate((sel) => document.querySelector(sel).view.lab.command('historyCsv'), LAB);
  const rows = {};
  for (const [l, n] of Object.entries(EPISODES)) {
    const csv = files.find((f) => f.file === `snake-${l}-episodes.csv`).csv.trim().split('\n');
    rows[l] = csv.slice(0, n + 1);
  }
  return rows;
}

const episodeEvents = (page) => page.evaluate(() => window.labEvents);

test('a reload mid-training resumes from the last save, its events only for new episodes, and its curves are the uninterrupted run\'s', { timeout: 900000 }, async () => {
  const { page, problems } = await newPage();
  // A save taken after both learners have finished some episodes (the first save comes at the
  // first chance, the next ones every 5 s), then the reload.
  await waitUntil('a few episodes each', async () => {
    const s = await state(page);
    return s.episodes['tabular-q'] >= 5 && s.episodes.dqn >= 5;
  }, { timeout: 300000, interval: 100 });
  const since = Date.now();
  const before = await waitUntil('a save after them', async () => {
    const s = await state(page);
    return s.saved?.savedAt > since ? s : null;
  }, { timeout: 300000, interval: 100 });
  assert.ok(!enough(before), `the reload comes too late: ${JSON.stringify(before.episodes)}`);
  assert.match(await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('.saved-run').textContent, LAB), /Saved in this browser \d+ s ago/);
  console.log(`SNAPSHOT snake-game (tabular 2048×3, DQN (64, 64) with replay, ${before.episodes['tabular-q']} + ${before.episodes.dqn} episodes): ${before.saved.bytes} bytes`);
  await page.reload();
  await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, LAB);
  const resumed = await state(page);
  assert.equal(resumed.restored, true, 'the saved lab did not come back');
  assert.ok(resumed.episodes['tabular-q'] > 1 && resumed.episodes.dqn > 1, `resumed at ${JSON.stringify(resumed.episodes)}`);
  const end = await curves(page);

  // Events after the restore: one ready saying so, then each learner's episodes from the first
  // one after the save on, in order (the saved ones reach the charts, not the events).
  const events = await episodeEvents(page);
  const ready = events.filter((e) => e.type === 'ready');
  assert.deepEqual(ready.map((e) => e.detail.restored), [true]);
  for (const l of Object.keys(EPISODES)) {
    const numbers = events.filter((e) => e.type === 'episode' && e.detail.learner === l).map((e) => e.detail.episode);
    assert.ok(numbers.length > 0, `no ${l} episode after the restore`);
    assert.ok(numbers[0] > 1, `${l}'s saved episodes were sent again (first event: episode ${numbers[0]})`);
    assert.deepEqual(numbers, numbers.map((_, i) => numbers[0] + i), `${l}'s episode events are not consecutive`);
    // The CSV (and the chart) still holds the saved episodes.
    const column = end[l][0].split(',').indexOf('episode');
    assert.equal(end[l][1].split(',')[column], '1', `${l}'s history does not start at episode 1`);
  }

  const { page: other, problems: otherProblems } = await newPage();
  const whole = await curves(other);
  assert.equal((await state(other)).restored, false);
  for (const l of Object.keys(EPISODES)) {
    assert.equal(end[l].length, EPISODES[l] + 1);
    assert.deepEqual(end[l], whole[l], `the resumed ${l} curve differs from the uninterrupted one`);
  }
  assert.equal((await state(page)).error, null);
  assert.deepEqual([...problems, ...otherProblems], []);
  await page.close();
  await other.close();
});
