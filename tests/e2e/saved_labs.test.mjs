// The maze and light-snake embeds are kept in the browser too: once a save is reported, a reload
// continues from it (the saved table, history and step count come back, not a fresh lab), and
// "Forget saved run" then a reload starts afresh. The restored lab says so in its one `ready`
// (events.js, "After a restore"; snake_game_resume.test.mjs checks its events).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, waitUntil } from './browser.mjs';
import { EVENT_NAMES } from '../../www/events.js';
import { LightSnakeLab, MazeLab } from '../../pkg/node.js';

const record = (names) => {
  window.labEvents = [];
  for (const type of names) document.addEventListener(type, (e) => window.labEvents.push({ type, detail: e.detail }));
};

const state = (page, sel) => page.evaluate((sel) => {
  const lab = document.querySelector(sel);
  return {
    saved: lab?.view?.frame?.saved ?? null,
    restored: lab?.view?.info?.restored ?? null,
    text: lab?.shadowRoot.querySelector('.saved-run')?.textContent ?? '',
  };
}, sel);

// Paused, with no advance in flight (so no save starts), waits for the save being written if any
// (the task's `savedStatus` command answers once it has landed) and returns its status: the store
// then holds the newest save and nothing overwrites it before the reload.
const saveLanded = async (page, sel) => {
  const status = await page.evaluate((sel) => document.querySelector(sel).command('savedStatus', {}), sel);
  assert.ok(status.savedAt && !status.error, `no save landed: ${JSON.stringify(status)}`);
  return status;
};

// The lab the save in this browser holds, restored by the package in Node from the stored bytes:
// its table, history and pose (the step and episode counters), as the page's frame carries them,
// and when it was saved; and, to tell the two apart, the fresh lab its config would start instead.
const labState = (lab) => ({ qTable: Array.from(lab.qTable()), history: Array.from(lab.historySince(0)), pose: Array.from(lab.pose()) });
const savedLab = async (page, sel, task) => {
  const { bytes, savedAt, config } = await page.evaluate(async ([sel, task]) => {
    const { storeKey } = await import('/www/tasks/saved-run.js');
    const { loadSaves } = await import('/www/tasks/store.js');
    const lab = document.querySelector(sel);
    const [newest] = await loadSaves(storeKey(lab, task));
    return { bytes: Array.from(newest.value.snapshot), savedAt: newest.savedAt, config: lab.view.info.config };
  }, [sel, task]);
  const Lab = task === 'maze' ? MazeLab : LightSnakeLab;
  return { savedAt, saved: labState(Lab.restore(Uint8Array.from(bytes))), fresh: labState(new Lab(config)) };
};

// What the page shows of its lab: the first frame of a lab that has not run since it was built.
const shownLab = (page, sel) => page.evaluate((sel) => {
  const { frame } = document.querySelector(sel).view;
  return { qTable: Array.from(frame.qTable), history: Array.from(frame.history), pose: Array.from(frame.pose) };
}, sel);

for (const [task, embed] of [['maze', '/www/embed-example.html'], ['light-snake', '/www/embed-light-snake.html']]) {
  test(`the ${task} embed resumes its saved lab after a reload, and forgets it on request`, { timeout: 240000 }, async () => {
    const sel = `snake-lab[task=${task}]`;
    const { page, problems } = await openPage(embed, { initScript: [record, EVENT_NAMES] });
    await waitUntil('a save', async () => (await state(page, sel)).saved?.savedAt, { timeout: 120000, interval: 100 });
    // Paused once a save has landed: the table then is the saved one (no training since).
    await page.locator(sel).getByRole('button', { name: 'Pause' }).click();
    await page.waitForFunction((sel) => { const l = document.querySelector(sel); return !l.hasAttribute('running') && !l.inFlight; }, sel);
    const landed = await saveLanded(page, sel);
    assert.match((await state(page, sel)).text, /Saved in this browser \d+ s ago/);
    const { savedAt, saved, fresh } = await savedLab(page, sel, task);
    assert.equal(savedAt, landed.savedAt, 'the newest save in the store is not the one that landed');
    assert.notDeepEqual(saved, fresh, 'the save holds a fresh lab: the check below could not tell them apart');
    // The reload without `autoplay`, so that the restored lab shows the saved state before it
    // trains on (Train then resumes it).
    await page.route(`**${embed}`, async (route) => {
      const response = await route.fetch();
      await route.fulfill({ response, body: (await response.text()).replace(' autoplay', '') });
    });
    await page.reload();
    await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, sel);
    assert.equal((await state(page, sel)).restored, true, 'the saved lab did not come back');
    const shown = await shownLab(page, sel);
    assert.deepEqual(shown.qTable, saved.qTable, 'the restored table is not the saved one');
    assert.deepEqual(shown.history, saved.history, 'the restored history is not the saved one');
    assert.deepEqual(shown.pose, saved.pose, 'the restored pose and step count are not the saved ones');
    await page.locator(sel).getByRole('button', { name: 'Train', exact: true }).click();

    // Forget is offered once the resumed lab reports a save (it goes on training meanwhile).
    await page.waitForFunction((sel) => {
      const button = document.querySelector(sel).shadowRoot.querySelector('[data-act=forget-saved]');
      return button && !button.disabled;
    }, sel, { timeout: 120000 });
    await page.locator(sel).getByRole('button', { name: 'Pause' }).click();
    const events = await page.evaluate(() => window.labEvents);
    assert.deepEqual(events.filter((e) => e.type === 'ready').map((e) => e.detail.restored), [true]);
    await page.locator(sel).getByRole('button', { name: 'Forget saved run' }).click();
    await page.waitForFunction((sel) => document.querySelector(sel).view.frame?.saved?.forgotten, sel);
    await page.reload();
    await page.waitForFunction((sel) => document.querySelector(sel)?.view?.info, sel);
    assert.equal((await state(page, sel)).restored, false, 'a forgotten lab came back');
    assert.deepEqual(problems, []);
    await page.close();
  });
}

// In the page: reads (or, with `change`, rewrites) IndexedDB's `snakelab/saved` record `key`.
const idb = (page, key, change = null) => page.evaluate(async ([key, change]) => {
  const db = await new Promise((resolve, reject) => {
    const open = indexedDB.open('snakelab', 1);
    open.onsuccess = () => resolve(open.result);
    open.onerror = () => reject(open.error);
  });
  const run = (mode, act) => new Promise((resolve, reject) => {
    const tx = db.transaction('saved', mode);
    const request = act(tx.objectStore('saved'));
    tx.oncomplete = () => resolve(request.result);
    tx.onerror = () => reject(tx.error);
  });
  const value = await run('readonly', (s) => s.get(key));
  if (change === 'one digit in the state') {
    // The first digit past `"state":`, as a stray bit would change it.
    const bytes = value.snapshot;
    const at = new TextDecoder().decode(bytes).indexOf('"state":');
    let i = at + 8;
    while (bytes[i] < 0x30 || bytes[i] > 0x39) i += 1;
    bytes[i] = bytes[i] === 0x37 ? 0x33 : 0x37;
    await run('readwrite', (s) => s.put(value, key));
  }
  db.close();
  return change ? null : value;
}, [key, change]);

test('a maze whose newest save was damaged continues from the save before it, and says so', { timeout: 240000 }, async () => {
  const sel = 'snake-lab[task=maze]';
  const key = 'maze:/www/embed-example.html:0';
  const { page, problems } = await openPage('/www/embed-example.html');
  // Two saves, so the previous one is kept beside the newest.
  const first = await waitUntil('a save', async () => (await state(page, sel)).saved?.savedAt, { timeout: 120000, interval: 100 });
  await waitUntil('a second save', async () => ((await state(page, sel)).saved?.savedAt ?? first) > first, { timeout: 120000, interval: 100 });
  await page.locator(sel).getByRole('button', { name: 'Pause' }).click();
  await page.waitForFunction((sel) => { const l = document.querySelector(sel); return !l.hasAttribute('running') && !l.inFlight; }, sel);
  await saveLanded(page, sel);
  const pointer = await idb(page, key);
  assert.ok(pointer.previous?.record, `no previous save kept beside the newest: ${JSON.stringify(pointer)}`);
  assert.ok(await idb(page, pointer.previous.record), 'the previous save is not in the store');
  await idb(page, pointer.record, 'one digit in the state');

  await page.reload();
  await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame?.saved, sel);
  const shown = await page.evaluate((sel) => {
    const lab = document.querySelector(sel);
    return {
      restored: lab.view.info.restored,
      fallback: lab.view.frame.saved.fallback,
      line: lab.shadowRoot.querySelector('.saved-fallback').textContent,
      error: lab.shadowRoot.querySelector('.error').textContent,
    };
  }, sel);
  assert.equal(shown.restored, true, 'the previous save did not come back');
  assert.equal(shown.fallback?.savedAt, pointer.previous.savedAt, 'not restored from the previous save');
  assert.match(shown.fallback.refused, /snapshot: its content does not match its checksum/);
  assert.match(shown.line, /Continued from the save before the newest .*the newest save in this browser was refused \(snapshot: its content does not match its checksum/);
  assert.match(shown.error, /Continued from the save before the newest/);

  // The next save keeps the one restored from as the previous and drops the damaged one.
  await waitUntil('a save of the restored lab', async () => (await state(page, sel)).saved?.savedAt, { timeout: 120000, interval: 100 });
  await page.locator(sel).getByRole('button', { name: 'Pause' }).click();
  await page.waitForFunction((sel) => { const l = document.querySelector(sel); return !l.hasAttribute('running') && !l.inFlight; }, sel);
  const after = await waitUntil('the new pointer', async () => {
    const p = await idb(page, key);
    return p.record !== pointer.record ? p : null;
  });
  assert.equal(after.previous?.record, pointer.previous.record, 'the save restored from was not kept');
  assert.equal(await idb(page, pointer.record), undefined, 'the damaged save was kept');
  assert.deepEqual(problems, []);
  await page.close();
});
