// A lab's experiment on the page: the "runs" control beside the host controls and, with more
// than one run, the panel under the view: mean or IQM, the seeds' lines, the seed the canvas
// shows, a comparison of two values of one setting ("compare", or the `compare` attribute), a
// table of every run's final values and, comparing, "A vs B". It keeps every run's records as
// their frames arrive (the view's `records(frame, info)`), asks the package's Rust summary
// (summary.js) for each learning chart the view names (`runCurves()`: the Rust lab, the record
// number's name and each chart's record field) every so often while they train, and draws its
// band (one per setting when comparing) in place of the view's own chart. The element owns one.
import { BandChart } from '../chart.js';
import { el } from '../tasks/ui.js';
import { MAX_RUNS, RunRecords, comparableSettings, curveEvery, parseCompare, parseRuns, parseValue, valueAt } from './plan.js';
import { RunSet } from './run-set.js';
import { Summaries } from './summary.js';
import { comparisonTable, finalsTable, valueText } from './tables.js';

// How often the band is recomputed while the runs train.
const REFRESH_MS = 1000;
// Bootstrap resamples per interval, the Rust experiment's default.
const RESAMPLES = 2000;
// Records a run's final value averages, the Rust experiment's default.
const FINAL_RECORDS = 10;

// Names each experiment's records for the summary worker's copy.
let nextRecordsId = 1;

// A comparison's settings, by index.
const LETTERS = ['A', 'B'];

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
    // The comparison: a setting of the lab's config (Rust's, from the first run's info) and B's
    // value; A is the lab's own.
    this.compareSetting = el('select', { 'data-act': 'compare-setting' }, new Option('nothing', ''));
    this.compareSetting.onchange = () => this.pickSetting();
    this.compareA = el('span', { class: 'compare-a' });
    this.compareB = el('input', { type: 'text', size: '8', 'data-act': 'compare-value', 'aria-label': "B's value" });
    this.compareB.onchange = () => this.setCompare();
    this.compareRow = el('div', { class: 'row compare' },
      el('label', {}, 'compare ', this.compareSetting), this.compareA,
      el('label', { title: "the compared setting's value B (JSON, or an enum's name)" }, 'B = ', this.compareB));
    this.versus = el('table', { class: 'finals versus' });
    this.versusNote = el('p', { class: 'runs-note' });
    this.versusBlock = el('div', { class: 'versus-block', hidden: '' },
      el('h3', {}, 'A vs B ', el('small', {}, "the difference of the runs' final values")), this.versusNote, this.versus);
    this.element = el('div', { class: 'runs', part: 'runs', hidden: '' },
      el('div', { class: 'row' },
        el('label', {}, 'charts show ', this.centre, ' with its 95 % interval'),
        el('label', {}, this.seedLines, ' seed lines'),
        el('label', {}, 'canvas shows ', this.shownSeed)),
      this.compareRow,
      this.note,
      this.versusBlock,
      el('h3', {}, 'Finals per run ', el('small', {}, `mean of each run's last ${FINAL_RECORDS} records`)), this.finals);
    this.wanted = 1;
    // The comparison the next lab is built with: `{path, a, b}` (a: undefined for the lab's
    // own value), or null.
    this.compare = null;
  }

  // The runs the experiment has: a run per seed, twice when comparing.
  get total() {
    return this.wanted * (this.compare ? 2 : 1);
  }

  // The comparison a `compare` attribute asks for (plan.js `parseCompare`; an Error naming
  // `compare` otherwise, the comparison kept).
  wantCompare(text) {
    this.compare = parseCompare(text);
    this.showCompare();
    return this.compare;
  }

  // The comparison a build has: a link's, else the attribute's or control's.
  compareFor(given) {
    if (given) {
      this.compare = given;
      this.showCompare();
    }
    return this.compare;
  }

  // The compare control as `this.compare` says (the setting's option is added when the menu
  // does not list it yet: a build reads the menu's settings from its lab).
  showCompare() {
    const path = this.compare?.path ?? '';
    if (path && ![...this.compareSetting.options].some((o) => o.value === path)) this.compareSetting.add(new Option(path, path));
    this.compareSetting.value = path;
    this.compareB.value = this.compare ? valueText(this.compare.b) : '';
    this.compareB.disabled = !this.compare && this.compareSetting.value === '';
  }

  // A setting was picked: B starts as the other truth value of a true/false one, blank (to be
  // typed) otherwise; the lab is rebuilt once B is there ("nothing" rebuilds without one).
  pickSetting() {
    const path = this.compareSetting.value;
    const a = valueAt(this.runSet?.infos[0]?.config, path);
    this.compareA.textContent = path ? `A = ${valueText(a)} (the lab's)` : '';
    this.compareB.disabled = path === '';
    this.compareB.value = typeof a === 'boolean' ? String(!a) : '';
    if (path === '' || this.compareB.value !== '') this.setCompare();
    else this.compareB.focus();
  }

  // The compare control changed: the lab is rebuilt comparing its setting at B (or not at all).
  setCompare() {
    const path = this.compareSetting.value;
    const text = this.compareB.value.trim();
    if (path !== '' && text === '') return;
    this.compare = path === '' ? null : { path, a: undefined, b: parseValue(text) };
    if (this.total > MAX_RUNS) {
      this.lab.showError(`compare: ${this.wanted} runs × 2 settings are over the ${MAX_RUNS} runs an experiment may hold`);
      this.compare = null;
      this.showCompare();
      return;
    }
    this.lab.reset();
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

  // A saved lab continues with the runs it had: its count is kept beside its saves. (A
  // comparison continues on reload from its `compare` attribute, whose B runs save under keys
  // naming it; one set with the control starts A's runs only.)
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
    this.runSet = new RunSet(this.url('./worker.js'), {
      runs,
      cores: Math.max(1, cores - 1),
      onRunFrame: (run, frame, info) => this.onRunFrame(run, frame, info),
      plan: (plan) => this.summaries.runConfigs({ lab: this.curves().lab, ...plan }),
    });
    this.records = new RunRecords(runs, this.curves().x);
    this.element.hidden = false;
    const { workerCount } = this.runSet;
    const [least, most] = [Math.floor(runs / workerCount), Math.ceil(runs / workerCount)];
    const share = runs === workerCount ? 'one run each'
      : workerCount === 1 ? `it steps the ${runs} runs one after another within every frame's time slice`
        : `runs dealt out in turn (run i to worker i mod ${workerCount}), each worker stepping its ${least === most ? most : `${least} or ${most}`} runs one after another within every frame's time slice`;
    const compared = this.compare ? ` (${runs / 2} seeds × 2 values of ${this.compare.path}, each run's config from the package's Rust plan)` : '';
    this.note.textContent = `${runs} runs${compared} in ${workerCount} worker${workerCount === 1 ? '' : 's'} (this browser reports ${cores} logical cores; one is left to the page): ${share}. `
      + 'Every run is saved in this browser; on reload every run continues. The bands, the finals and A vs B are the package\'s Rust experiment summary of the runs\' recorded histories.';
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
    if (this.runSet && this.previous?.runs.length === this.runSet.runs) this.records = this.previous;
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
    this.versus.replaceChildren();
    if (!this.runSet) return;
    const letters = this.letters();
    this.shownSeed.replaceChildren(...this.runSet.seeds.map((seed, run) => new Option(`${letters ? `${letters[this.runSet.settings[run].setting]} ` : ''}seed ${seed}${run === 0 ? ' (first run)' : ''}`, String(run))));
    this.shownSeed.value = String(this.runSet.shown);
    this.listSettings();
    const { sweep } = this.runSet;
    this.versusBlock.hidden = !sweep;
    this.versusNote.textContent = sweep ? `${sweep.path}: A = ${valueText(sweep.values[0])}, B = ${valueText(sweep.values[1])}; A − B of the runs' means with its 95 % bootstrap interval, and a permutation test's p that the two share one distribution (the package's Rust summary).` : '';
    this.buildBands();
    this.refreshSoon();
  }

  // The settings the compare menu offers: those of the first run's effective config (Rust's),
  // each with its value (A's).
  listSettings() {
    const config = this.runSet.infos[0]?.config;
    const settings = comparableSettings(config);
    const chosen = this.compare?.path ?? '';
    this.compareSetting.replaceChildren(new Option('nothing', ''), ...settings.map(({ path, value }) => new Option(`${path} (${valueText(value)})`, path)));
    this.showCompare();
    const a = this.runSet.sweep?.values[0] ?? valueAt(config, chosen);
    this.compareA.textContent = chosen ? `A = ${valueText(a)}${this.compare?.a === undefined ? " (the lab's)" : ''}` : '';
  }

  // The settings' names ('A', 'B') when comparing, else null.
  letters() {
    return this.runSet?.sweep ? LETTERS : null;
  }

  // Each of the view's learning charts gets a band chart in its place (a band per setting).
  buildBands() {
    const { x, charts } = this.curves();
    const { sweep, settings } = this.runSet;
    const groups = sweep ? sweep.values.map((v, s) => `${LETTERS[s]} (${valueText(v)})`) : [null];
    const groupOf = settings?.map((s) => s.setting) ?? null;
    this.bands = charts.map(({ chart: live, metric }) => {
      const container = live.plot.root.parentElement;
      const chart = new BandChart(container, { title: live.plot.root.querySelector('.u-title')?.textContent ?? metric, xLabel: x, seeds: this.runSet.seeds, groups, groupOf, shown: this.runSet.shown });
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
  // experiment of the first run's effective config (less its seed) on the runs' seeds, with a
  // comparison's sweep of its two values.
  request() {
    const { lab, x } = this.curves();
    const { seed: _, ...config } = this.runSet.infos[0]?.config ?? {};
    const { sweep, settings } = this.runSet;
    const runSeeds = [...this.runSet.seeds];
    const runSettings = settings?.map((s) => s.setting) ?? runSeeds.map(() => 0);
    const seeds = this.experimentSeeds();
    const steps = [...this.runSet.steps];
    // The summary worker keeps its own copy of the records: it is handed what is new, or all
    // of them when it is a new worker (the last one stopped).
    const worker = this.summaries.ensure();
    if (this.records.worker !== worker) {
      this.records.resend();
      Object.assign(this.records, { id: nextRecordsId++, worker });
    }
    return {
      lab, x, config, seeds, ...(sweep ? { sweep } : {}), runSeeds, runSettings, steps, metrics: this.bands.map((b) => b.metric),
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

  // The last summaries on the band charts and in the tables. Each setting's curve has the
  // record numbers its own runs have all reached; the chart's x is those every setting's curve
  // has, so a comparison's bands span what every run has reached, as one setting's band does
  // (a setting far ahead would otherwise squeeze the other's learning into the chart's left
  // edge).
  draw() {
    if (!this.drawn) return;
    const { summaries, records } = this.drawn;
    const centre = this.centre.value;
    this.bands.forEach((band, i) => {
      const curves = summaries[i].settings.map((s) => s.curve);
      const x = curves[0].x.filter((n) => curves.every((c) => c.x.includes(n)));
      const interval = (p) => p[`${centre}_interval`];
      const groups = curves.map(({ x: at, points }) => {
        const byX = new Map(at.map((n, j) => [n, points[j]]));
        const pick = (f) => x.map((n) => f(byX.get(n)));
        return { centre: pick((p) => p[centre]), low: pick((p) => interval(p).low), high: pick((p) => interval(p).high) };
      });
      band.chart.setData({ x, groups, lines: this.runSet.seeds.map((_, run) => records.at(run, band.metric, x)), label: centre === 'iqm' ? 'IQM' : 'mean' });
    });
    const metrics = this.bands.map((b) => b.metric);
    this.finals.replaceChildren(...finalsTable(summaries, metrics, { centre, shown: this.runSet.shown, letters: this.letters() }));
    if (this.runSet.sweep) this.versus.replaceChildren(...comparisonTable(summaries, metrics));
  }

  // The experiment's seeds, each once (a comparison runs each on both settings).
  experimentSeeds() {
    const { seeds, sweep } = this.runSet;
    return sweep ? seeds.slice(0, seeds.length / 2) : [...seeds];
  }

  // The experiment a shared link carries: its seeds, and a comparison's sweep of its two values.
  shared() {
    if (!this.runSet) return undefined;
    const { sweep } = this.runSet;
    return { seeds: this.experimentSeeds(), ...(sweep ? { sweep: { path: sweep.path, values: [...sweep.values] } } : {}) };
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
