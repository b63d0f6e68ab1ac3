// A lab's "runs" control, in Debian's headless Chromium: `runs="3"` on the maze trains three
// seeds (three different histories, every one in the CSV with its run and seed), Pause stops
// every run (the labs' own histories stop growing), and the band drawn on each learning chart is
// the package's Rust summary of exactly those histories, computed again here in Node from the
// CSV. Then the maze and crawler with `runs="8"` at desktop and phone width, for the README's
// pictures; the frame intervals and the 8-run maze's wall-clock are reported, not gated.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { blankPage, robotScreenshot, waitUntil } from './browser.mjs';
import { animationFrames, frameStats, recordFrames } from './frames.mjs';
import * as wasm from '../../pkg/node.js';
import { summarize } from '../../www/runs/summarize.js';

const PAGE = '/runs-test.html';
const html = (task, runs, extra = '') => `<!doctype html><meta charset="utf-8"><meta name="viewport" content="width=device-width">
<script type="module" src="/www/snake-lab.js"></script><snake-lab task="${task}" runs="${runs}" ${extra}></snake-lab>`;

async function labPage(task, runs, extra = '', viewport = null) {
  const { page, problems, url } = await blankPage(viewport ? { viewport } : {});
  await page.route(`**${PAGE}`, (route) => route.fulfill({ contentType: 'text/html', body: html(task, runs, extra) }));
  await page.goto(url(PAGE));
  await page.waitForFunction(() => document.querySelector('snake-lab')?.runsPanel?.runSet?.seeds);
  return { page, problems };
}

// Each run's records kept by the page, and the steps the runs have taken.
const runCounts = (page) => page.evaluate(() => {
  const { records, runSet } = document.querySelector('snake-lab').runsPanel;
  return { records: records.runs.map((r) => r.count), steps: [...runSet.steps] };
});

// The CSV the Download CSV button gets: every run's episodes, run and seed first.
const csvFiles = (page) => page.evaluate(() => document.querySelector('snake-lab').command('historyCsv'));

// The merged maze CSV as the summary's histories (the maze view names `reward` `total_reward`,
// as the Rust lab's records do), by run.
function historiesFromCsv(csv, runs) {
  const [header, ...rows] = csv.trim().split('\n');
  const names = header.split(',');
  assert.deepEqual(names.slice(0, 3), ['run', 'seed', 'episode']);
  const out = Array.from({ length: runs }, () => ({ seed: null, first: null, fields: {} }));
  for (const row of rows) {
    const values = row.split(',').map(Number);
    const run = out[values[0]];
    run.seed = values[1];
    run.first ??= values[2];
    names.slice(3).forEach((name, i) => {
      const field = name === 'reward' ? 'total_reward' : name;
      (run.fields[field] ??= []).push(values[3 + i]);
    });
  }
  return out;
}

test('runs="3" on the maze: three seeds, every run in the CSV, Pause stops all, the band is the package summary of their histories', { timeout: 180000 }, async () => {
  const { page, problems } = await labPage('maze', 3, 'speed="max"');
  const lab = page.locator('snake-lab');
  const seeds = await page.evaluate(() => document.querySelector('snake-lab').runsPanel.runSet.seeds);
  assert.equal(seeds.length, 3);
  assert.deepEqual(seeds, [seeds[0], seeds[0] + 1, seeds[0] + 2]);
  await lab.getByRole('button', { name: 'Train', exact: true }).click();
  await waitUntil('every run has 40 episodes', async () => (await runCounts(page)).records.every((n) => n >= 40), { timeout: 60000 });

  // Pause stops every run: once no request is in flight, no run's lab (asked for its own
  // history) nor the page's records move over the next 60 animation frames.
  await lab.getByRole('button', { name: 'Pause' }).click();
  await page.waitForFunction(() => { const l = document.querySelector('snake-lab'); return !l.hasAttribute('running') && !l.inFlight; });
  const paused = await runCounts(page);
  const [before] = await csvFiles(page);
  await animationFrames(page, 60);
  assert.deepEqual(await runCounts(page), paused, 'a run trained on after Pause');
  const [file] = await csvFiles(page);
  assert.equal(file.csv, before.csv, "a run's lab trained on after Pause");

  // The CSV holds every run, each its own history under its own seed.
  assert.equal(file.file, 'maze-episodes.csv');
  const histories = historiesFromCsv(file.csv, 3);
  assert.deepEqual(histories.map((h) => h.seed), seeds);
  assert.deepEqual(histories.map((h) => h.fields.steps.length), paused.records);
  const starts = histories.map((h) => JSON.stringify(h.fields.steps.slice(0, 40)));
  assert.equal(new Set(starts).size, 3, 'two runs have the same first 40 episodes');

  // The band drawn is the package's summary of exactly those histories.
  await page.waitForFunction(() => {
    const panel = document.querySelector('snake-lab').runsPanel;
    return panel.drawn?.records === panel.records && !panel.inFlight && !panel.timer;
  }, null, { timeout: 20000 });
  const drawn = await page.evaluate(() => {
    const panel = document.querySelector('snake-lab').runsPanel;
    const { news: _, ...request } = panel.drawn.request;
    return {
      request,
      runs: panel.drawn.records.histories(request.seeds, request.steps),
      bands: panel.bands.map((b) => ({ metric: b.metric, ...b.chart.data })),
      finals: panel.finals.textContent,
    };
  });
  assert.deepEqual(drawn.runs.map(({ seed, first, fields }) => ({ seed, first, fields })), histories, 'the summarised histories are not the CSV');
  const expected = summarize(wasm, { ...drawn.request, runs: histories.map((h, run) => ({ ...h, steps: drawn.request.steps[run] })) });
  assert.deepEqual(drawn.bands.map((b) => b.metric), ['steps', 'total_reward']);
  drawn.bands.forEach((band, i) => {
    const { x, points } = expected[i].settings[0].curve;
    assert.ok(x.length >= 2, `${band.metric}: a curve of ${x.length} points`);
    assert.deepEqual(band.x, x, `${band.metric}: x`);
    assert.equal(band.groups.length, 1, `${band.metric}: one band without a comparison`);
    const [{ centre, low, high }] = band.groups;
    assert.deepEqual(centre, points.map((p) => p.iqm), `${band.metric}: the IQM drawn`);
    assert.deepEqual(low, points.map((p) => p.iqm_interval.low), `${band.metric}: the band's low edge`);
    assert.deepEqual(high, points.map((p) => p.iqm_interval.high), `${band.metric}: the band's high edge`);
    assert.ok(points.some((p) => p.iqm_interval.high > p.iqm_interval.low), `${band.metric}: a band of no width`);
  });
  for (const run of expected[0].settings[0].runs) assert.ok(drawn.finals.includes(String(run.seed)), `finals table lacks seed ${run.seed}`);

  // And it is what the package's own Experiment of those seeds reports, trained here in Node as
  // far as the page's furthest run (a curve's point at a record number is the same however far
  // the runs went: each is drawn from its own stream).
  const { config, resamples, finalRecords, seed, steps } = drawn.request;
  const experiment = new wasm.Experiment({ lab: 'maze', config, seeds, metric: 'steps', curve_every: 1, resamples, permutations: resamples, final_records: finalRecords, seed });
  for (let left = Math.max(...steps); left > 0; left -= 1_000_000) experiment.advance(Math.min(left, 1_000_000));
  const own = experiment.summary().settings[0].curve;
  experiment.free();
  const ownAt = new Map(own.x.map((n, i) => [n, own.points[i]]));
  const band = drawn.bands[0];
  band.x.forEach((n, i) => {
    const point = ownAt.get(n);
    assert.ok(point, `the Experiment has no point at episode ${n}`);
    const [{ centre, low, high }] = band.groups;
    assert.deepEqual([centre[i], low[i], high[i]], [point.iqm, point.iqm_interval.low, point.iqm_interval.high], `episode ${n}`);
  });

  // The canvas shows the seed chosen in the menu: the view gets that run's lab.
  await lab.locator('[data-act=shown-seed]').selectOption({ label: `seed ${seeds[2]}` });
  await page.waitForFunction((seed) => document.querySelector('snake-lab').view.info.config.seed === seed, seeds[2]);

  // Copy link carries the runs' seeds; a page opened at it (whose own `runs` says 1) builds
  // the same three runs.
  await lab.getByRole('button', { name: 'Copy link' }).click();
  const link = await lab.locator('textarea.shared').inputValue();
  const shared = JSON.parse(new URLSearchParams(new URL(link).hash.slice(1)).get('maze'));
  assert.deepEqual(shared.experiment, { seeds });
  assert.equal(shared.seed, seeds[0]);
  const other = await blankPage();
  await other.page.route(`**${PAGE}`, (route) => route.fulfill({ contentType: 'text/html', body: html('maze', 1) }));
  await other.page.goto(link);
  await other.page.waitForFunction(() => document.querySelector('snake-lab')?.runsPanel?.runSet?.seeds);
  assert.deepEqual(await other.page.evaluate(() => document.querySelector('snake-lab').runsPanel.runSet.seeds), seeds);
  assert.deepEqual(other.problems, []);
  await other.page.close();
  assert.deepEqual(problems, []);
  await page.close();
});

test('every run of an experiment is saved, and a reload continues every one', { timeout: 120000 }, async () => {
  const { page, problems } = await labPage('maze', 3, 'speed="max"');
  await page.locator('snake-lab').getByRole('button', { name: 'Train', exact: true }).click();
  // Saves come every few seconds while a lab trains (the first at its first chunk, before any
  // episode ends): train until every run has finished episodes, then until every run has saved
  // since, so the saves hold episodes to continue.
  await waitUntil('every run has finished episodes', async () => (await runCounts(page)).records.every((n) => n > 0), { timeout: 60000, interval: 200 });
  const since = await page.evaluate(() => Date.now());
  await waitUntil('every run has saved since', () => page.evaluate(async (since) => {
    const lab = document.querySelector('snake-lab');
    return lab.runsPanel.runSet.infos.length === 3 && (await Promise.all([0, 1, 2].map((run) => lab.runsPanel.runSet.toRun(run, { type: 'command', name: 'savedStatus', args: {} }))))
      .every((reply) => reply.result?.savedAt > since);
  }, since), { timeout: 60000, interval: 500 });
  await page.locator('snake-lab').getByRole('button', { name: 'Pause' }).click();
  const seeds = await page.evaluate(() => document.querySelector('snake-lab').runsPanel.runSet.seeds);
  await page.reload();
  await page.waitForFunction(() => document.querySelector('snake-lab')?.runsPanel?.runSet?.infos.every((info) => info));
  const after = await page.evaluate(() => {
    const { runSet, records } = document.querySelector('snake-lab').runsPanel;
    return { seeds: runSet.seeds, restored: runSet.infos.map((info) => info.restored), records: records.runs.map((r) => r.count) };
  });
  assert.deepEqual(after.seeds, seeds);
  assert.deepEqual(after.restored, [true, true, true], 'a run started over instead of continuing its save');
  assert.ok(after.records.every((n) => n > 0), `restored runs' episodes: ${after.records}`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a bad runs attribute is named in the lab, which builds one run', async () => {
  const { page, url } = await blankPage();
  await page.route(`**${PAGE}`, (route) => route.fulfill({ contentType: 'text/html', body: html('maze', 'eight') }));
  await page.goto(url(PAGE));
  await page.waitForFunction(() => document.querySelector('snake-lab')?.view?.frame);
  const state = await page.evaluate(() => {
    const lab = document.querySelector('snake-lab');
    return { error: lab.shadowRoot.querySelector('.error').textContent, runSet: Boolean(lab.runsPanel.runSet), panel: lab.runsPanel.element.hidden };
  });
  assert.deepEqual(state, { error: "runs must be a whole number from 1 to 64, got 'eight'", runSet: false, panel: true });
  await page.close();
});

// The pictures of the maze and the crawler with 8 runs (band, seed lines, finals), desktop and
// 390 px wide, into target/screenshots/; with the frame intervals while the 8 runs train.
for (const task of ['maze', 'crawler']) {
  test(`runs="8" on the ${task}: band, seed lines and finals, desktop and 390 px wide`, { timeout: 600000 }, async () => {
    for (const [name, viewport] of [['', { width: 1150, height: 1000 }], ['-390px', { width: 390, height: 900 }]]) {
      const { page, problems } = await labPage(task, 8, `speed="max"${task === 'crawler' ? ' budget="2000"' : ''}`, viewport);
      const t0 = Date.now();
      await page.locator('snake-lab').getByRole('button', { name: 'Train', exact: true }).click();
      await page.locator('snake-lab').locator('[data-act=seed-lines]').check();
      await page.waitForFunction(() => document.querySelector('snake-lab').frameTimes.length > 0);
      const enough = task === 'maze' ? 40 : 3;
      await waitUntil(`every run has ${enough} episodes`, async () => (await runCounts(page)).records.every((n) => n >= enough), { timeout: 240000, interval: 250 });
      await page.waitForFunction(() => document.querySelector('snake-lab').runsPanel.drawn, null, { timeout: 20000 });
      // Every animation frame's interval over 5 s while the 8 runs train and the band refreshes.
      await recordFrames(page);
      await page.waitForTimeout(5000);
      const frames = await frameStats(page);
      console.log(`${task}, 8 runs${name}: ${enough} episodes in every run after ${Date.now() - t0} ms; frame intervals over 5 s of training (reported, not gated): ${JSON.stringify(frames)}`);
      // What the picture shows: a band on every learning chart, 8 seed lines, 8 finals and
      // their aggregate, no error.
      const shown = await page.evaluate(() => {
        const lab = document.querySelector('snake-lab');
        const { bands, finals } = lab.runsPanel;
        return {
          bands: bands.map((b) => ({ points: b.chart.data?.x.length ?? 0, lines: b.chart.data?.lines.length ?? 0, shownLines: b.chart.plot.series.slice(4).filter((s) => s.show).length })),
          finals: finals.tBodies[0]?.rows.length ?? 0,
          error: lab.shadowRoot.querySelector('.error').hidden ? null : lab.shadowRoot.querySelector('.error').textContent,
        };
      });
      assert.equal(shown.error, null);
      assert.equal(shown.finals, 9, 'a finals row per seed and the aggregate');
      assert.equal(shown.bands.length, 2);
      for (const band of shown.bands) assert.ok(band.points >= 2 && band.lines === 8 && band.shownLines === 8, JSON.stringify(band));
      await robotScreenshot(page.locator('snake-lab'), `${task}-runs8${name}`);
      // The experiment's wall-clock (desktop only): every run at a number of steps.
      if (name === '') {
        const steps = task === 'maze' ? 200000 : 1000;
        await waitUntil(`every run has taken ${steps} steps`, async () => (await runCounts(page)).steps.every((n) => n >= steps), { timeout: 240000, interval: 250 });
        const at = await runCounts(page);
        console.log(`${task}, 8 runs: ${steps} steps in every run after ${Date.now() - t0} ms (reported, not gated); episodes per run ${JSON.stringify(at.records)}`);
      }
      assert.deepEqual(problems, []);
      await page.close();
    }
  });
}
