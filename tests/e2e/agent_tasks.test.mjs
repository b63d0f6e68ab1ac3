// Your own agent in the light snake and Snake-game labs (www/embed-agent.html): the hand-written
// light follower runs trials in both arenas on the lab's canvas and charts, the greedy Snake
// player races on a board and on the endless map, the JS Q-learner learns the Snake game (its
// greedy evaluation far above its untrained self's, on the same seeds), and a bug in a student's
// agent shows in either lab with its message and line while the lab lives on.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage } from './browser.mjs';

const lab = (page, id) => page.locator(`snake-lab#${id}`);
const view = (page, id, read) => page.evaluate(([sel, body]) => new Function('view', `return (${body})`)(document.querySelector(sel).view), [`snake-lab#${id}`, read]);
const errorText = (page, id) => page.evaluate((sel) => {
  const e = document.querySelector(sel).shadowRoot.querySelector('.error');
  return e.hidden ? null : e.textContent;
}, `snake-lab#${id}`);
const started = (page, id) => page.waitForFunction((sel) => document.querySelector(sel)?.view?.info?.agent, `snake-lab#${id}`, { timeout: 60000 });
const train = (page, id) => lab(page, id).getByRole('button', { name: 'Train', exact: true }).click();
const pause = (page, id) => lab(page, id).getByRole('button', { name: 'Pause', exact: true }).click();

test('the hand-written light follower runs trials in the empty and the peg arena', async () => {
  const { page, problems } = await openPage('/www/embed-agent.html');
  for (const [id, arena] of [['light', 'empty'], ['light-pegs', 'pegs']]) {
    await lab(page, id).scrollIntoViewIfNeeded();
    await started(page, id);
    assert.equal(await view(page, id, 'view.info.config.env.arena'), arena);
    const before = await view(page, id, 'Array.from(view.frame?.pose ?? [])');
    await lab(page, id).locator('select[data-act=speed]').selectOption({ label: 'as fast as it goes' });
    await train(page, id);
    await page.waitForFunction((sel) => document.querySelector(sel).view.trials >= 2, `snake-lab#${id}`, { timeout: 120000 });
    await pause(page, id);
    const last = await view(page, id, 'view.lastTrial');
    const chart = await view(page, id, 'view.rewardChart.length');
    const stats = await page.evaluate((sel) => document.querySelector(sel).shadowRoot.querySelector('.stats').textContent, `snake-lab#${id}`);
    console.log(`light follower, ${arena} arena: last trial ${JSON.stringify(last)}`);
    assert.equal(last.arena, arena);
    assert.ok(last.decisions >= 1 && last.seconds > 0, `trial ${JSON.stringify(last)}`);
    assert.ok(chart >= 2, `the reward chart has ${chart} trials`);
    assert.notDeepEqual(await view(page, id, 'Array.from(view.frame.pose)'), before, 'the snake did not move');
    assert.match(stats, /your agent: light-follower\.js/);
    // The state-transition graph of its arena counts its decisions; the other arena's is empty.
    const visits = await view(page, id, `[view.graphs.empty.visits, view.graphs.pegs.visits].map((v) => v.reduce((a, b) => a + b, 0))`);
    assert.deepEqual(visits.map((v) => v > 0), [arena === 'empty', arena === 'pegs'], `graph visits ${visits}`);
    await lab(page, id).screenshot({ path: `test-results/agent-${id}.png` });
    // The follower circles the light: its trials end by the time limit with reward, not by a penalty.
    assert.ok(last.total_reward > 0, `the follower's trial earned ${last.total_reward}`);
    assert.equal(await errorText(page, id), null);
  }
  await page.screenshot({ path: 'test-results/agent-light-snake.png', fullPage: true });
  assert.deepEqual(problems, []);
});

test('the greedy Snake player races on a board and on the endless map', async () => {
  const { page, problems } = await openPage('/www/embed-agent.html');
  for (const [id, map] of [['snake-greedy', 'board'], ['snake-endless', 'endless']]) {
    await lab(page, id).scrollIntoViewIfNeeded();
    await started(page, id);
    assert.ok(await view(page, id, `'${map}' in view.info.config.map`), `${id} does not run on the ${map}`);
    // The race board plays the agent greedily at its own clock: wait for two finished rounds.
    await page.waitForFunction((sel) => document.querySelector(sel).view.frame?.standings?.[0]?.games >= 2, `snake-lab#${id}`, { timeout: 120000 });
    const standing = await view(page, id, 'view.frame.standings[0]');
    console.log(`greedy Snake player, ${map}: ${JSON.stringify(standing)}`);
    assert.equal(standing.name, 'snake-greedy.js');
    // Better than going straight into a wall (length 2 at the start, as untrained Q's greedy play).
    assert.ok(standing.length.mean > 4, `mean length ${standing.length.mean}`);
    assert.equal(await errorText(page, id), null);
  }
  await page.screenshot({ path: 'test-results/agent-snake.png', fullPage: true });
  assert.deepEqual(problems, []);
});

test('the JS Q-learning agent learns the Snake game: its greedy evaluation far above untrained', async () => {
  const { page, problems } = await openPage('/www/embed-agent.html');
  const id = 'snake-q';
  await lab(page, id).scrollIntoViewIfNeeded();
  await started(page, id);
  await train(page, id);
  // Evaluations every 100 training games on the same seeds; the first before any training.
  await page.waitForFunction((sel) => document.querySelector(sel).view.lengthChart.data[2].filter((v) => v != null).length >= 12, `snake-lab#${id}`, { timeout: 240000 });
  await pause(page, id);
  const evals = await view(page, id, 'view.lengthChart.data[2].filter((v) => v != null)');
  console.log(`Snake Q-learning greedy evaluations (mean length of 100 games, every 100 training games): ${evals.map((v) => v.toFixed(2)).join(', ')}`);
  const [untrained, trained] = [evals[0], evals[evals.length - 1]];
  assert.ok(untrained < 3, `the untrained greedy policy already reached length ${untrained}`);
  assert.ok(trained >= 3 * untrained, `trained greedy length ${trained} is not far above untrained ${untrained}`);
  const q = await view(page, id, 'Array.from(view.frame.learners["snake-q-learning.js"].q)');
  assert.equal(q.length, 5, 'the Q-value view shows no values of the agent');
  assert.equal(await errorText(page, id), null);
  assert.deepEqual(problems, []);
});

test("a bug in the student's agent shows in the light-snake and Snake-game labs, and they live on", async () => {
  const { page } = await openPage('/www/embed-agent.html');
  await page.evaluate(() => document.body.insertAdjacentHTML('beforeend',
    '<snake-lab id="broken-light" task="light-snake" agent="../tests/e2e/agents/broken-agent.js"></snake-lab>'
    + '<snake-lab id="broken-snake" task="snake-game" agent="../tests/e2e/agents/broken-agent.js" race-speed="0"></snake-lab>'));
  for (const id of ['broken-light', 'broken-snake']) {
    await lab(page, id).scrollIntoViewIfNeeded();
    await started(page, id);
    await train(page, id);
    await page.waitForFunction((sel) => !document.querySelector(sel).shadowRoot.querySelector('.error').hidden, `snake-lab#${id}`, { timeout: 30000 });
    const message = await errorText(page, id);
    assert.match(message, /your agent's act\(\) threw: .*null.*\(broken-agent\.js line 5, column \d+\)/);
    assert.doesNotMatch(message, /worker stopped/);
    // Step runs into the same bug again rather than a dead lab.
    await page.evaluate((sel) => { document.querySelector(sel).shadowRoot.querySelector('.error').hidden = true; }, `snake-lab#${id}`);
    await lab(page, id).getByRole('button', { name: 'Step', exact: true }).click();
    await page.waitForFunction((sel) => !document.querySelector(sel).shadowRoot.querySelector('.error').hidden, `snake-lab#${id}`);
    assert.match(await errorText(page, id), /broken-agent\.js line 5/);
  }
});
