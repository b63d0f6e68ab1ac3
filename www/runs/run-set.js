// An experiment's runs behind the one-worker interface the element talks to (postMessage,
// onmessage, onerror, onmessageerror, terminate), so the element's clock, requests, Pause and
// Reset work on every run at once. Each run is the task's lab on its own seed (and, with a
// comparison, its own value of the compared setting), in one of at most `cores` module workers
// (www/worker.js, one wasm instance each; the panel gives `navigator.hardwareConcurrency - 1`,
// at least 1, leaving a core to the page); with more runs than workers a worker holds several
// (run i in worker i mod workers, plan.js) and steps them in turn, each with its share of the
// frame's time slice.
//
// Every request goes to every run: `init` builds run i on seed i of the experiment (the first
// run's seed, then the next ones: plan.js `runSeeds`), `advance` runs each, a `command` runs on
// each (so a maze edit or an import applies to the whole experiment) and is answered with the
// shown run's result, except `historyCsv`, answered with every run's rows (run and seed columns
// first). With a comparison (`init`'s `compare`: a setting's path and B's value) there are two
// runs per seed, A's (the lab's own value) then B's, and each run's config is the Rust plan's
// (`plan`, the package's `Experiment.runConfigs` over the first run's effective config). The
// reply the element gets is the shown run's; every run's frames go to `onRunFrame` first, where
// the experiment panel keeps their records. A failure of any run fails the request, naming the
// run and its seed; a worker that dies takes the experiment with it.
import { startModuleWorker } from '../module-worker.js';
import { assignRuns, mergeRunCsv, runSeeds, runStore, valueAt } from './plan.js';

export class RunSet {
  // `url`: the lab worker's module; `runs`: how many (seeds × settings); `cores`: how many
  // workers at most; `onRunFrame(run, frame, info)`: every frame of every run, before the shown
  // one is answered; `plan({config, seeds, sweep})`: resolves to each run's `{setting, value,
  // seed, config}` as the Rust plan builds them (needed for a comparison).
  constructor(url, { runs, cores, onRunFrame, plan = null }) {
    this.runs = runs;
    this.seeds = null;
    // With a comparison: its setting's path and both values, and each run's setting (index and
    // value); null without.
    this.sweep = null;
    this.settings = null;
    this.plan = plan;
    // Counts the labs built: a reply of an earlier lab's request (an advance still in flight at
    // a Reset) does not reach the new lab's records.
    this.generation = 0;
    this.shown = 0;
    this.onRunFrame = onRunFrame;
    this.infos = new Array(runs).fill(null);
    // Learner steps each run has taken since this page built its lab (a summary's `steps`).
    this.steps = new Array(runs).fill(0);
    const { workers, workerOf } = assignRuns(runs, cores);
    this.workerOf = workerOf;
    this.perWorker = Array.from({ length: workers }, (_, w) => workerOf.filter((x) => x === w).length);
    this.pending = new Map();
    this.nextId = 1;
    this.onmessage = null;
    this.onerror = null;
    this.onmessageerror = null;
    this.workers = Array.from({ length: workers }, (_, w) => {
      const worker = startModuleWorker(url);
      worker.onmessage = ({ data }) => this.onReply(data);
      worker.onerror = (e) => {
        e.preventDefault?.();
        this.onerror?.({ message: e.message || `run worker ${w + 1} could not load`, preventDefault() {} });
      };
      worker.onmessageerror = () => this.onmessageerror?.();
      return worker;
    });
  }

  get workerCount() {
    return this.workers.length;
  }

  // One request of the element's: to every run (a trap only to the shown run's worker).
  postMessage(message) {
    if (message.type === 'init') this.init(message);
    else if (message.type === 'trap') this.toRun(this.shown, message).then((reply) => this.answer(message.id, reply));
    else this.toAll(message, message.type === 'advance' ? (run) => ({ sliceMs: message.sliceMs / this.perWorker[this.workerOf[run]] }) : () => ({}))
      .then((replies) => this.answer(message.id, this.combine(message, replies)));
  }

  // The first run, then the others on the seeds after its (or on `message.seeds`, a link's),
  // each restoring its own save when the lab continues one. With `compare`, the first run only
  // says what the lab's effective config and seed are; then every run (the first again) is
  // built from the Rust plan's config for it.
  async init({ seeds: given = null, compare = null, ...message }) {
    this.generation++;
    this.steps.fill(0);
    this.sweep = null;
    this.settings = null;
    const { config } = message;
    const store = config.store ?? null;
    const seeded = (run, seed) => ({ ...config, ...(seed === undefined ? {} : { seed }), store: runStore(store, run) });
    const first = await this.toRun(0, { ...message, config: seeded(0, given?.[0]) }, { probe: Boolean(compare) });
    if (first.type === 'error') {
      this.answer(message.id, this.named(0, first));
      return;
    }
    const perSetting = compare ? this.runs / 2 : this.runs;
    const seeds = given ?? runSeeds(first.info.config.seed, perSetting);
    let replies;
    if (compare) {
      replies = await this.initCompared(message, compare, first.info.config, seeds, store);
      if (!replies) return;
    } else {
      const rest = await Promise.all(seeds.slice(1).map((seed, i) => this.toRun(i + 1, { ...message, config: seeded(i + 1, seed) })));
      replies = [first, ...rest];
    }
    // A restored run carries the seed it was saved with.
    const planned = this.settings ? this.settings.map((s) => s.seed) : seeds;
    this.seeds = replies.map((r, run) => r.info?.config?.seed ?? planned[run]);
    this.answer(message.id, this.combine(message, replies));
  }

  // Every run of a comparison of `compare.path` at A (the lab's own value in `effective`, or a
  // link's) and B, from the Rust plan's configs: each run's lab config (the sweep's value set by
  // Rust) over the page's own entries (`store`, `restore`, the crawler's `budget`), which the
  // Rust lab config does not hold. Resolves to the replies, or null after answering an error.
  async initCompared(message, { path, a, b }, effective, seeds, store) {
    const { seed: _, ...config } = effective;
    const values = [a === undefined ? valueAt(effective, path) : a, b];
    let planned;
    try {
      planned = await this.plan({ config, seeds, sweep: { path, values } });
    } catch (err) {
      this.answer(message.id, { type: 'error', message: `compare: ${err.message}`, fatal: false, kind: 'config', field: 'compare' });
      return null;
    }
    if (planned.length !== this.runs) {
      this.answer(message.id, { type: 'error', message: `compare: the plan has ${planned.length} runs, not the ${this.runs} asked for`, fatal: false, kind: 'config', field: 'compare' });
      return null;
    }
    this.sweep = { path, values };
    this.settings = planned.map(({ setting, value, seed }) => ({ setting, value, seed }));
    const runStoreOf = (run, setting, value) => runStore(store, run, setting === 0 ? null : { path, value });
    return Promise.all(planned.map((run, i) => this.toRun(i, {
      ...message,
      config: { ...message.config, ...run.config, store: runStoreOf(i, run.setting, run.value) },
    })));
  }

  // The build was refused (the first run's error): the runs keep their labs, and the replies
  // still in flight for them count again.
  keepLab() {
    this.generation--;
  }

  toAll(message, extra) {
    return Promise.all(Array.from({ length: this.runs }, (_, run) => this.toRun(run, { ...message, ...extra(run) })));
  }

  // Sends `message` to one run; resolves to its reply (an error reply too), after its frame has
  // gone to `onRunFrame`.
  // `probe`: a reply only read for its info (a comparison's first build), kept from the records.
  toRun(run, message, { probe = false } = {}) {
    const id = this.nextId++;
    return new Promise((resolve) => {
      this.pending.set(id, { run, resolve, generation: probe ? null : this.generation });
      this.workers[this.workerOf[run]].postMessage({ ...message, id, run });
    });
  }

  onReply(data) {
    const waiter = this.pending.get(data.id);
    if (!waiter) return;
    this.pending.delete(data.id);
    if (data.info) this.infos[waiter.run] = data.info;
    if (data.frame && waiter.generation === this.generation) {
      this.steps[waiter.run] += data.frame.stepsDone ?? 0;
      this.onRunFrame?.(waiter.run, data.frame, this.infos[waiter.run]);
    }
    waiter.resolve(data);
  }

  // The replies of every run as the one reply the element gets: the first failure (a fatal one
  // first), else the shown run's, with every run's CSV rows for `historyCsv`.
  combine(message, replies) {
    const failed = replies.findIndex((r) => r.type === 'error' && r.fatal);
    const failure = failed >= 0 ? failed : replies.findIndex((r) => r.type === 'error');
    if (failure >= 0) return this.named(failure, replies[failure]);
    const shown = replies[this.shown];
    if (message.type === 'command' && message.name === 'historyCsv') return { ...shown, result: mergeRunCsv(replies.map((r) => r.result), this.seeds, this.settings) };
    return shown;
  }

  named(run, reply) {
    const seed = this.seeds?.[run];
    return this.runs === 1 ? reply : { ...reply, message: `run ${run + 1}${seed === undefined ? '' : ` (seed ${seed})`}: ${reply.message}` };
  }

  answer(id, reply) {
    if (reply) this.onmessage?.({ data: { ...reply, id } });
  }

  // Shows run `run` on the canvas: its latest info and a frame of it now (no steps taken),
  // handed to the element as a reply nobody waits for.
  async show(run) {
    this.shown = run;
    const reply = await this.toRun(run, { type: 'advance', steps: 0, greedy: false, sliceMs: 20 });
    if (reply.type === 'error') this.answer(0, this.named(run, reply));
    else this.answer(0, { type: 'result', result: null, info: this.infos[run], frame: reply.frame });
  }

  terminate() {
    for (const worker of this.workers) worker.terminate();
    this.workers = [];
    this.pending.clear();
  }
}
