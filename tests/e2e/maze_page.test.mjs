// The demo page works as a user sees it, in Debian's headless Chromium: pressing Train makes
// the plots, the Q-table and the canvas change, with no console errors; a bad setting shows its
// message and keeps the lab; and the one-tag embed example trains on its own.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, robotScreenshot } from './browser.mjs';
import { animationFrames, assertDrawsWhileTraining, drawsWhileTraining } from './frames.mjs';
import { MazeLab } from '../../pkg/node.js';

// State of the first lab on the page, read through its shadow root.
const labState = (page, selector = 'snake-lab') => page.evaluate((sel) => {
  const lab = document.querySelector(sel);
  const root = lab.shadowRoot;
  const canvas = root.querySelector('canvas.maze');
  return {
    episodes: lab.view?.lengthChart?.length ?? 0,
    table: [...root.querySelectorAll('table.qtable td')].map((td) => td.textContent).join('|'),
    canvas: canvas ? canvas.toDataURL() : '',
    error: root.querySelector('.error').hidden ? null : root.querySelector('.error').textContent,
    stats: root.querySelector('.stats')?.textContent ?? '',
    frames: lab.frameStats(),
    running: lab.hasAttribute('running'),
  };
}, selector);

// The robot's pose and step and episode counters as the worker last sent them.
const pose = () => Array.from(document.querySelector('snake-lab').view.frame.pose);

test('Train changes the plots, the Q-table and the canvas, with no console errors', async () => {
  const { page, problems } = await openPage('/');
  await page.waitForFunction(() => document.querySelector('snake-lab')?.shadowRoot?.querySelectorAll('table.qtable td').length === 32);
  const before = await labState(page);
  assert.equal(before.episodes, 0);
  await page.locator('snake-lab[task=maze]').locator('select[data-act=speed]').selectOption({ label: 'as fast as it goes' });
  await page.locator('snake-lab[task=maze]').getByRole('button', { name: 'Train', exact: true }).click();
  await page.waitForFunction(() => document.querySelector("snake-lab").view.lengthChart.length >= 20, null, { timeout: 60000 });
  // Slow down so the trail is visible in the screenshot: 40 frames drawn at 30 steps/s, each with
  // its steps and paced by the page's animation frames (it keeps drawing while it trains).
  await page.locator('snake-lab[task=maze]').locator('select[data-act=speed]').selectOption({ label: '30 steps/s' });
  const drawing = await drawsWhileTraining(page, 'snake-lab[task=maze]', 40);
  assertDrawsWhileTraining(drawing, 'the maze at 30 steps/s');
  const afterTrain = await labState(page);
  assert.ok(afterTrain.episodes >= 20, `episodes plotted: ${afterTrain.episodes}`);
  assert.notEqual(afterTrain.table, before.table, 'Q-table did not change');
  assert.notEqual(afterTrain.canvas, before.canvas, 'canvas did not redraw');
  assert.equal(afterTrain.error, null);
  console.log(`frame intervals while training (reported, not gated): ${JSON.stringify(afterTrain.frames)}; the last ${drawing.steps.length} frames drawn over ${drawing.at.at(-1) - drawing.at[0]} animation frames`);
  await page.screenshot({ path: 'test-results/maze-page.png', fullPage: true });
  await robotScreenshot(page.locator('snake-lab[task=maze]'), 'maze');

  // Pause stops training: once no request is in flight, neither the robot nor the episode
  // counter moves over the next 60 animation frames (about 30 steps at 30 steps/s if it ran on).
  await page.locator('snake-lab[task=maze]').getByRole('button', { name: 'Pause' }).click();
  await page.waitForFunction(() => { const l = document.querySelector('snake-lab'); return !l.hasAttribute('running') && !l.inFlight; });
  const paused = await page.evaluate(pose);
  await animationFrames(page, 60);
  assert.deepEqual(await page.evaluate(pose), paused, 'still training after Pause');

  // The learned table drives the rapier2d robot; the page plays its trajectory back. Where it
  // gets depends on the table the page learned (how far it trained is the clock's): the same
  // table deployed by the package in Node says which verdict, in how many actions.
  const { config, table } = await page.evaluate(async () => {
    const lab = document.querySelector('snake-lab');
    return { config: lab.view.info.config, table: await lab.command('exportJson') };
  });
  const replica = new MazeLab(config);
  replica.importJson(table);
  const run = replica.deployPhysics(300);
  const verdict = `${run.reached_goal ? 'reached' : 'did not reach'} the goal in ${run.actions.length} actions, ${run.simulated_seconds.toFixed(1)} simulated s`;
  await page.locator('snake-lab[task=maze]').getByRole('button', { name: 'Deploy on the physics robot' }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab').shadowRoot.querySelector('.deploy').textContent !== '');
  const deployText = await page.evaluate(() => document.querySelector('snake-lab').shadowRoot.querySelector('.deploy').textContent);
  assert.equal(deployText, `physics robot (rapier2d, ray-cast sensors at 30 cm): ${verdict}`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a bad setting shows its message and the lab keeps what it learned', async () => {
  const { page, problems } = await openPage('/');
  await page.waitForFunction(() => document.querySelector('snake-lab')?.shadowRoot?.querySelectorAll('table.qtable td').length === 32);
  const lab = page.locator('snake-lab[task=maze]');
  await lab.getByRole('button', { name: 'Step', exact: true }).click();
  await lab.getByRole('button', { name: 'Step', exact: true }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab').shadowRoot.querySelector('.stats').textContent.includes('step 2'));
  await lab.locator('summary', { hasText: 'Settings' }).click(); // beside the robot link's
  await lab.locator('input[name=learning_rate]').fill('-1');
  await lab.getByRole('button', { name: 'Apply (restarts learning)' }).click();
  await page.waitForFunction(() => !document.querySelector('snake-lab').shadowRoot.querySelector('.error').hidden);
  const state = await labState(page);
  assert.match(state.error, /learning_rate.*must be in \[0, 1\], got -1/);
  assert.match(state.stats, /step 2/, 'the old lab was replaced');
  // The printed maze explains why it cannot be used.
  await lab.locator('input[name=learning_rate]').fill('0.05');
  await lab.locator('select[name=maze]').selectOption('paper-printed');
  await lab.getByRole('button', { name: 'Apply (restarts learning)' }).click();
  await page.waitForFunction(() => /not reachable/.test(document.querySelector('snake-lab').shadowRoot.querySelector('.error').textContent));
  assert.match((await labState(page)).error, /opening any one of the wall cells .*\(13,11\)/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the one-tag embed example trains on its own', async () => {
  const { page, problems } = await openPage('/www/embed-example.html');
  await page.waitForFunction(() => (document.querySelector('snake-lab')?.view?.lengthChart?.length ?? 0) >= 3, null, { timeout: 60000 });
  const state = await labState(page);
  assert.equal(state.running, true);
  assert.equal(state.error, null);
  await page.screenshot({ path: 'test-results/embed-example.png', fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

test('`max-steps` sets the episode limit; the old `max_steps` still does, with a deprecation warning', async () => {
  const { page, problems } = await openPage('/www/embed-example.html');
  const warnings = [];
  page.on('console', (m) => { if (m.type() === 'warning') warnings.push(m.text()); });
  // The effective episode limit of a new maze lab with these attributes.
  const maxSteps = (attributes) => page.evaluate(async (attrs) => {
    const lab = document.createElement('snake-lab');
    for (const [name, value] of Object.entries(attrs)) lab.setAttribute(name, value);
    document.body.prepend(lab);
    while (!lab.view?.info) await new Promise((resolve) => setTimeout(resolve, 50));
    return lab.view.info.config.max_steps;
  }, { task: 'maze', ...attributes });
  const fallback = await maxSteps({});
  assert.notEqual(fallback, 57);
  assert.equal(await maxSteps({ 'max-steps': '57' }), 57);
  assert.deepEqual(warnings, []);
  assert.equal(await maxSteps({ max_steps: '58' }), 58);
  assert.deepEqual(warnings, ['<snake-lab task="maze">: the `max_steps` attribute is deprecated; use `max-steps`.']);
  assert.equal(await maxSteps({ 'max-steps': '59', max_steps: '58' }), 59);
  assert.deepEqual(problems, []);
  await page.close();
});
