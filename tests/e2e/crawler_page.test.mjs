// The crawler lab works as a user sees it, in Debian's headless Chromium: the embed trains at
// full speed on its own, moving the chain in the side view and filling the learning curves,
// the Fig. 4 plots and the progress line (its frame intervals are bench/frames.mjs's to report,
// not gated on here); the learner menu's entries and labels come from Rust's
// menu; the policy saves, loads back after a reset (also by dropping the file on the lab)
// and drives the same greedy run; a bad budget is named.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { openPage, robotScreenshot, waitUntil } from './browser.mjs';

const LAB = 'snake-lab[task=crawler]';

const labState = (page) => page.evaluate((sel) => {
  const lab = document.querySelector(sel);
  const root = lab.shadowRoot;
  const error = root.querySelector('.error');
  return {
    steps: lab.view.frame?.totalSteps ?? 0,
    episodes: lab.view.returnChart.length,
    traced: lab.view.rewardChart.length,
    trace: lab.view.trace ? { steps: lab.view.trace.steps, distance: lab.view.trace.distance } : null,
    canvas: root.querySelector('canvas.side-view').toDataURL(),
    path: root.querySelector('canvas.path').toDataURL(),
    progress: root.querySelector('span.progress').textContent,
    stats: root.querySelector('.stats').textContent,
    error: error.hidden ? null : error.textContent,
    running: lab.hasAttribute('running'),
  };
}, LAB);

test('the embed trains at full speed, draws the chain, the curves and Fig. 4', { timeout: 120000 }, async () => {
  const { page, problems } = await openPage('/www/embed-crawler.html', { acceptDownloads: true });
  await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, LAB);
  const first = await labState(page);
  // Two finished episodes (400 steps) and a trace drawn since.
  await page.waitForFunction((sel) => document.querySelector(sel).view.returnChart.length >= 2, LAB, { timeout: 60000 });
  await page.waitForFunction((sel) => document.querySelector(sel).view.rewardChart.length === 100, LAB, { timeout: 20000 });
  // The side view redraws as it trains (its frame rate is bench/frames.mjs's to report), and the
  // policy has taken gradient steps past SAC's warm-up, so the policy saved below differs from
  // the fresh one a Reset builds on the same seed.
  const updates = (stats) => Number(/SAC: ([\d,]+) updates/.exec(stats)?.[1].replaceAll(',', '') ?? 0);
  const state = await waitUntil('the side view redraws and SAC updates', async () => {
    const now = await labState(page);
    return now.canvas !== first.canvas && now.steps >= 400 && updates(now.stats) > 0 ? now : null;
  }, { timeout: 90000 });
  assert.equal(state.running, true, 'autoplay did not start training');
  assert.ok(state.steps >= 400, `steps ${state.steps}`);
  assert.notEqual(state.canvas, first.canvas, 'the side view did not redraw');
  assert.equal(state.trace.steps, 100);
  assert.match(state.progress, /\/ 20,000 steps · (\d[\d,]* steps\/s · .* left|measuring)/);
  assert.match(state.stats, /SAC: [\d,]+ updates/);
  assert.equal(state.error, null);
  // The learner menu is Rust's (its entries and their labels), not a hand copy of it.
  const presets = await page.evaluate((sel) => [...document.querySelector(sel).shadowRoot.querySelectorAll('select[name=preset] option')].map((o) => o.text), LAB);
  assert.deepEqual(presets, [
    'SAC, browser default (lr 1e-3, (64, 64), 4-step returns, 1 update every step)',
    'CrossQ (lr 1e-3, actor (64, 64), critics (256, 256), 4-step returns, 1 update every step)',
    'SAC, paper (lr 7.3e-4, (256, 256), gSDE, 8 updates every 8 steps)',
  ]);
  await page.locator(LAB).screenshot({ path: 'test-results/crawler-training.png' });
  await robotScreenshot(page.locator(LAB), 'crawler');

  // Save, reset (a fresh policy), load the file back: the same greedy run.
  const lab = page.locator(LAB);
  await lab.getByRole('button', { name: 'Pause' }).click();
  // Paused, with no training request left in flight: the worker answers in order, so what is
  // asked from here on sees the last training step.
  await page.waitForFunction((sel) => { const l = document.querySelector(sel); return !l.hasAttribute('running') && !l.inFlight; }, LAB);
  // The greedy run of the policy as saved.
  const saved = await page.evaluate((sel) => document.querySelector(sel).view.lab.command('trace', { steps: 100 }), LAB);
  const [download] = await Promise.all([page.waitForEvent('download'), lab.getByRole('button', { name: 'Save policy (JSON)' }).click()]);
  const json = readFileSync(await download.path(), 'utf8');
  assert.match(json, /"task":\s*"crawler"/);
  await lab.getByRole('button', { name: 'Reset' }).click();
  await page.waitForFunction((sel) => document.querySelector(sel).view.frame.totalSteps === 0, LAB);
  await lab.locator('input[type=file]').setInputFiles({ name: 'policy.json', mimeType: 'application/json', buffer: Buffer.from(json) });
  await page.waitForFunction(([sel, d]) => document.querySelector(sel).view.trace?.distance === d, [LAB, saved.distance], { timeout: 20000 });

  // Dropping the file on the lab does the same, after another reset.
  await lab.getByRole('button', { name: 'Reset' }).click();
  await page.waitForFunction(([sel, d]) => document.querySelector(sel).view.trace && document.querySelector(sel).view.trace.distance !== d, [LAB, saved.distance], { timeout: 20000 });
  await page.evaluate(([sel, text]) => {
    const data = new DataTransfer();
    data.items.add(new File([text], 'policy.json', { type: 'application/json' }));
    document.querySelector(sel).shadowRoot.querySelector('.view').dispatchEvent(new DragEvent('drop', { dataTransfer: data, bubbles: true, cancelable: true }));
  }, [LAB, json]);
  await page.waitForFunction(([sel, d]) => document.querySelector(sel).view.trace?.distance === d, [LAB, saved.distance], { timeout: 20000 });

  // A bad budget is named and the lab kept.
  await lab.locator('input[name=budget]').fill('-5');
  await lab.getByRole('button', { name: 'Reset' }).click();
  await page.waitForFunction((sel) => !document.querySelector(sel).shadowRoot.querySelector('.error').hidden, LAB);
  assert.match((await labState(page)).error, /budget.*-5/);
  assert.deepEqual(problems, []);
  await page.close();
});
