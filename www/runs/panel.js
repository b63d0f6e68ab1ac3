// A lab's experiment on the page: the "runs" control beside the host controls and, with more
// than one run, the panel under the view: mean or IQM, the seeds' lines, the seed the canvas
// shows, and a table of every seed's final values. It keeps every run's records as their frames
// arrive (the view's `records(frame, info)`), asks the package's Rust summary (summary.js) for
// each learning chart the view names (`runCurves()`: the Rust lab, the record number's name and
// each chart's record field) every so often while they train, and draws its band in place of the
// view's own chart. The element owns one.
import { BandChart } from '../chart.js';
import { el } from '../tasks/ui.js';
import { MAX_RUNS, RunRecords, curveEvery, parseRuns } from './plan.js';
import { RunSet } from './run-set.js';
import { Summaries } from './summary.js';

// How often the band is recomputed while the runs train.
const REFRESH_MS = 1000;
// Bootstrap resamples per interval, the Rust experiment's default.
const RESAMPLES = 2000;
// Records a run's final value averages, the Rust experiment's default.
const FINAL_RECORDS = 10;

// Names each experiment's records for the summary worker's copy.
let nextRecordsId = 1;

const fixed = (v) => (v == null || Number.isNaN(v) ? '–' : Math.abs(v) >= 100 ? v.toFixed(0) : v.toFixed(2));

export class RunsPanel {
  // `lab`: the element; `url(path)`: one of its own files.
  constructor(lab, url) {
    this.lab = lab;
    this.url = url;
    this.runSet = null;
    this.records = null;
    this.bands = [];
    this.summaries = new Summaries(url('./runs/summary-worker.js'));
    this.runsInput = el('input', { type: 'number', min: '1', max: String(MAX_RUNS), value: '1', size: '3', 'data-act': 'runs', part: 'control' });
    this.runsInput.onchange = () => this.setRuns(this.runsInput.value);
    this.control = el('label', { title: 'train this many seeds at once; the charts show their mean or IQM with its 95 % interval' }, 'runs ', this.runsInput);
    this.centre = el('select', { 'data-act': 'centre' }, new Option('IQM', 'iqm'), new Option('mean', 'mean'));
    this.centre.onchange = () => this.draw();
    this.seedLines = el('input', { type: 'checkbox', 'data-act': 'seed-lines' });
    this.seedLines.onchange = () => this.bands.forEach((b) => b.chart.showSeedLines(this.seedLines.checked));
    this.shownSeed = el('select', { 'data-act': 'shown-seed' });
    this.shownSeed.onchange = () => this.runSet?.show(Number(this.shownSeed.value));
    this.note = el('p', { class: 'runs-note' });
    this.finals = el('table', { class: 'finals' });
    this.element = el('div', { class: 'runs', part: 'runs', hidden: '' },
      el('div', { class: 'row' },
        el('label', {}, 'charts show ', this.centre, ' with its 95 % interval'),
        el('label', {}, this.seedLines, ' seed lines'),
        el('label', {}, 'canvas shows ', this.shownSeed)),
      this.note,
      el('h3', {}, 'Finals per seed ', el('small', {}, `mean of each run's last ${FINAL_RECORDS} records`)), this.finals);
    this.wanted = 1;
  }

  // The runs the next lab is built with: a whole number 1 ..= MAX_RUNS (an Error naming `runs`
  // otherwise, the count kept).
  want(value) {
    this.wanted = parseRuns(value);
    this.runsInput.value = String(this.wanted);
    return this.wanted;
  }

  // The runs a build of `config` has: a link's seeds, else (a page opening on a saved lab,
  // without a `runs` attribute) as many as were saved, else the control's.
  runsFor(config, seeds) {
    if (seeds) return this.want(seeds.length);
    if (config.restore && config.store && !this.lab.hasAttribute('runs')) {
      let saved = null;
      try {
        saved = Number(localStorage.getItem(`snakelab-runs:${config.store}`));
      } catch {
        // No local storage: one run continues.
      }
      if (Number.isInteger(saved) && saved > 1 && saved <= MAX_RUNS) return this.want(saved);
    }
    return this.wanted;
  }

  // A saved lab continues with the runs it had: its count is kept beside its saves.
  remember(config) {
    if (!config.store) return;
    try {
      if (this.wanted > 1) localStorage.setItem(`snakelab-runs:${config.store}`, String(this.wanted));
      else localStorage.removeItem(`snakelab-runs:${config.store}`);
    } catch {
      // A browser that keeps no local storage continues one run, as the note does not promise.
    }
  }

  // The control changed: the lab is rebuilt with that many runs.
  setRuns(value) {
    try {
      this.want(value);
    } catch (err) {
      this.runsInput.value = String(this.wanted);
      this.lab.showError(err.message);
      return;
    }
    this.lab.reset();
  }

  // The worker(s) for `runs` runs: the element's own worker for one, a RunSet for more.
  startWorkers(runs, startOne) {
    this.stop();
    if (runs === 1) {
      this.element.hidden = true;
      return startOne();
    }
    // One core is left to the page (its clock, drawing and the summary): on two cores, two busy
    // run workers made its frames 180 ms apart where one kept them at 16.7 ms (8 maze runs).
    const cores = navigator.hardwareConcurrency || 1;
    this.runSet = new RunSet(this.url('./worker.js'), { runs, cores: Math.max(1, cores - 1), onRunFrame: (run, frame, info) => this.onRunFrame(run, frame, info) });
    this.records = new RunRecords(runs, this.curves().x);
    this.element.hidden = false;
    const { workerCount } = this.runSet;
    const [least, most] = [Math.floor(runs / workerCount), Math.ceil(runs / workerCount)];
    const share = runs === workerCount ? 'one run each'
      : workerCount === 1 ? `it steps the ${runs} runs one after another within every frame's budget`
        : `runs dealt out in turn (run i to worker i mod ${workerCount}), each worker stepping its ${least === most ? most : `${least} or ${most}`} runs one after another within every frame's budget`;
    this.note.textContent = `${runs} runs in ${workerCount} worker${workerCount === 1 ? '' : 's'} (this browser reports ${cores} logical cores; one is left to the page): ${share}. `
      + 'Every run is saved in this browser; on reload every run continues. The band and the finals are the package\'s Rust experiment summary of the runs\' recorded histories.';
    return this.runSet;
  }

  // A new lab is being built (Reset, Restart, a new runs count): its records start over (the
  // old ones are kept until it is built, since a refused config keeps the old lab).
  beforeBuild() {
    this.failed = null;
    this.previous = this.records;
    if (this.runSet) this.records = new RunRecords(this.runSet.runs, this.curves().x);
  }

  // What the view says its learning charts are (none: no band).
  curves() {
    return this.lab.view.runCurves?.() ?? { lab: null, x: 'episode', charts: [] };
  }

  // The config was refused: the old lab trains on, with its records.
  buildFailed() {
    if (this.runSet && this.previous?.records.length === this.runSet.runs) this.records = this.previous;
    this.runSet?.keepLab();
  }

  // The lab was built: band charts for its runs (none for one run), the seed menu names them.
  afterBuild() {
    this.previous = null;
    for (const band of this.bands) band.chart.destroy();
    for (const { live } of this.bands) live.plot.root.style.display = '';
    this.bands = [];
    this.drawn = null;
    this.finals.replaceChildren();
    if (!this.runSet) return;
    this.shownSeed.replaceChildren(...this.runSet.seeds.map((seed, run) => new Option(`seed ${seed}${run === 0 ? ' (first run)' : ''}`, String(run))));
    this.shownSeed.value = String(this.runSet.shown);
    this.buildBands();
    this.refreshSoon();
  }

  // Each of the view's learning charts gets a band chart in its place.
  buildBands() {
    const { x, charts } = this.curves();
    this.bands = charts.map(({ chart: live, metric }) => {
      const container = live.plot.root.parentElement;
      const chart = new BandChart(container, { title: live.plot.root.querySelector('.u-title')?.textContent ?? metric, xLabel: x, seeds: this.runSet.seeds, shown: this.runSet.shown });
      live.plot.root.after(chart.plot.root);
      live.plot.root.style.display = 'none';
      chart.showSeedLines(this.seedLines.checked);
      return { metric, live, chart };
    });
  }

  onRunFrame(run, frame, info) {
    if (!this.records || !info) return;
    const records = this.lab.view.records?.(frame, info) ?? [];
    if (records.length === 0) return;
    this.records.add(run, records);
    this.refreshSoon();
  }

  // At most one summary every REFRESH_MS, the last records always summarised.
  refreshSoon() {
    if (this.timer || !this.runSet) return;
    const wait = Math.max(0, REFRESH_MS - (performance.now() - (this.refreshedAt ?? 0)));
    this.timer = setTimeout(() => {
      this.timer = null;
      this.refresh();
    }, wait);
  }

  // The Rust summary of the runs as they stand, for each learning chart's field: an
  // experiment of the first run's effective config (less its seed) on the runs' seeds.
  request() {
    const { lab, x } = this.curves();
    const { seed: _, ...config } = this.runSet.infos[0]?.config ?? {};
    const { seeds } = this.runSet;
    const steps = [...this.runSet.steps];
    // The summary worker keeps its own copy of the records: it is handed what is new, or all
    // of them when it is a new worker (the last one stopped).
    const worker = this.summaries.ensure();
    if (this.records.worker !== worker) {
      this.records.resend();
      Object.assign(this.records, { id: nextRecordsId++, worker });
    }
    return {
      lab, x, config, seeds, steps, metrics: this.bands.map((b) => b.metric),
      curveEvery: curveEvery(this.records.shortest), resamples: RESAMPLES, seed: 0, finalRecords: FINAL_RECORDS,
      records: this.records.id, news: this.records.news(),
    };
  }

  async refresh() {
    if (this.inFlight) {
      this.again = true;
      return;
    }
    if (this.bands.length === 0 || this.records.shortest === 0) return;
    this.inFlight = true;
    this.refreshedAt = performance.now();
    const records = this.records;
    try {
      const request = this.request();
      const summaries = await this.summaries.summarize(request);
      if (records !== this.records) return;
      this.drawn = { summaries, records, request };
      this.draw();
    } catch (err) {
      // Once per experiment and reason, not at every refresh.
      if (err.message !== this.failed) this.lab.showError(`The band could not be computed: ${err.message}`);
      this.failed = err.message;
    } finally {
      this.inFlight = false;
      if (this.again) {
        this.again = false;
        this.refreshSoon();
      }
    }
  }

  // The last summaries on the band charts and in the finals table.
  draw() {
    if (!this.drawn) return;
    const { summaries, records } = this.drawn;
    const centre = this.centre.value;
    this.bands.forEach((band, i) => {
      const { x, points } = summaries[i].settings[0].curve;
      const interval = (p) => p[`${centre}_interval`];
      band.chart.setData({
        x,
        centre: points.map((p) => p[centre]),
        low: points.map((p) => interval(p).low),
        high: points.map((p) => interval(p).high),
        lines: this.runSet.seeds.map((_, run) => records.at(run, band.metric, x)),
        label: centre === 'iqm' ? 'IQM' : 'mean',
      });
    });
    this.drawFinals(summaries);
  }

  drawFinals(summaries) {
    const settings = summaries.map((s) => s.settings[0]);
    const head = el('tr', {}, el('th', {}, 'seed'), el('th', {}, 'records'), ...this.bands.map((b) => el('th', {}, b.metric)));
    const rows = settings[0].runs.map((run, r) => el('tr', { class: r === this.runSet.shown ? 'current' : '' },
      el('td', {}, String(run.seed)), el('td', {}, String(run.records)),
      ...settings.map((s) => el('td', {}, fixed(s.runs[r].final_value)))));
    const centre = this.centre.value;
    const all = el('tr', { class: 'aggregate' }, el('th', {}, centre === 'iqm' ? 'IQM' : 'mean'), el('td', {}, ''),
      ...settings.map(({ finals }) => el('td', {}, `${fixed(finals[centre])} [${fixed(finals[`${centre}_interval`].low)}, ${fixed(finals[`${centre}_interval`].high)}]`)));
    this.finals.replaceChildren(el('thead', {}, head), el('tbody', {}, ...rows, all));
  }

  // The experiment a shared link carries: its seeds.
  shared() {
    return this.runSet ? { seeds: [...this.runSet.seeds] } : undefined;
  }

  stop() {
    clearTimeout(this.timer);
    this.timer = null;
    this.runSet = null;
    this.records = null;
  }

  dispose() {
    this.stop();
    this.summaries.terminate();
  }
}
