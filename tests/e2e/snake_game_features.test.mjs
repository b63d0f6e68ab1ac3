// What DQN observes on the Snake game's page comes from Rust: the settings' "observes" menu offers
// every name `SnakeGameLab.dqnFeatures()` gives (the package's own list, read here in Node), each
// by the label Rust gives it; choosing "each move's outlook" (safe-moves) and training a
// small budget puts DQN in the race with its training note (episodes, steps, what it observes)
// under its board, and a short leaderboard's DQN row carries the same note.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { blankPage } from './browser.mjs';
import { SnakeGameLab } from '../../pkg/node.js';

const LAB = 'snake-lab[task=snake-game]';
const PAGE = '/www/test-snake-game-features.html';
// A board the settings turn into the race of DQN and one planner; the race plays fast so DQN's
// board finishes rounds while it trains.
const HTML = `<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>features</title></head>
<body><script type="module" src="./snake-lab.js"></script>
<snake-lab task="snake-game" board-size="8" agents="tabular-q,bfs" race-speed="100"></snake-lab></body></html>`;
const STEPS = 3000;

const menu = (page) => page.evaluate((sel) => [...document.querySelector(sel).shadowRoot.querySelector('select[name=dqn_features]').options]
  .map((o) => [o.value, o.textContent]), LAB);

const dqnCard = (page) => page.evaluate((sel) => {
  const root = document.querySelector(sel).shadowRoot;
  const card = [...root.querySelectorAll('.board-card')].find((c) => c.querySelector('.name').textContent === 'dqn');
  const error = root.querySelector('.error');
  return {
    names: [...root.querySelectorAll('.board-card .name')].map((n) => n.textContent),
    trained: card?.querySelector('.trained')?.textContent ?? null,
    error: error.hidden ? null : error.textContent,
  };
}, LAB);

test('the DQN menu offers every dqnFeatures() name; safe-moves trains and races with its training note', async () => {
  const features = SnakeGameLab.dqnFeatures();
  assert.ok(features.includes('safe-moves'), features.join(', '));
  const { page, problems, url } = await blankPage();
  await page.route(`**${PAGE}`, (route) => route.fulfill({ contentType: 'text/html', body: HTML }));
  await page.goto(url(PAGE));
  const lab = page.locator(LAB);
  await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, LAB);

  // Every name, in Rust's order (the default first, and chosen), each labelled.
  const options = await menu(page);
  assert.deepEqual(options.map(([value]) => value), features);
  const labels = Object.fromEntries(options);
  assert.equal(labels['state-features'], '11 state features');
  assert.equal(labels.grid, 'the full grid');
  assert.equal(labels['safe-moves'], 'each move’s outlook (safe moves)');
  assert.equal(await lab.locator('select[name=dqn_features]').inputValue(), features[0]);

  // As a user: tick DQN, choose what it observes, apply; train a small budget, pause.
  await lab.locator('summary', { hasText: 'Settings' }).click(); // beside Try this and You play
  await lab.locator('input[name=agent-dqn]').check();
  await lab.locator('select[name=dqn_features]').selectOption('safe-moves');
  await lab.getByRole('button', { name: 'Apply (restarts everything)' }).click();
  await page.waitForFunction((sel) => document.querySelector(sel).view.info?.racers.includes('dqn'), LAB);
  assert.equal(await page.evaluate((sel) => document.querySelector(sel).view.info.config.dqn_features, LAB), 'safe-moves');
  // The rebuilt lab's menu shows the lab's choice.
  assert.equal(await lab.locator('select[name=dqn_features]').inputValue(), 'safe-moves');
  assert.deepEqual((await menu(page)).map(([value]) => value), features);

  await lab.locator('select[data-act=speed]').selectOption({ label: 'as fast as it goes' });
  await lab.getByRole('button', { name: 'Train', exact: true }).click();
  // Until DQN's own count (its note in the frames) reaches the budget.
  await page.waitForFunction(([sel, n]) => Number(document.querySelector(sel).view.frame.learners.dqn?.note.match(/(\d+) steps/)?.[1] ?? 0) >= n,
    [LAB, STEPS], { timeout: 30000, polling: 50 });
  await lab.getByRole('button', { name: 'Pause', exact: true }).click();
  // The frame in flight when Pause was pressed still lands: wait for the note to settle.
  await page.waitForFunction((sel) => !document.querySelector(sel).inFlight, LAB);

  const card = await dqnCard(page);
  assert.equal(card.error, null);
  assert.deepEqual(card.names, ['tabular-q', 'bfs', 'dqn']);
  const note = card.trained.match(/^trained: (\d+) training episodes, (\d+) steps, observes safe-moves$/);
  assert.ok(note, `DQN's race card: ${card.trained}`);
  const steps = Number(note[2]);
  assert.ok(steps >= STEPS && steps < STEPS + 5000, `steps ${steps}`);
  assert.ok(Number(note[1]) > 0);

  // A short leaderboard: DQN's row names the same training.
  await lab.locator('input[name=games]').fill('20');
  await lab.getByRole('button', { name: 'Run leaderboard' }).click();
  await page.waitForFunction((sel) => /^done: 20 games/.test(document.querySelector(sel).shadowRoot.querySelector('.lb-status').textContent), LAB, { timeout: 20000 });
  const row = await page.evaluate((sel) => [...document.querySelector(sel).shadowRoot.querySelectorAll('table.leaderboard tbody tr')]
    .map((tr) => [...tr.cells].map((td) => td.textContent)).find((r) => r[1] === 'dqn'), LAB);
  assert.equal(`trained: ${row.at(-1)}`, card.trained);
  console.log(`DQN (safe-moves) after ${steps} steps: race card "${card.trained}"; 20-game leaderboard row ${row.join(' | ')}`);
  assert.deepEqual(problems, []);
  await page.close();
});
