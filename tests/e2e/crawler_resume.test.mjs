// Long work is never lost, for the crawler (the lab with the most to lose: minutes of SAC
// training and its replay): the page saves the lab into IndexedDB every few seconds, between
// episodes; a reload in the middle of training resumes from the last save and ends with the
// same learning curve and the same policy, bit for bit, as an uninterrupted run of the same seed
// and budget; a write torn by a kill (or aborted) leaves the previous save loadable; "Forget
// saved run" forgets. A lab's snapshot size is printed on a line starting SNAPSHOT.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { blankPage, waitUntil } from './browser.mjs';

const LAB = 'snake-lab[task=crawler]';
// Eight 200-step episodes; SAC starts its gradient steps at step 1,000. At 200 steps/s the
// budget lasts at least 8 s, so a save (every 5 s) lands while training still runs.
const BUDGET = 1600;
const PAGE = '/www/test-crawler-resume.html';
const HTML = `<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>resume</title></head>
<body><script type="module" src="./snake-lab.js"></script>
<snake-lab task="crawler" seed="4" preset="browser" reward="forward" budget="${BUDGET}" speed="200" autoplay></snake-lab></body></html>`;

const state = (page) => page.evaluate((sel) => {
  const lab = document.querySelector(sel);
  const f = lab.view.frame;
  const error = lab.shadowRoot.querySelector('.error');
  return {
    steps: f?.totalSteps ?? 0,
    mode: f?.mode,
    saved: f?.saved ?? null,
    restored: lab.view.info?.restored ?? null,
    returns: lab.view.returnChart.data[1].slice(),
    savedText: lab.shadowRoot.querySelector('.saved-run')?.textContent ?? '',
    error: error.hidden ? null : error.textContent,
  };
}, LAB);

const policy = (page) => page.evaluate((sel) => document.querySelector(sel).view.lab.command('exportJson'), LAB);

// Runs the page until its budget is spent (it then only watches the greedy policy).
async function finish(page) {
  await waitUntil('the budget is spent', async () => (await state(page)).steps >= BUDGET, { timeout: 240000, interval: 200 });
  return { ...(await state(page)), policy: await policy(page) };
}

// A page of the test's own on the server's origin, so reloads share the lab's IndexedDB.
async function newPage() {
  const { page, problems, url } = await blankPage();
  await page.route(`**${PAGE}`, (route) => route.fulfill({ contentType: 'text/html', body: HTML }));
  await page.goto(url(PAGE));
  await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, LAB);
  return { page, problems };
}

test('a reload mid-training resumes from the last save and ends as an uninterrupted run', { timeout: 600000 }, async () => {
  const { page, problems } = await newPage();
  // A save after the first episodes, then the reload while an episode is under way.
  const before = await waitUntil('a save past step 600', async () => {
    const s = await state(page);
    return s.saved?.savedAt && s.saved.totalSteps >= 600 && s.steps > s.saved.totalSteps && s.steps < BUDGET ? s : null;
  }, { timeout: 240000, interval: 100 });
  assert.match(before.savedText, /Saved in this browser \d+ s ago at step [\d,]+ \([\d.]+ MB\)/);
  await page.locator(LAB).screenshot({ path: 'test-results/crawler-saved.png' });
  console.log(`SNAPSHOT crawler (SAC (64, 64), replay of ${before.saved.totalSteps} transitions): ${before.saved.bytes} bytes`);
  await page.reload();
  await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, LAB);
  const resumed = await state(page);
  assert.equal(resumed.restored, true);
  assert.ok(resumed.steps >= before.saved.totalSteps && resumed.steps < before.steps + 400, `resumed at ${resumed.steps}, saved at ${before.saved.totalSteps}`);
  // The first frame after the reload carries the whole saved curve.
  assert.ok(resumed.returns.length >= before.saved.totalSteps / 200, `only ${resumed.returns.length} episodes came back`);
  const end = await finish(page);

  const { page: other, problems: otherProblems } = await newPage();
  const whole = await finish(other);
  assert.equal(whole.restored, false);
  assert.equal(end.returns.length, BUDGET / 200);
  assert.deepEqual(end.returns, whole.returns, 'the resumed learning curve differs from the uninterrupted one');
  assert.equal(end.policy, whole.policy, 'the resumed policy differs from the uninterrupted one');
  assert.equal(end.error, null);
  assert.deepEqual([...problems, ...otherProblems], []);
  await page.close();
  await other.close();
});

test('a write torn by a kill leaves the previous save loadable, and "Forget saved run" forgets', { timeout: 300000 }, async () => {
  const { page, problems } = await newPage();
  const first = await waitUntil('a first save', async () => {
    const s = await state(page);
    return s.saved?.savedAt ? s : null;
  }, { timeout: 120000, interval: 100 });
  await page.locator(LAB).getByRole('button', { name: 'Pause' }).click();
  await page.waitForFunction((sel) => { const l = document.querySelector(sel); return !l.hasAttribute('running') && !l.inFlight; }, LAB);
  const saved = (await state(page)).saved;
  // What a tab killed mid-save leaves: the new snapshot's record half written (its transaction
  // aborted: IndexedDB keeps none of it), or written whole but never pointed at.
  const key = await page.evaluate(() => `crawler:${location.pathname}:0`);
  const torn = await page.evaluate((key) => new Promise((resolve) => {
    const open = indexedDB.open('snakelab', 1);
    open.onsuccess = () => {
      const db = open.result;
      const pointer = db.transaction('saved').objectStore('saved').get(key);
      pointer.onsuccess = () => {
        const next = `${key}#${pointer.result.generation + 1}`;
        const aborted = db.transaction('saved', 'readwrite');
        aborted.objectStore('saved').put({ task: 'crawler', budget: 1, snapshot: new Uint8Array([1, 2, 3]) }, key);
        aborted.abort();
        aborted.onabort = () => {
          const orphan = db.transaction('saved', 'readwrite');
          orphan.objectStore('saved').put({ task: 'crawler', budget: 1, snapshot: new Uint8Array([123]) }, next);
          orphan.oncomplete = () => { db.close(); resolve({ generation: pointer.result.generation, next }); };
        };
      };
    };
  }), key);
  assert.ok(torn.generation >= 1);
  await page.reload();
  await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, LAB);
  const back = await state(page);
  assert.equal(back.restored, true, 'the previous save did not load');
  assert.equal(back.steps, saved.totalSteps);
  assert.equal(back.error, null);
  assert.ok(first.saved.totalSteps <= back.steps);

  // The next save overwrites the orphan record and moves the pointer on.
  const next = await waitUntil('the next save', async () => {
    const s = await state(page);
    return s.saved?.savedAt && s.saved.totalSteps > back.steps ? s : null;
  }, { timeout: 120000, interval: 100 });
  assert.ok(next.saved.bytes > 0);

  // Forget: the line says so, the store holds nothing, and a reload starts afresh.
  await page.locator(LAB).getByRole('button', { name: 'Forget saved run' }).click();
  await page.waitForFunction((sel) => document.querySelector(sel).view.frame.saved.forgotten, LAB);
  assert.match((await state(page)).savedText, /forgotten/);
  const keys = await page.evaluate(() => new Promise((resolve) => {
    const open = indexedDB.open('snakelab', 1);
    open.onsuccess = () => {
      const request = open.result.transaction('saved').objectStore('saved').getAllKeys();
      request.onsuccess = () => { open.result.close(); resolve(request.result); };
    };
  }));
  assert.deepEqual(keys.filter((k) => k.startsWith(key)), [], 'the pointer or a record is left (the orphan was overwritten by the next save)');
  await page.reload();
  await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, LAB);
  const fresh = await state(page);
  assert.equal(fresh.restored, false);
  assert.ok(fresh.steps < back.steps, `a forgotten run came back at step ${fresh.steps}`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a save the quota refuses is reported in the lab, and training goes on', { timeout: 300000 }, async () => {
  const { page, problems, url } = await blankPage();
  await page.route(`**${PAGE}`, (route) => route.fulfill({ contentType: 'text/html', body: HTML }));
  // A 64 kB quota for the test server's origin: the crawler's first snapshot (300 kB) is refused.
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Storage.overrideQuotaForOrigin', { origin: new URL(url('/')).origin, quotaSize: 64 * 1024 });
  await page.goto(url(PAGE));
  const refused = await waitUntil('a refused save', async () => {
    const s = await page.evaluate((sel) => document.querySelector(sel)?.view?.frame ? true : null, LAB) && await state(page);
    return s?.saved?.error ? s : null;
  }, { timeout: 120000, interval: 100 });
  assert.match(refused.saved.error, /QuotaExceededError/);
  assert.equal(refused.saved.savedAt, null);
  assert.match(refused.error, /could not be saved in this browser: not saved: the browser's storage for this site is full \(QuotaExceededError\)/);
  assert.match(refused.savedText, /QuotaExceededError/);
  await page.locator(LAB).screenshot({ path: 'test-results/crawler-quota.png' });
  const later = await waitUntil('training on', async () => {
    const s = await state(page);
    return s.steps > refused.steps + 200 ? s : null;
  }, { timeout: 120000, interval: 200 });
  assert.deepEqual(problems, []);
  await page.close();
});
