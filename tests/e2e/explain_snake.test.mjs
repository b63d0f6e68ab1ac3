// "Explain the last step" in the Snake game, as a user sees it (with the `explain` attribute):
// after Step, DQN's panel shows the numbers the Rust learner reported for its newest gradient
// step (the frame's `learners.dqn.explain`, compared exactly through `data-value`), and the
// target and loss it shows follow from the parts it shows, in the learner's f32 arithmetic;
// after "Step race" the planners' searches are drawn on their boards, the cells drawn being the
// cells Rust reported (the frame's `searches`), with a sentence under each board and through the
// live region; playing the race hides them. axe-core finds nothing serious with it all open; a
// 390 px and a desktop picture (target/screenshots/snake-explain-390.png, snake-explain.png).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { blankPage, robotScreenshot } from './browser.mjs';

const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
const PAGE = `<!doctype html><html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1"><title>explain a Snake step</title></head>
<body><main><h1>Explain a Snake step</h1><script type="module" src="./snake-lab.js"></script>
<snake-lab task="snake-game" seed="2" board-size="8" agents="dqn,a-star,flood-fill,hamiltonian" race-speed="0" explain></snake-lab></main></body></html>`;

async function openLab(viewport) {
  const { page, problems, url } = await blankPage({ viewport });
  const address = url('/www/explain-snake.html');
  await page.route(address, (route) => route.fulfill({ contentType: 'text/html', body: PAGE }));
  await page.goto(address);
  await page.waitForFunction(() => document.querySelector('snake-lab')?.view?.frame?.searches, null, { timeout: 60000 });
  return { page, problems };
}

const button = (page, name) => page.locator('snake-lab').getByRole('button', { name, exact: true });

// Trains until DQN has taken gradient steps (it starts after 1,000 moves), then pauses.
async function trainDqn(page) {
  await button(page, 'Train').click();
  await page.waitForFunction(() => document.querySelector('snake-lab').view.frame.learners.dqn?.explain, null, { timeout: 60000 });
  await button(page, 'Pause').click();
  await page.waitForFunction(() => !document.querySelector('snake-lab').inFlight);
}

async function step(page) {
  const before = await page.evaluate(() => document.querySelector('snake-lab').view.frame.learners.dqn.explain.update);
  await button(page, 'Step').click();
  await page.waitForFunction((n) => {
    const lab = document.querySelector('snake-lab');
    return !lab.inFlight && lab.view.frame.learners.dqn.explain.update === n + 1
      && lab.shadowRoot.querySelector('.explain-dqn .explain-rule')?.textContent.startsWith(`Update ${n + 1} `);
  }, before);
}

const dqnSeen = (page) => page.evaluate(() => {
  const lab = document.querySelector('snake-lab');
  const panel = lab.shadowRoot.querySelector('.explain-dqn');
  return {
    u: lab.view.frame.learners.dqn.explain,
    hidden: panel.hidden,
    text: panel.textContent,
    figures: [...panel.querySelectorAll('[data-field]')].map((s) => ({ field: s.dataset.field, value: s.dataset.value })),
    announced: lab.shadowRoot.querySelector('.announce').textContent,
  };
});

const at = (u, path) => path.split('.').reduce((v, k) => v?.[k], u);

test('Step explains DQN\'s gradient step with the learner\'s numbers, and the target and loss follow from them', async () => {
  const { page, problems } = await openLab({ width: 1150, height: 1000 });
  await trainDqn(page);
  const f = Math.fround;
  for (let n = 0; n < 4; n++) {
    await step(page);
    const { u, hidden, text, figures } = await dqnSeen(page);
    assert.equal(hidden, false, 'the panel shows while paused');
    assert.ok(figures.length >= 12, JSON.stringify(figures));
    // Every figure shown is Rust's number, exactly.
    for (const { field, value } of figures) assert.equal(value, String(at(u, field)), `${field}: shown ${value}, reported ${at(u, field)}`);
    const shown = Object.fromEntries(figures.map(({ field, value }) => [field, Number(value)]));
    // The target from the shown parts, in the learner's f32 arithmetic: r + γ·max·(1 − done).
    const done = u.terminated ? 1 : 0;
    if (!u.terminated) {
      assert.equal(shown.target, f(shown.reward + f(f(shown.gamma * shown.maxNext) * (1 - done))), 'y = r + γ max');
      const nextQ = u.nextQ.map((_, a) => shown[`nextQ.${a}`]);
      assert.equal(shown.maxNext, Math.max(...nextQ), 'max over the shown Q_target(s′, ·)');
    } else {
      assert.equal(shown.target, shown.reward);
    }
    // The loss from the shown Q(s, a) and target: (Q − y)², one term of the batch's mean.
    const error = f(shown.qOld - shown.target);
    assert.equal(shown.error, error);
    assert.equal(shown.sampleLoss, f(error * error), '(Q(s, a) − y)²');
    assert.ok(shown.batchLoss >= shown.sampleLoss / u.batch, 'one term of the mean');
    assert.ok(text.includes(`Update ${u.update} `) && text.includes(u.explored ? 'by exploring' : 'greedily'), text);
  }
  await page.waitForFunction(() => document.querySelector('snake-lab').shadowRoot.querySelector('.announce').textContent.startsWith('DQN update'), null, { timeout: 8000 });
  assert.match((await dqnSeen(page)).announced, /Q\(s, a\) was .*, loss .* \(batch mean .*\)/);
  // Training hides it.
  await button(page, 'Train').click();
  await page.waitForFunction(() => document.querySelector('snake-lab').shadowRoot.querySelector('.explain-dqn').hidden);
  await button(page, 'Pause').click();
  assert.deepEqual(problems, []);
  await page.close();
});

// What the page drew of each board's search, beside what Rust reported for it.
const searchSeen = (page) => page.evaluate(() => {
  const lab = document.querySelector('snake-lab');
  const cards = [...lab.shadowRoot.querySelectorAll('figure.board-card')];
  const attr = (canvas, kind) => (canvas.hasAttribute(`data-${kind}`) ? canvas.getAttribute(`data-${kind}`).split(' ').filter(Boolean).map(Number) : null);
  return {
    searches: lab.view.frame.searches,
    racers: lab.view.info.racers,
    drawn: cards.map((card) => {
      const canvas = card.querySelector('canvas');
      return {
        expanded: attr(canvas, 'expanded'), frontier: attr(canvas, 'frontier'), path: attr(canvas, 'path'),
        cycle: attr(canvas, 'cycle'), reached: attr(canvas, 'reached'), caption: card.querySelector('.search-text').textContent,
        label: canvas.getAttribute('aria-label'),
      };
    }),
    legend: !lab.shadowRoot.querySelector('.search-legend').hidden,
    announced: lab.shadowRoot.querySelector('.announce').textContent,
  };
});

async function stepRace(page) {
  const before = await page.evaluate(() => JSON.stringify(document.querySelector('snake-lab').view.frame.searches));
  await button(page, 'Step race').click();
  await page.waitForFunction((b) => JSON.stringify(document.querySelector('snake-lab').view.frame.searches) !== b, before);
  await page.evaluate(() => new Promise(requestAnimationFrame));
}

test('Step race draws each planner\'s search: the cells Rust reported, with its sentence', async () => {
  const { page, problems } = await openLab({ width: 1150, height: 1000 });
  const start = await searchSeen(page);
  assert.deepEqual(start.searches, [null, null, null, null], 'no move yet');
  let drawnCells = 0;
  for (let n = 0; n < 5; n++) {
    await stepRace(page);
    const seen = await searchSeen(page);
    assert.ok(seen.legend, 'the legend shows with the drawing');
    assert.equal(seen.searches[0], null, 'DQN\'s board has no search');
    assert.equal(seen.drawn[0].expanded, null);
    for (let i = 1; i < seen.racers.length; i++) {
      const t = seen.searches[i];
      const d = seen.drawn[i];
      assert.ok(t, `${seen.racers[i]} reported its search`);
      // The drawn cells are exactly Rust's.
      assert.deepEqual(d.expanded, t.expanded, `${seen.racers[i]}: expanded cells drawn`);
      assert.deepEqual(d.frontier, t.frontier);
      assert.deepEqual(d.path, t.path);
      assert.deepEqual(d.cycle, t.cycle);
      assert.deepEqual(d.reached, t.check?.reached ?? []);
      assert.ok(d.path.length > 0, `${seen.racers[i]}: a path drawn`);
      assert.ok(d.caption.startsWith(`${seen.racers[i]}: `) && d.caption.includes(' move: '), d.caption);
      drawnCells += d.expanded.length;
    }
    assert.equal(seen.drawn[3].cycle.length, 64, 'the Hamiltonian cycle covers the 8×8 board');
    const astar = seen.searches[1];
    if (astar.fresh) assert.ok(seen.drawn[1].caption.includes(`A* expanded ${astar.expanded.length} cell`), seen.drawn[1].caption);
    const ff = seen.searches[2];
    if (ff.check?.survived) assert.ok(seen.drawn[2].caption.includes(`reached ${ff.check.reached.length} of ${ff.check.free} free cells: ${ff.check.safe ? 'safe' : 'unsafe'}`), seen.drawn[2].caption);
  }
  assert.ok(drawnCells > 0, 'searched cells were drawn');
  await page.waitForFunction(() => document.querySelector('snake-lab').shadowRoot.querySelector('.announce').textContent.startsWith('a-star: '), null, { timeout: 8000 });
  // Playing the race hides the drawing.
  await button(page, 'Play race').click();
  await page.waitForFunction(() => document.querySelector('snake-lab').shadowRoot.querySelector('.search-legend').hidden);
  const playing = await searchSeen(page);
  assert.ok(playing.drawn.every((d) => d.expanded === null), 'nothing drawn while the race plays');
  await button(page, 'Pause race').click();
  assert.deepEqual(problems, []);
  await page.close();
});

for (const [name, viewport] of [['snake-explain-390', { width: 390, height: 1400 }], ['snake-explain', { width: 1150, height: 1100 }]]) {
  test(`the explanation is axe-clean and reads at ${viewport.width} px`, async () => {
    const { page, problems } = await openLab(viewport);
    await trainDqn(page);
    await step(page);
    for (let n = 0; n < 3; n++) await stepRace(page);
    await page.addScriptTag({ path: AXE });
    const violations = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations
      .filter((v) => v.impact === 'serious' || v.impact === 'critical')
      .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => JSON.stringify(n.target)).join(' ')}`));
    assert.deepEqual(violations, []);
    const width = await page.evaluate(() => document.documentElement.scrollWidth);
    assert.ok(width <= viewport.width, `the page is ${width} px wide at ${viewport.width}`);
    await robotScreenshot(page.locator('snake-lab'), name);
    assert.deepEqual(problems, []);
    await page.close();
  });
}
