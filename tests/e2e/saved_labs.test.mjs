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

// The lab the save in this browser holds, restored by the package in Node from the stored bytes:
// its table, history and pose (the step and episode counters), as the page's frame carries them;
// and, to tell the two apart, the fresh lab its config would start instead.
const labState = (lab) => ({ qTable: Array.from(lab.qTable()), history: Array.from(lab.historySince(0)), pose: Array.from(lab.pose()) });
const savedLab = async (page, sel, task) => {
  const { bytes, config } = await page.evaluate(async ([sel, task]) => {
    const { storeKey } = await import('/www/tasks/saved-run.js');
    const { loadSaved } = await import('/www/tasks/store.js');
    const lab = document.querySelector(sel);
    return { bytes: Array.from((await loadSaved(storeKey(lab, task))).value.snapshot), config: lab.view.info.config };
  }, [sel, task]);
  const Lab = task === 'maze' ? MazeLab : LightSnakeLab;
  return { saved: labState(Lab.restore(Uint8Array.from(bytes))), fresh: labState(new Lab(config)) };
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
    const savedAt = (await state(page, sel)).saved.savedAt;
    await waitUntil('no save pending', async () => {
      await page.waitForTimeout(300);
      return (await state(page, sel)).saved.savedAt === savedAt;
    });
    assert.match((await state(page, sel)).text, /Saved in this browser \d+ s ago/);
    const { saved, fresh } = await savedLab(page, sel, task);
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
