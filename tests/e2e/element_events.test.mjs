// The <snake-lab> element as a teaching page's script meets it (www/embed-events.html): its
// events arrive in order with the figures the lab computed, changing an attribute applies at once
// (`seed` re-seeds the lab), a misspelled attribute is warned about naming the closest known one,
// an invalid value shows its error, and play() / pause() / step() / reset() work.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, waitUntil } from './browser.mjs';
import { EVENT_NAMES } from '../../www/events.js';

// Opens `path` with every lab event recorded on `document` (so they must bubble and be composed)
// from before the page's own scripts run, and every console warning.
async function openRecorded(path) {
  const record = (names) => {
    window.labEvents = [];
    for (const type of names) {
      document.addEventListener(type, (e) => {
        if (!(e instanceof CustomEvent)) return;
        window.labEvents.push({ type, detail: e.detail, bubbles: e.bubbles, composed: e.composed, target: e.target.id });
      });
    }
  };
  const opened = await openPage(path, { initScript: [record, EVENT_NAMES] });
  const warnings = [];
  opened.page.on('console', (m) => { if (m.type() === 'warning') warnings.push(m.text()); });
  return { ...opened, warnings };
}

const events = (page, type) => page.evaluate((t) => window.labEvents.filter((e) => !t || e.type === t), type);

// The same lab rebuilt in the page from the effective config a `ready` event carried, trained
// until it has `episodes` episodes: the figures the events must match.
const replay = (page, config, episodes) => page.evaluate(async ({ config, episodes }) => {
  const { default: init, MazeLab } = await import('/pkg/snakelab.js');
  await init();
  const lab = new MazeLab(config);
  const { history } = MazeLab.layout();
  while (lab.historySince(0).length < episodes * history.length) lab.advance(997, false);
  const flat = lab.historySince(0);
  const rows = [];
  for (let i = 0; i < episodes; i++) {
    const at = (name) => flat[i * history.length + history.fields[name]];
    rows.push({ episode: at('episode'), steps: at('steps'), reward: at('reward'), reachedGoal: at('reached_goal') === 1, epsilon: at('epsilon') });
  }
  lab.free();
  return rows;
}, { config, episodes });

test('ready, then every episode in order with the lab\'s figures, and the goal right after its episode', async () => {
  const { page, problems } = await openRecorded('/www/embed-events.html');
  await waitUntil('30 episodes', async () => (await events(page, 'episode')).length >= 30, { timeout: 60000 });
  await page.evaluate(() => document.getElementById('lab').pause());
  const seen = await events(page);

  assert.equal(seen[0].type, 'ready');
  assert.equal(seen[0].detail.task, 'maze');
  assert.equal(seen[0].detail.config.seed, 3);
  assert.equal(seen[0].detail.config.learning.epsilon.start, 1, 'preset paper-explore-first');
  for (const e of seen) {
    assert.ok(e.bubbles && e.composed, `${e.type} must bubble and be composed`);
    assert.equal(e.target, 'lab');
  }

  const episodes = seen.filter((e) => e.type === 'episode').map((e) => e.detail);
  assert.deepEqual(episodes.map((e) => e.episode), episodes.map((_, i) => i + 1), 'episodes out of order or missing');
  const expected = await replay(page, seen[0].detail.config, episodes.length);
  assert.deepEqual(episodes.map(({ task, ...figures }) => figures), expected);

  // Every goal follows its own episode's event, and only episodes that reached it have one.
  const goals = seen.map((e, i) => [e, i]).filter(([e]) => e.type === 'goal');
  assert.equal(goals.length, episodes.filter((e) => e.reachedGoal).length);
  assert.ok(goals.length > 0, 'no episode reached the goal');
  for (const [goal, i] of goals) {
    assert.equal(seen[i - 1].type, 'episode');
    assert.deepEqual(goal.detail, { task: 'maze', episode: seen[i - 1].detail.episode, steps: seen[i - 1].detail.steps });
  }
  const first = goals[0][0].detail;
  const news = await page.locator('#news').textContent();
  assert.equal(news, `Your robot found the exit after ${first.episode} episode${first.episode > 1 ? 's' : ''} (${first.steps} steps that time).`);
  await page.screenshot({ path: 'test-results/embed-events.png', fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

test('changing the seed attribute re-seeds the lab: a new ready, and episodes from 1 as a fresh lab of that seed', async () => {
  const { page, problems } = await openRecorded('/www/embed-events.html');
  await waitUntil('5 episodes', async () => (await events(page, 'episode')).length >= 5, { timeout: 60000 });
  const before = await events(page, 'episode');
  // While it trains: an advance already in flight may still report the old lab's episodes.
  await page.evaluate(() => { window.labEvents.length = 0; document.getElementById('lab').setAttribute('seed', '11'); });
  const rebuilt = async () => {
    const all = await events(page);
    const at = all.findIndex((e) => e.type === 'ready');
    return at >= 0 && all.slice(at).filter((e) => e.type === 'episode').length >= 5 && all.slice(at);
  };
  await waitUntil('5 episodes of the new lab', rebuilt, { timeout: 60000 });
  assert.equal(await page.evaluate(() => document.getElementById('lab').hasAttribute('running')), true, 'the change stopped training');
  await page.evaluate(() => document.getElementById('lab').pause());
  const seen = await rebuilt();
  assert.equal(seen[0].detail.config.seed, 11);
  assert.equal(seen[0].detail.config.learning.epsilon.start, 1, 'the other attributes still apply');
  const episodes = seen.filter((e) => e.type === 'episode').map(({ detail: { task, ...figures } }) => figures);
  assert.deepEqual(episodes, await replay(page, seen[0].detail.config, episodes.length));
  assert.equal(episodes[0].episode, 1);
  assert.notDeepEqual(episodes.slice(0, 5).map((e) => e.steps), before.slice(0, 5).map((e) => e.detail.steps), 'seed 11 ran as seed 3');
  assert.deepEqual(problems, []);
  await page.close();
});

test('a misspelled attribute warns naming the closest known one; an invalid value shows its error', async () => {
  const { page, problems, warnings } = await openRecorded('/www/embed-example.html');
  await page.evaluate(() => document.body.insertAdjacentHTML('beforeend', '<snake-lab id="typo" task="maze" sed="4" epsilon-decy="0.9" class="x" data-note="ok"></snake-lab>'));
  await page.locator('#typo').scrollIntoViewIfNeeded(); // a lab starts when seen
  await waitUntil('the typo lab is ready', async () => (await events(page, 'ready')).some((e) => e.target === 'typo'));
  await page.evaluate(() => document.getElementById('typo').setAttribute('spede', '30'));
  await waitUntil('three warnings', async () => warnings.length >= 3);
  assert.deepEqual(warnings, [
    '<snake-lab task="maze">: unknown attribute "sed", ignored; did you mean "seed"?',
    '<snake-lab task="maze">: unknown attribute "epsilon-decy", ignored; did you mean "epsilon-decay"?',
    '<snake-lab task="maze">: unknown attribute "spede", ignored; did you mean "speed"?',
  ]);

  const errorLine = () => page.evaluate(() => {
    const el = document.getElementById('typo').shadowRoot.querySelector('.error');
    return el.hidden ? null : el.textContent;
  });
  await page.evaluate(() => document.getElementById('typo').setAttribute('speed', 'fast'));
  assert.equal(await errorLine(), 'speed must be a positive number of steps per second or "max", got \'fast\'');
  await page.evaluate(() => document.getElementById('typo').setAttribute('seed', '-1'));
  await waitUntil('the bad seed\'s error', async () => /seed/.test((await errorLine()) ?? '') && !/speed/.test(await errorLine()));
  const errors = (await events(page, 'error')).filter((e) => e.target === 'typo').map((e) => e.detail);
  assert.equal(errors.length, 2);
  assert.equal(errors[0].message, 'speed must be a positive number of steps per second or "max", got \'fast\'');
  assert.match(errors[1].message, /seed/);
  assert.equal(errors[1].message, await errorLine());
  assert.ok(errors.every((e) => e.fatal === false && e.task === 'maze'));
  assert.deepEqual(problems, []);
  await page.close();
});

test('play(), pause(), step() and reset() drive the lab as its buttons do', async () => {
  const { page, problems } = await openRecorded('/www/embed-events.html');
  await waitUntil('ready', async () => (await events(page, 'ready')).length === 1);
  const state = () => page.evaluate(() => {
    const lab = document.getElementById('lab');
    return { running: lab.hasAttribute('running'), steps: lab.stepsDone, inFlight: lab.inFlight };
  });
  await page.evaluate(() => document.getElementById('lab').pause());
  await waitUntil('paused and idle', async () => { const s = await state(); return !s.running && !s.inFlight; });
  const paused = (await state()).steps;
  await page.evaluate(() => document.getElementById('lab').step());
  assert.equal((await state()).steps, paused + 1);
  await page.evaluate(() => document.getElementById('lab').play());
  assert.equal((await state()).running, true);
  await waitUntil('steps while playing', async () => (await state()).steps > paused + 10);
  await page.evaluate(() => document.getElementById('lab').reset());
  await waitUntil('a second ready', async () => (await events(page, 'ready')).length === 2);
  assert.equal((await state()).running, true, 'reset keeps a running lab running');
  assert.deepEqual(problems, []);
  await page.close();
});

test('the crawler reports its budget done once; the co-design run each design, in order, then its budget done', async () => {
  const { page, problems } = await openRecorded('/www/embed-events.html');
  await page.evaluate(() => document.body.insertAdjacentHTML('beforeend', `
    <snake-lab id="crawler" task="crawler" seed="0" budget="120" speed="max" autoplay></snake-lab>
    <snake-lab id="codesign" task="codesign" seed="3" initial-designs="2" designs="3" batch="2" episodes="2" episode-steps="40" workers="1"></snake-lab>`));
  // Below the fold: a lab starts when seen, or when asked.
  await page.waitForFunction(() => ['crawler', 'codesign'].every((id) => document.getElementById(id).view));
  await page.evaluate(() => { for (const id of ['crawler', 'codesign']) document.getElementById(id).start(); });
  await waitUntil('the co-design lab is ready', async () => (await events(page, 'ready')).some((e) => e.target === 'codesign'), { timeout: 60000 });
  await page.evaluate(() => document.getElementById('codesign').play());
  const of = async (target) => (await events(page)).filter((e) => e.target === target);
  await waitUntil('both budgets done', async () => {
    const done = (await events(page, 'budgetdone')).map((e) => e.target);
    return done.includes('crawler') && done.includes('codesign');
  }, { timeout: 240000 });

  const crawler = await of('crawler');
  assert.deepEqual(crawler.filter((e) => e.type === 'budgetdone').map((e) => e.detail), [{ task: 'crawler', steps: 120 }]);
  const crawled = crawler.filter((e) => e.type === 'episode').map((e) => e.detail.episode);
  assert.deepEqual(crawled, crawled.map((_, i) => i + 1));

  const codesign = (await of('codesign')).filter((e) => e.type !== 'ready');
  const designs = await page.evaluate(() => document.getElementById('codesign').view.designs);
  assert.equal(designs.length, 5);
  assert.deepEqual(codesign.map((e) => e.type), [...designs.map(() => 'design'), 'budgetdone']);
  assert.deepEqual(codesign.slice(0, -1).map((e) => e.detail), designs.map((d, i) => ({
    task: 'codesign', id: d.index, kind: d.kind, design: d.design, maxReturn: d.max_return, designsDone: i + 1,
  })));
  assert.deepEqual(codesign.at(-1).detail, { task: 'codesign', steps: 5 });
  assert.deepEqual(problems, []);
  await page.close();
});
