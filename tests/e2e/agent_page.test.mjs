// Your own agent in the lab (www/embed-agent.html): the 30-line JS Q-learner learns the maze
// (its greedy route ends far shorter than the untrained one's, same lab and seed), the
// hand-written crawler gait drives the crawler on the lab's canvas, and a bug in a student's
// agent shows in the lab with its message and line while the lab lives on.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage } from './browser.mjs';

const lab = (page, id) => page.locator(`snake-lab#${id}`);
const errorText = (page, id) => page.evaluate((sel) => {
  const e = document.querySelector(sel).shadowRoot.querySelector('.error');
  return e.hidden ? null : e.textContent;
}, `snake-lab#${id}`);
const greedyRun = (page) => page.evaluate(() => document.querySelector('snake-lab#maze').view.frame?.lastGreedy ?? null);

test('the JS Q-learning agent learns the maze: its greedy route ends far shorter than untrained', async () => {
  const { page, problems } = await openPage('/www/embed-agent.html');
  await page.waitForFunction(() => document.querySelector('snake-lab#maze')?.view?.info?.agent);
  const maze = lab(page, 'maze');
  await maze.locator('select[data-act=speed]').selectOption({ label: 'as fast as it goes' });

  // Untrained: the greedy policy of an all-zero table.
  await maze.locator('input[data-act=greedy]').check();
  await maze.getByRole('button', { name: 'Train', exact: true }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab#maze').view.frame?.lastGreedy, null, { timeout: 60000 });
  const untrained = await greedyRun(page);
  await maze.getByRole('button', { name: 'Pause' }).click();

  // Exactly 100,000 training steps, through the element's own advance (what its clock and Step
  // call), so that the agent, which explores from a seeded generator, learns the same table on
  // every run however fast the machine: one run, no retries. (Its greedy policy on three wall
  // sensors and the last action does not settle for good: replayed in Node, it reaches the goal
  // after 50,000, 100,000 and 200,000 steps and loops after 30,000, 75,000 and 150,000.)
  await page.waitForFunction(() => { const l = document.querySelector('snake-lab#maze'); return !l.hasAttribute('running') && !l.inFlight; });
  await maze.locator('input[data-act=greedy]').uncheck();
  await page.evaluate(async (steps) => {
    const lab = document.querySelector('snake-lab#maze');
    const end = lab.stepsDone + steps;
    while (lab.stepsDone < end) await lab.advance(end - lab.stepsDone);
  }, 100000);
  const episodes = await page.evaluate(() => document.querySelector('snake-lab#maze').view.lengthChart.length);
  await maze.locator('input[data-act=greedy]').check();
  await maze.getByRole('button', { name: 'Train', exact: true }).click();
  // The untrained run did not arrive, so an arrival is this greedy policy's.
  await page.waitForFunction(() => document.querySelector('snake-lab#maze').view.frame?.lastGreedy?.terminated, null, { timeout: 60000 })
    .catch((err) => { throw new Error(`after ${episodes} training episodes the greedy policy did not reach the goal in 60 s: ${err.message}`); });
  const trained = await greedyRun(page);
  await maze.getByRole('button', { name: 'Pause' }).click();
  console.log(`greedy route: untrained ${JSON.stringify(untrained)}, trained after ${episodes} episodes ${JSON.stringify(trained)}`);
  assert.ok(!untrained.terminated, 'the untrained greedy policy already reached the goal');
  assert.ok(trained.terminated, `after ${episodes} training episodes the greedy policy does not reach the goal: ${JSON.stringify(trained)}`);
  assert.ok(trained.steps * 5 <= untrained.steps, `trained route ${trained.steps} steps is not far shorter than untrained ${untrained.steps}`);

  // The lab's own Q-table view shows the agent's table (its values() export).
  const table = await page.evaluate(() => Array.from(document.querySelector('snake-lab#maze').view.frame.qTable));
  assert.ok(table.some((v) => v !== 0), 'the Q-table view shows no values');
  assert.equal(await errorText(page, 'maze'), null);
  await page.screenshot({ path: 'test-results/agent-page.png', fullPage: true });
  assert.deepEqual(problems, []);
});

test('the hand-written crawler gait drives the crawler on the lab canvas', async () => {
  const { page, problems } = await openPage('/www/embed-agent.html');
  await page.locator('snake-lab#crawler').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => document.querySelector('snake-lab#crawler')?.view?.info?.agent);
  const crawler = lab(page, 'crawler');
  const pose = () => page.evaluate(() => Array.from(document.querySelector('snake-lab#crawler').view.frame.pose));
  const before = await pose();
  await crawler.locator('select[data-act=speed]').selectOption({ index: 0 });
  await crawler.getByRole('button', { name: 'Train', exact: true }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab#crawler').view.frame.totalSteps >= 30, null, { timeout: 60000 });
  await crawler.getByRole('button', { name: 'Pause' }).click();
  const after = await pose();
  assert.notDeepEqual(after, before, 'the crawler did not move');
  const distance = await page.evaluate(() => document.querySelector('snake-lab#crawler').view.frame.distance);
  assert.ok(distance > 1, `the gait went ${distance} m, not forward`);
  const stats = await page.evaluate(() => document.querySelector('snake-lab#crawler').shadowRoot.querySelector('.stats').textContent);
  assert.match(stats, /your agent: crawler-gait\.js/);
  assert.equal(await errorText(page, 'crawler'), null);
  await page.screenshot({ path: 'test-results/agent-crawler.png', fullPage: true });
  assert.deepEqual(problems, []);
});

test("a bug in the student's agent shows in the lab with its message and line, and the lab lives on", async () => {
  const { page } = await openPage('/www/embed-agent.html');
  await page.evaluate(() => document.body.insertAdjacentHTML('beforeend',
    '<snake-lab id="broken" task="maze" agent="../tests/e2e/agents/broken-agent.js"></snake-lab>'
    + '<snake-lab id="noact" task="maze" agent="../tests/e2e/agents/no-act.js"></snake-lab>'));
  await page.locator('snake-lab#broken').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => document.querySelector('snake-lab#broken')?.view?.info?.agent);
  const broken = lab(page, 'broken');
  await broken.getByRole('button', { name: 'Train', exact: true }).click();
  await page.waitForFunction(() => !document.querySelector('snake-lab#broken').shadowRoot.querySelector('.error').hidden, null, { timeout: 30000 });
  const message = await errorText(page, 'broken');
  assert.match(message, /your agent's act\(\) threw: .*null.*\(broken-agent\.js line 5, column \d+\)/);
  // The lab lives on: the same worker (no restart offered), the robot never past the bug, and
  // Step runs into the same bug again rather than a dead lab.
  assert.doesNotMatch(message, /worker stopped/);
  const steps = await page.evaluate(() => document.querySelector('snake-lab#broken').view.pose.steps);
  assert.ok(steps <= 4, `the robot went past the bug: ${steps} steps`);
  await page.evaluate(() => { document.querySelector('snake-lab#broken').shadowRoot.querySelector('.error').hidden = true; });
  await broken.getByRole('button', { name: 'Step', exact: true }).click();
  await page.waitForFunction(() => !document.querySelector('snake-lab#broken').shadowRoot.querySelector('.error').hidden);
  assert.match(await errorText(page, 'broken'), /broken-agent\.js line 5/);
  await broken.getByRole('button', { name: 'Reset' }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab#broken').view.pose?.steps === 0);
  // A module without act() says so when the lab starts.
  await page.locator('snake-lab#noact').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => !document.querySelector('snake-lab#noact').shadowRoot.querySelector('.error').hidden, null, { timeout: 30000 });
  assert.match(await errorText(page, 'noact'), /no-act\.js must export a function act\(obs, info\)/);
  // The other labs on the page still train.
  const maze = lab(page, 'maze');
  await maze.getByRole('button', { name: 'Train', exact: true }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab#maze').view.lengthChart.length >= 1, null, { timeout: 60000 });
});
