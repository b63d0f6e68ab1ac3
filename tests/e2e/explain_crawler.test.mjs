// "Explain the last step" in the crawler lab (SAC and CrossQ), as a user sees it: after each
// Step the panel beside the side view shows the numbers the Rust learner reported for that
// decision (the frame's `explain`: both critics' Q of the action taken, α, the policy's mean and
// σ per joint, the last batch's losses), each exactly in `data-value`; one bar per joint with its
// ±σ band, greedy and taken marks; the sentence reaches the live region; training hides it and
// pausing shows it again (SAC and CrossQ, small networks learning after 4 steps); the `explain`
// attribute opens it for an embed (CrossQ's crawler preset, still warming up); axe-core
// finds nothing serious with it open; pictures at a desktop width and at 390 px
// (target/screenshots/crawler-explain-*.png).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { blankPage, robotScreenshot } from './browser.mjs';

const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
// Small networks that learn after 4 steps, so a few Steps reach gradient steps.
const SMALL_SAC = JSON.stringify({ algo: 'sac', sac: { hidden: [16, 16], batch_size: 4, learning_starts: 4 }, seed: 1 });
const SMALL_CROSSQ = JSON.stringify({ algo: 'crossq', crossq: { actor_hidden: [16, 16], critic_hidden: [32, 32], batch_size: 4, learning_starts: 4 }, seed: 1 });
const page = (lab) => `<!doctype html><html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1"><title>explain a crawler step</title></head>
<body><main><h1>Explain a crawler step</h1><script type="module" src="./snake-lab.js"></script>
${lab}</main></body></html>`;

async function openLab(viewport, lab) {
  const { page: p, problems, url } = await blankPage({ viewport });
  const warnings = [];
  p.on('console', (m) => { if (m.type() === 'warning') warnings.push(m.text()); });
  const address = url('/www/explain-crawler.html');
  await p.route(address, (route) => route.fulfill({ contentType: 'text/html', body: page(lab) }));
  await p.goto(address);
  await p.waitForFunction(() => document.querySelector('snake-lab')?.view?.frame, null, { timeout: 60000 });
  return { page: p, problems, warnings };
}

// The page's view of the last step: the frame's report and what the panel shows.
const seen = (p) => p.evaluate(() => {
  const lab = document.querySelector('snake-lab');
  const root = lab.shadowRoot;
  const body = root.querySelector('.explain-continuous .explain-body');
  return {
    explain: lab.view.frame.explain,
    action: Array.from(lab.view.frame.action),
    learner: lab.view.frame.learner,
    shown: !body.hidden,
    text: body.textContent,
    figures: [...body.querySelectorAll('[data-field]')].map((s) => ({ field: s.dataset.field, value: s.dataset.value, text: s.textContent })),
    joints: [...body.querySelectorAll('.explain-joint')].map((j) => ({
      joint: j.dataset.joint,
      band: j.querySelectorAll('.bar-band').length,
      mean: j.querySelectorAll('.bar-mean').length,
      taken: j.querySelectorAll('.bar-taken').length,
    })),
    announced: root.querySelector('.announce').textContent,
  };
});

const fmt = (v) => String(Number(v.toFixed(3))).replace('-', '−');
// A figure's field, `q.1` or `alpha`, in the frame's report.
const reported = (explain, field) => field.split('.').reduce((v, k) => v[k], explain);

async function step(p, previous) {
  await p.locator('snake-lab').getByRole('button', { name: 'Step', exact: true }).click();
  await p.waitForFunction((n) => {
    const lab = document.querySelector('snake-lab');
    return !lab.inFlight && lab.view.frame.totalSteps === n + 1 && lab.view.frame.explain?.steps === n + 1;
  }, previous);
}

// Every figure the panel shows is the frame's, exactly in data-value and rounded in the text;
// the bars are one per joint, each with its band and marks.
function checkPanel(now) {
  const e = now.explain;
  assert.ok(now.shown, 'the panel shows while paused');
  assert.ok(now.figures.length >= 3 + 3 * e.action.length, JSON.stringify(now.figures));
  for (const f of now.figures) {
    const v = reported(e, f.field);
    assert.equal(f.value, String(v), `${f.field}: shown ${f.value}, reported ${v}`);
    assert.equal(f.text, fmt(v), `${f.field}'s text`);
  }
  for (const field of ['q.0', 'q.1', 'alpha']) assert.ok(now.figures.some((f) => f.field === field), `${field} is shown`);
  assert.deepEqual(now.joints, e.action.map((_, j) => ({ joint: String(j), band: 1, mean: 1, taken: 1 })));
  // The taken rates are the step's own (f32s: the frame's Float32Array, the report's shortest
  // decimals), and the learner figures the frame's stats line shows.
  assert.deepEqual(e.action.map(Math.fround), now.action);
  assert.equal(e.update, now.learner.updates);
  assert.equal(e.criticLoss, now.learner.loss);
  assert.equal(e.alpha, now.learner.alpha);
}

for (const [learner, config] of [['SAC', SMALL_SAC], ['CrossQ', SMALL_CROSSQ]]) test(`Step in the crawler lab explains ${learner}'s decision with its numbers, one bar per joint`, { timeout: 120000 }, async () => {
  const { page: p, problems } = await openLab({ width: 1280, height: 1000 }, `<snake-lab task="crawler" config='${config}'></snake-lab>`);
  await p.waitForFunction((name) => document.querySelector('snake-lab').view.info?.learnerName === name, learner);
  // No `explain` attribute here (a config attribute stands for the form): the user ticks it.
  await p.locator('snake-lab').getByLabel('explain each step').check();
  const start = await seen(p);
  assert.equal(start.explain, null, 'no step yet');
  assert.ok(start.shown && /No step yet/.test(start.text), start.text);
  const steps = 8;
  for (let n = 0; n < steps; n++) {
    await step(p, n);
    const now = await seen(p);
    checkPanel(now);
    assert.equal(now.explain.steps, n + 1);
    if (now.explain.update > 0) assert.match(now.text, /critic loss .*, actor loss/);
    else assert.match(now.text, /learning starts after 4 steps/);
  }
  const last = await seen(p);
  assert.ok(last.explain.update > 0, `gradient steps were taken: ${last.explain.update}`);
  assert.notEqual(last.explain.q[0], last.explain.q[1], 'two critics');
  await p.waitForFunction((n) => document.querySelector('snake-lab').shadowRoot.querySelector('.announce').textContent.startsWith(`Update ${n}:`), last.explain.update, { timeout: 8000 });
  assert.match((await seen(p)).announced, /critics value the taken action at .* and .*; α = .*; critic loss .*; joint 1 mean .* ± .*, took /);
  if (learner === 'SAC') await robotScreenshot(p.locator('snake-lab'), 'crawler-explain-desktop');
  // Training hides it; pausing shows the newest decision again.
  await p.locator('snake-lab').getByRole('button', { name: 'Train', exact: true }).click();
  await p.waitForFunction(() => document.querySelector('snake-lab').shadowRoot.querySelector('.explain-continuous .explain-body').hidden);
  await p.locator('snake-lab').getByRole('button', { name: 'Pause', exact: true }).click();
  await p.waitForFunction(() => { const l = document.querySelector('snake-lab'); return !l.inFlight && !l.shadowRoot.querySelector('.explain-continuous .explain-body').hidden; });
  const paused = await seen(p);
  assert.ok(paused.explain.steps > steps, `trained on: ${paused.explain.steps}`);
  checkPanel(paused);
  assert.deepEqual(problems, []);
  await p.close();
});

test('the explain attribute opens it for CrossQ; axe-clean and readable at 390 px', { timeout: 120000 }, async () => {
  const { page: p, problems, warnings } = await openLab({ width: 390, height: 1100 }, '<snake-lab task="crawler" preset="crossq" seed="2" explain></snake-lab>');
  await p.waitForFunction(() => document.querySelector('snake-lab').view.info?.learnerName === 'CrossQ');
  for (let n = 0; n < 3; n++) {
    await step(p, n);
    const now = await seen(p);
    checkPanel(now);
    assert.equal(now.explain.update, 0, 'CrossQ\'s crawler preset warms up for 1000 steps');
    assert.match(now.text, /no gradient step yet; learning starts after 1000 steps/);
  }
  assert.deepEqual(warnings.filter((w) => w.includes('explain')), [], 'the explain attribute is known');
  await p.addScriptTag({ path: AXE });
  const violations = await p.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations
    .filter((v) => v.impact === 'serious' || v.impact === 'critical')
    .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => JSON.stringify(n.target)).join(' ')}`));
  assert.deepEqual(violations, []);
  const width = await p.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(width <= 390, `the page is ${width} px wide at 390`);
  const box = await p.locator('snake-lab').locator('.explain-continuous').boundingBox();
  assert.ok(box.width <= 390 && box.x >= 0, `the panel fits: ${JSON.stringify(box)}`);
  assert.deepEqual(problems, []);
  await p.close();
});

test('a 390 px picture of a SAC step explained after its first updates', { timeout: 120000 }, async () => {
  const { page: p, problems } = await openLab({ width: 390, height: 1100 }, `<snake-lab task="crawler" config='${SMALL_SAC}'></snake-lab>`);
  await p.locator('snake-lab').getByLabel('explain each step').check();
  for (let n = 0; n < 8; n++) await step(p, n);
  checkPanel(await seen(p));
  const stage = p.locator('snake-lab').locator('.crawler-stage');
  await stage.scrollIntoViewIfNeeded();
  await robotScreenshot(stage, 'crawler-explain-390');
  assert.deepEqual(problems, []);
  await p.close();
});
