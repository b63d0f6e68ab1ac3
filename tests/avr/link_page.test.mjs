// The robot link from the page, end to end without hardware: the light-snake and maze labs in
// headless Chromium connect ("Connect robot") to their link firmware running in simavr
// (simavr_link), through a navigator.serial stand-in whose streams reach the robot's
// pseudo-terminal over a local WebSocket bridge (serial-stand-in.mjs, serial-bridge.mjs: the test
// tree only). The page answers the robot's readings with the lab's greedy action, then uploads
// its table and the robot decides; every decision the robot reports must be the first best
// action of the lab's table for the state of its reading, in the state the lab gives that
// reading (the page's log and its CSV say the same). Takes the README's picture of the
// light-snake lab connected (target/screenshots/light-snake-robot-link.png, and a 390 px one
// into test-results/), and checks that a browser without Web Serial is told what to do instead.
//
//   SNAKELAB_LINK_PERTURB=table node --test tests/avr/link_page.test.mjs
//     the bridge negates the uploaded table on its way to the robot: the test must then fail.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { openPage, robotScreenshot, waitUntil } from '../e2e/browser.mjs';
import { EMBEDS } from '../e2e/pages.mjs';
import { startRobot } from './robot.mjs';
import { serialBridge } from './serial-bridge.mjs';
import { installSerialStandIn } from './serial-stand-in.mjs';

// Decisions checked per mode: the maze robot takes 0.6 s to turn and 1.2 s to cross a cell
// (link.ino), the light snake decides as fast as the link goes.
const DECISIONS = { 'light-snake': 150, maze: 10 };
const PERTURB = process.env.SNAKELAB_LINK_PERTURB === 'table';
const PANEL = 'details.robot-link';

// The page's view of the link: its log, status and the lab's table now.
const linkState = (page, sel) => page.evaluate((sel) => {
  const lab = document.querySelector(sel);
  const panel = lab.view.robot;
  return {
    records: panel.records,
    status: panel.status.textContent,
    problem: panel.problem.hidden ? null : panel.problem.textContent,
    rate: panel.rate(),
    table: Array.from(lab.view.frame.qTable),
    actions: lab.view.info.shape[1],
    openedWith: window.serialStandIn?.openedWith,
  };
}, sel);

// Every logged decision by `by` is the lab's: the robot's state is the lab's for the reading,
// its action the first best of the table's row for it (none when out of view).
function assertGreedy(state, by, decisions) {
  const mine = state.records.filter((r) => r.by === by);
  assert.ok(mine.length >= decisions, `${mine.length} decisions by the ${by}`);
  for (const r of mine) {
    const row = state.table.slice(r.robot_state * state.actions, (r.robot_state + 1) * state.actions);
    const best = r.robot_state < 0 ? -1 : row.reduce((b, v, a) => (v > row[b] ? a : b), 0);
    assert.equal(r.robot_state, r.lab_state, `reading ${r.seq}: the robot's state is the lab's`);
    assert.equal(r.robot_action, best, `reading ${r.seq} (state ${r.robot_state}, row ${row}): the ${by} decided ${r.robot_action}`);
    assert.ok(r.agrees, `reading ${r.seq} is shown as differing`);
  }
  return new Set(mine.map((r) => r.robot_state)).size;
}

for (const task of ['light-snake', 'maze']) {
  test(`the ${task} lab connects to its robot in simavr, which decides as the lab's greedy policy`, { timeout: 180000 }, async (t) => {
    const sel = `snake-lab[task=${task}]`;
    const robot = await startRobot(task, 7);
    const bridge = await serialBridge(robot.path, { perturb: PERTURB });
    try {
      const { page, problems } = await openPage(EMBEDS[task], { initScript: [installSerialStandIn, bridge.url], acceptDownloads: true });
      const lab = page.locator(sel);
      // Train a while at full speed, then pause: the table the robot is checked against stays put.
      await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, sel, { timeout: 60000 });
      await lab.locator('select[data-act=speed]').selectOption({ label: 'as fast as it goes' });
      await lab.locator('button[data-act=train]').click();
      await page.waitForFunction(([sel, task]) => {
        const view = document.querySelector(sel).view;
        return task === 'maze' ? view.lengthChart.length >= 40 : view.trials >= 8;
      }, [sel, task], { timeout: 60000 });
      await lab.locator('button[data-act=pause]').click();
      await page.waitForFunction((sel) => !document.querySelector(sel).hasAttribute('running'), sel);

      const panel = lab.locator(PANEL);
      await panel.locator('summary').click();
      await panel.locator('select[name=robot-period]').selectOption({ value: '0' });
      await panel.getByRole('button', { name: 'Connect robot' }).click();
      await waitUntil('the page decides for the robot', async () => (await linkState(page, sel)).status.includes('page decides'));
      const byPage = await waitUntil(`${DECISIONS[task]} decisions by the page`, async () => {
        const s = await linkState(page, sel);
        return s.records.filter((r) => r.by === 'page').length >= DECISIONS[task] && s;
      }, { timeout: 60000 });
      assert.deepEqual(byPage.openedWith, { baudRate: 115200, dataBits: 8, parity: 'none', stopBits: 1 });
      const statesByPage = assertGreedy(byPage, 'page', DECISIONS[task]);
      if (task === 'light-snake') {
        await page.waitForTimeout(300); // the log redrawn
        await robotScreenshot(lab, 'light-snake-robot-link');
      }

      await panel.getByRole('button', { name: 'Upload to robot' }).click();
      await waitUntil('the robot decides', async () => (await linkState(page, sel)).status.includes('robot decides'), { timeout: 30000 });
      const byRobot = await waitUntil(`${DECISIONS[task]} decisions by the robot`, async () => {
        const s = await linkState(page, sel);
        return s.records.filter((r) => r.by === 'robot').length >= DECISIONS[task] && s;
      }, { timeout: 60000 });
      const statesByRobot = assertGreedy(byRobot, 'robot', DECISIONS[task]);
      assert.ok(Math.min(statesByPage, statesByRobot) >= (task === 'maze' ? 4 : 6), `states visited: ${statesByPage}, ${statesByRobot}`);
      t.diagnostic(`${task} in Chromium: page decides ${byPage.rate.toFixed(1)} decisions/s, robot decides ${byRobot.rate.toFixed(1)} decisions/s (wall clock, Web Serial stand-in over a WebSocket)`);

      // The log as CSV: a row per decision, the columns the panel names.
      const download = page.waitForEvent('download');
      await panel.getByRole('button', { name: 'Download robot CSV' }).click();
      const csv = readFileSync(await (await download).path(), 'utf8').trim().split('\n');
      assert.equal(csv[0].split(',').slice(0, 3).join(','), 'ms,seq,by');
      assert.ok(csv.length - 1 >= 2 * DECISIONS[task], `${csv.length - 1} CSV rows`);

      if (task === 'light-snake') {
        await page.setViewportSize({ width: 390, height: 900 });
        await page.waitForTimeout(300);
        const width = await page.evaluate(() => document.documentElement.scrollWidth);
        assert.ok(width <= 390, `the page scrolls sideways at 390 px: ${width} px wide`);
        // The log is redrawn every decision; it scrolls in its own box, so the panel keeps its
        // size (a line more of status text now and then, as a count gains a digit).
        const sizes = await panel.evaluate((box) => new Promise((resolve) => {
          const seen = new Set();
          const sample = (frames) => {
            const r = box.getBoundingClientRect();
            seen.add(`${r.width}x${r.height}`);
            if (frames > 1) requestAnimationFrame(() => sample(frames - 1)); else resolve([...seen]);
          };
          sample(120);
        }));
        assert.ok(sizes.length <= 2, `the panel changes size while the robot decides: ${sizes.join(', ')} px`);
        // At hundreds of redraws a second a loaded machine may never give the frame an element
        // screenshot waits for: the picture is taken at the paper's pace.
        await panel.locator('select[name=robot-period]').selectOption({ value: '2500' });
        await page.waitForTimeout(500);
        await panel.screenshot({ path: 'test-results/light-snake-robot-link-390.png' });
      }
      await panel.getByRole('button', { name: 'Disconnect' }).click();
      await waitUntil('disconnected', async () => (await linkState(page, sel)).status.startsWith('disconnected'));
      assert.equal((await linkState(page, sel)).problem, null);
      assert.deepEqual(problems, []);
      await page.close();
    } finally {
      await bridge.close();
      await robot.stop().catch(() => {});
    }
  });
}

test('a browser without Web Serial is told why, and to export C instead', async () => {
  const { page, problems } = await openPage(EMBEDS['light-snake'], {
    initScript: [() => { delete Navigator.prototype.serial; }],
  });
  const panel = page.locator(`snake-lab[task=light-snake] ${PANEL}`);
  await panel.locator('summary').click();
  const text = await panel.locator('.robot-unsupported').textContent();
  assert.match(text, /no Web Serial/);
  assert.match(text, /Export C header \(Arduino\)/);
  assert.equal(await panel.getByRole('button', { name: 'Connect robot' }).count(), 0);
  assert.deepEqual(problems, []);
  await page.close();
});
