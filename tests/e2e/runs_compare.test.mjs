// A vs B, in Debian's headless Chromium: `runs="3" compare="learning.learning_rate:0.5"` on the
// maze trains each of three seeds at the lab's own learning rate (A) and at 0.5 (B), every run
// built from the package's Rust plan (`Experiment.runConfigs`). The bands, the finals and the
// "A vs B" table are the package's summary of exactly the runs' histories (computed again here
// in Node from the CSV, which has a setting column); the B runs learn as the package's own
// Experiment of that sweep does; Pause stops every run, Reset starts them over, a link carries
// the sweep; a bad comparison is named. Stepped alike, the page's summaries are the package's
// Experiment's summary() whole. Then the pictures, desktop and 390 px wide, and axe-core.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { blankPage, robotScreenshot, waitUntil } from './browser.mjs';
import { animationFrames } from './frames.mjs';
import * as wasm from '../../pkg/node.js';
import { summarize } from '../../www/runs/summarize.js';
import { fixed } from '../../www/runs/tables.js';

const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
const PAGE = '/runs-compare-test.html';
const COMPARE = 'learning.learning_rate:0.5';
const html = (attributes) => `<!doctype html><html lang="en"><meta charset="utf-8"><meta name="viewport" content="width=device-width"><title>A vs B</title>
<script type="module" src="/www/snake-lab.js"></script><main><snake-lab task="maze" ${attributes}></snake-lab></main></html>`;

async function labPage(attributes, viewport = null) {
  const { page, problems, url } = await blankPage(viewport ? { viewport } : {});
  await page.route(`**${PAGE}`, (route) => route.fulfill({ contentType: 'text/html', body: html(attributes) }));
  await page.goto(url(PAGE));
  return { page, problems };
}

const built = (page) => page.waitForFunction(() => document.querySelector('snake-lab')?.runsPanel?.runSet?.seeds);

const runCounts = (page) => page.evaluate(() => {
  const { records, runSet } = document.querySelector('snake-lab').runsPanel;
  return { records: records.runs.map((r) => r.count), steps: [...runSet.steps] };
});

// Until the panel has drawn the summary of the records as they are now, nothing in flight.
const drawnNow = (page) => page.waitForFunction(() => {
  const panel = document.querySelector('snake-lab').runsPanel;
  return panel.drawn?.records === panel.records && !panel.inFlight && !panel.timer
    && panel.drawn.request.runSeeds.every((_, run) => panel.records.runs[run].count === panel.drawn.records.runs[run].count);
}, null, { timeout: 30000 });

// The merged CSV as the summary's histories, by run: `run,setting,value,seed,episode,...`.
function historiesFromCsv(csv, runs) {
  const [header, ...rows] = csv.trim().split('\n');
  const names = header.split(',');
  assert.deepEqual(names.slice(0, 5), ['run', 'setting', 'value', 'seed', 'episode']);
  const out = Array.from({ length: runs }, () => ({ setting: null, value: null, seed: null, first: null, fields: {} }));
  for (const row of rows) {
    const values = row.split(',').map(Number);
    const run = out[values[0]];
    Object.assign(run, { setting: values[1], value: values[2], seed: values[3] });
    run.first ??= values[4];
    names.slice(5).forEach((name, i) => {
      const field = name === 'reward' ? 'total_reward' : name;
      (run.fields[field] ??= []).push(values[5 + i]);
    });
  }
  return out;
}

test(`compare="${COMPARE}" on the maze: A and B runs from the Rust plan, A vs B is the package's summary of their histories`, { timeout: 240000 }, async () => {
  const { page, problems } = await labPage(`runs="3" compare="${COMPARE}" speed="max"`);
  await built(page);
  const lab = page.locator('snake-lab');
  const set = await page.evaluate(() => {
    const { runSet } = document.querySelector('snake-lab').runsPanel;
    return { seeds: runSet.seeds, settings: runSet.settings, sweep: runSet.sweep, rates: runSet.infos.map((i) => i.config.learning.learning_rate), configs: runSet.infos.map((i) => i.config) };
  });
  // A is the lab's own learning rate (the first run's effective config, Rust's), B the
  // attribute's; every seed on both.
  const a = set.configs[0].learning.learning_rate;
  assert.equal(typeof a, 'number');
  assert.notEqual(a, 0.5);
  assert.deepEqual(set.sweep, { path: 'learning.learning_rate', values: [a, 0.5] });
  const seeds = set.seeds.slice(0, 3);
  assert.deepEqual(set.seeds, [...seeds, ...seeds]);
  assert.deepEqual(set.settings.map((s) => s.setting), [0, 0, 0, 1, 1, 1]);
  // Each lab runs the config the package's plan gives its run (its learning rate and seed).
  assert.deepEqual(set.rates, [a, a, a, 0.5, 0.5, 0.5]);
  const { seed: _, ...config } = set.configs[0];
  const planned = wasm.Experiment.runConfigs({ lab: 'maze', config, seeds, sweep: set.sweep });
  assert.deepEqual(set.configs, planned.map((run) => run.config), "a run's lab is not the plan's config");

  await lab.getByRole('button', { name: 'Train', exact: true }).click();
  await waitUntil('every run has 40 episodes', async () => (await runCounts(page)).records.every((n) => n >= 40), { timeout: 90000 });
  await lab.getByRole('button', { name: 'Pause' }).click();
  await page.waitForFunction(() => { const l = document.querySelector('snake-lab'); return !l.hasAttribute('running') && !l.inFlight; });
  const paused = await runCounts(page);
  await animationFrames(page, 30);
  assert.deepEqual(await runCounts(page), paused, 'a run trained on after Pause');

  // The CSV: every run's episodes with its setting (0 is A) and value.
  const [file] = await page.evaluate(() => document.querySelector('snake-lab').command('historyCsv'));
  const histories = historiesFromCsv(file.csv, 6);
  assert.deepEqual(histories.map((h) => [h.setting, h.value, h.seed]), set.seeds.map((seed, run) => [run < 3 ? 0 : 1, run < 3 ? a : 0.5, seed]));
  assert.deepEqual(histories.map((h) => h.fields.steps.length), paused.records);

  // What the page drew and shows is the package's summary of those histories.
  await drawnNow(page);
  const drawn = await page.evaluate(() => {
    const panel = document.querySelector('snake-lab').runsPanel;
    const { news: _, ...request } = panel.drawn.request;
    const cells = (table) => [...table.tBodies[0].rows].map((row) => [...row.cells].map((c) => c.textContent));
    return {
      request,
      runs: panel.drawn.records.histories(request.runSeeds, request.steps, request.runSettings),
      bands: panel.bands.map((b) => ({ metric: b.metric, ...b.chart.data, legend: b.chart.legend?.textContent })),
      versus: cells(panel.versus),
      versusHidden: panel.versusBlock.hidden,
      finals: cells(panel.finals),
    };
  });
  assert.deepEqual(drawn.runs.map(({ setting, seed, first, fields }) => ({ setting, seed, first, fields })),
    histories.map(({ setting, seed, first, fields }) => ({ setting, seed, first, fields })), 'the summarised histories are not the CSV');
  const expected = summarize(wasm, { ...drawn.request, runs: histories.map((h, run) => ({ ...h, steps: drawn.request.steps[run] })) });
  assert.deepEqual(drawn.bands.map((b) => b.metric), ['steps', 'total_reward']);
  assert.equal(drawn.versusHidden, false);
  assert.equal(drawn.versus.length, 2, 'an A vs B row per chart');
  expected.forEach((summary, i) => {
    assert.equal(summary.sweep, 'learning.learning_rate');
    const { finals } = summary.comparisons[0];
    assert.deepEqual([summary.comparisons[0].a_value, summary.comparisons[0].b_value], [a, 0.5]);
    assert.deepEqual(drawn.versus[i], [drawn.bands[i].metric, fixed(finals.difference), `[${fixed(finals.interval.low)}, ${fixed(finals.interval.high)}]`, finals.p < 0.001 ? finals.p.toExponential(1) : finals.p.toPrecision(3), '3\u00a0vs\u00a03'],
      `${drawn.bands[i].metric}: A vs B`);
    assert.ok(finals.interval.low <= finals.difference && finals.difference <= finals.interval.high, JSON.stringify(finals));
    assert.ok(finals.p > 0 && finals.p <= 1, `p ${finals.p}`);
    // Each setting's band in its own colour is that setting's curve, over the record numbers
    // both settings' curves have (what every run has reached).
    const band = drawn.bands[i];
    assert.equal(band.groups.length, 2);
    assert.equal(band.legend, `A (${a})B (0.5)`);
    // (A curve is every k-th record number and its last, so the shorter one's last may be
    // missing from the other.)
    const [shorter, longer] = summary.settings.map((s) => s.curve.x).sort((p, q) => p.length - q.length);
    assert.ok(shorter.length >= 3, `${band.metric}: ${shorter.length} points`);
    assert.deepEqual(band.x, shorter.filter((n) => longer.includes(n)), `${band.metric}: the x both settings' curves have`);
    assert.deepEqual(band.x.slice(0, shorter.length - 1), shorter.slice(0, -1), `${band.metric}: the shorter curve's x but its last`);
    summary.settings.forEach(({ curve }, s) => {
      band.x.forEach((n, at) => {
        const j = curve.x.indexOf(n);
        assert.deepEqual([band.groups[s].centre[at], band.groups[s].low[at], band.groups[s].high[at]],
          [curve.points[j].iqm, curve.points[j].iqm_interval.low, curve.points[j].iqm_interval.high], `${band.metric} setting ${s} at ${n}`);
      });
    });
  });
  // The two rates give two curves: the comparison is about something.
  assert.notDeepEqual(expected[0].settings[0].curve.points.map((p) => p.iqm), expected[0].settings[1].curve.points.map((p) => p.iqm));
  assert.deepEqual(drawn.finals.slice(0, 6).map((row) => row.slice(0, 2)), set.seeds.map((seed, run) => [run < 3 ? 'A' : 'B', String(seed)]));
  assert.deepEqual(drawn.finals.slice(6).map((row) => row[0]), ['A: IQM', 'B: IQM']);

  // The B runs learn as the package's own Experiment of that sweep does, trained here in Node
  // as far as the page's furthest run (a curve's point at a record number does not depend on
  // how far the runs went).
  const { resamples, finalRecords, seed, steps } = drawn.request;
  const experiment = new wasm.Experiment({ lab: 'maze', config, seeds, sweep: set.sweep, metric: 'steps', curve_every: 1, resamples, permutations: resamples, final_records: finalRecords, seed });
  for (let left = Math.max(...steps); left > 0; left -= 1_000_000) experiment.advance(Math.min(left, 1_000_000));
  const own = experiment.summary().settings.map((s) => s.curve);
  experiment.free();
  expected[0].settings.forEach(({ curve }, s) => {
    const ownAt = new Map(own[s].x.map((n, j) => [n, own[s].points[j]]));
    curve.x.forEach((n, j) => assert.deepEqual(ownAt.get(n), curve.points[j], `setting ${s} at episode ${n}`));
  });

  // Copy link carries the sweep; a page opened at it (no runs or compare of its own) builds
  // the same six runs.
  await lab.getByRole('button', { name: 'Copy link' }).click();
  const link = await lab.locator('textarea.shared').inputValue();
  const shared = JSON.parse(new URLSearchParams(new URL(link).hash.slice(1)).get('maze'));
  assert.deepEqual(shared.experiment, { seeds, sweep: set.sweep });
  const other = await blankPage();
  await other.page.route(`**${PAGE}`, (route) => route.fulfill({ contentType: 'text/html', body: html('') }));
  await other.page.goto(link);
  await built(other.page);
  const again = await other.page.evaluate(() => {
    const { runSet } = document.querySelector('snake-lab').runsPanel;
    return { seeds: runSet.seeds, sweep: runSet.sweep, configs: runSet.infos.map((i) => i.config) };
  });
  assert.deepEqual(again, { seeds: set.seeds, sweep: set.sweep, configs: set.configs });
  assert.deepEqual(other.problems, []);
  await other.page.close();

  // Reset starts every run over, still comparing.
  await lab.getByRole('button', { name: 'Reset', exact: true }).click();
  await page.waitForFunction(() => document.querySelector('snake-lab').runsPanel.records?.runs.every((r) => r.count === 0) && !document.querySelector('snake-lab').building);
  assert.deepEqual(await page.evaluate(() => document.querySelector('snake-lab').runsPanel.runSet.sweep), set.sweep);
  assert.deepEqual(problems, []);
  await page.close();
});

// The same experiment trained twice: in the page (each run a lab of its own, from the Rust plan's
// config for it, in the page's workers) and in Node by the package's own Experiment, every run
// the same steps in the same advances. The page's summaries (bands, finals, A vs B) are then the
// Experiment's summary() whole, number for number.
test('stepped alike, the page\'s summaries and A vs B equal the package Experiment\'s summary()', { timeout: 240000 }, async () => {
  const { page, problems } = await labPage(`runs="3" compare="${COMPARE}"`);
  await built(page);
  const advances = Array(10).fill(1000);
  for (const steps of advances) {
    await page.evaluate((n) => document.querySelector('snake-lab').request({ type: 'advance', steps: n, greedy: false, sliceMs: 600000 }), steps);
  }
  await drawnNow(page);
  const drawn = await page.evaluate(() => {
    const panel = document.querySelector('snake-lab').runsPanel;
    const { news: _, ...request } = panel.drawn.request;
    return { request, summaries: panel.drawn.summaries, versus: [...panel.versus.tBodies[0].rows].map((r) => [...r.cells].map((c) => c.textContent)) };
  });
  const { lab, config, seeds, sweep, metrics, curveEvery, resamples, finalRecords, seed, steps } = drawn.request;
  assert.deepEqual(steps, Array(6).fill(10000), 'every run took the steps asked for');
  assert.deepEqual(sweep.values[1], 0.5);
  const own = metrics.map((metric) => {
    const experiment = new wasm.Experiment({ lab, config, seeds, sweep, metric, curve_every: curveEvery, resamples, permutations: resamples, final_records: finalRecords, seed });
    for (const n of advances) experiment.advance(n);
    const summary = experiment.summary();
    experiment.free();
    return summary;
  });
  assert.deepStrictEqual(drawn.summaries, own, "the page's summaries are not the Experiment's");
  own.forEach((summary, i) => assert.equal(drawn.versus[i][1], fixed(summary.comparisons[0].finals.difference), `${metrics[i]}: A − B`));
  assert.ok(own.some((s) => s.comparisons[0].finals.difference !== 0), 'the two learning rates end alike: a comparison of nothing');
  assert.deepEqual(problems, []);
  await page.close();
});

test('a comparison the plan refuses is named in the lab; a malformed attribute too', async () => {
  const { page } = await labPage('runs="2" compare="learning.rate:0.5"');
  await page.waitForFunction(() => !document.querySelector('snake-lab')?.shadowRoot.querySelector('.error').hidden, null, { timeout: 30000 });
  const error = await page.evaluate(() => document.querySelector('snake-lab').shadowRoot.querySelector('.error').textContent);
  assert.match(error, /^compare: .*`learning\.rate` is not a setting: learning has no `rate`/);
  await page.close();
  const bad = await labPage('runs="2" compare="learning.learning_rate"');
  await bad.page.waitForFunction(() => document.querySelector('snake-lab')?.view?.frame);
  const state = await bad.page.evaluate(() => ({ error: document.querySelector('snake-lab').shadowRoot.querySelector('.error').textContent }));
  assert.equal(state.error, "compare must be a setting's path and B's value, as 'learning.learning_rate:0.5', got 'learning.learning_rate'");
  await bad.page.close();
});

// The pictures of A vs B (4 seeds × 2 learning rates, seed lines on), desktop and 390 px wide,
// into target/screenshots/; axe-core on the page with its panel showing.
test('A vs B on the maze, desktop and 390 px wide; axe-core finds no serious or critical violation', { timeout: 400000 }, async () => {
  for (const [name, viewport] of [['', { width: 1280, height: 800 }], ['-390px', { width: 390, height: 900 }]]) {
    const { page, problems } = await labPage(`runs="4" compare="${COMPARE}" speed="max"`, viewport);
    await built(page);
    await page.locator('snake-lab').getByRole('button', { name: 'Train', exact: true }).click();
    await page.locator('snake-lab').locator('[data-act=seed-lines]').check();
    await waitUntil('every run has 60 episodes', async () => (await runCounts(page)).records.every((n) => n >= 60), { timeout: 120000, interval: 250 });
    await page.locator('snake-lab').getByRole('button', { name: 'Pause' }).click();
    await drawnNow(page);
    const shown = await page.evaluate(() => {
      const lab = document.querySelector('snake-lab');
      const { bands, versus } = lab.runsPanel;
      return {
        bands: bands.map((b) => ({ groups: b.chart.data.groups.length, lines: b.chart.data.lines.length })),
        versus: versus.tBodies[0]?.rows.length ?? 0,
        error: lab.shadowRoot.querySelector('.error').hidden ? null : lab.shadowRoot.querySelector('.error').textContent,
        wide: document.documentElement.scrollWidth > document.documentElement.clientWidth,
      };
    });
    assert.deepEqual(shown, { bands: [{ groups: 2, lines: 8 }, { groups: 2, lines: 8 }], versus: 2, error: null, wide: false });
    await robotScreenshot(page.locator('snake-lab'), `maze-compare${name}`);
    if (name === '') {
      await page.addScriptTag({ path: AXE });
      const violations = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations
        .filter((v) => v.impact === 'serious' || v.impact === 'critical')
        .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => JSON.stringify(n.target)).join(' ')}`));
      assert.deepEqual(violations, []);
    }
    assert.deepEqual(problems, []);
    await page.close();
  }
});
