// Worker side of the co-design task: the coordinator. It owns the wasm CodesignRun (population
// networks and replay, the design proposer, the finished designs) and a pool of job workers
// (codesign-job.js), each with its own wasm instance, training one design at a time. It runs in
// the element's task worker, so its population updates between rounds never block the page.
//
// Determinism: the jobs of a round all start from the same population snapshot and the run
// applies their results in job order once the round is complete, so 1 or N workers give the
// same designs. Stop terminates the job workers and keeps the run with every finished design;
// `nextJobs()` hands out the round's jobs without a result again, so a design that was in flight
// is trained again from scratch on resume. Between rounds the population's owed gradient steps
// run here in slices, so the page still gets its frames.
//
// With `store` in the config the run is saved (saveState, into IndexedDB) after results, and
// `restore: true` continues a saved run instead of starting one, so a reload loses only the
// designs in flight. Restoring replays the saved rounds' population training (a minute at the end
// of the default schedule) in the same slices, at once on load: the designs reappear round by
// round, and Train carries on from wherever the replay is.
import { compileWasm } from '../../wasm.js';
import { WorkerPool } from '../pool.js';
import { forget, load, save } from '../store.js';

// The job workers' module, compiled once per task worker (and shared by every pool it makes).
let compiled = null;
let created = 0; // runs made by this worker: tells the view a reset took effect

export async function create(wasm, config) {
  const saved = config.store && config.restore ? await load(config.store).catch(() => null) : null;
  const task = new CodesignTask(wasm, config, saved);
  // A new run replaces the saved one (only once it exists: a bad config keeps both).
  if (config.store && !saved) await forget(config.store).catch(() => {});
  compiled ??= compileWasm();
  task.module = await compiled;
  return task;
}

// At most this many job workers, whatever the form says: each holds a wasm instance and a
// copy of the population networks.
const MAX_WORKERS = 16;

// The pool size asked for, or one per logical core when blank.
function poolSize(workers) {
  if (workers == null || workers === '') return Math.max(1, Math.min(MAX_WORKERS, self.navigator?.hardwareConcurrency || 1));
  const n = Number(workers);
  if (!Number.isInteger(n) || n < 1 || n > MAX_WORKERS) throw new Error(`workers must be a whole number in [1, ${MAX_WORKERS}], got ${workers}`);
  return n;
}

class CodesignTask {
  constructor(wasm, { run = {}, workers, store = null } = {}, saved = null) {
    this.wasm = wasm;
    this.workers = poolSize(workers);
    this.id = ++created;
    this.store = store;
    this.saved = { at: -Infinity, ms: 0, chars: 0 };
    this.unsaved = false;
    this.savedDesigns = 0;
    this.restored = false;
    this.run = null;
    if (saved) {
      try {
        this.run = wasm.CodesignRun.resumeSliced(saved);
        this.restored = true;
      } catch (err) {
        // A save from another version: start afresh rather than refuse to open the page.
        this.restoreError = err?.message ?? String(err);
      }
    }
    this.run ??= new wasm.CodesignRun(run);
    this.pool = null;
    this.queue = []; // jobs of the current round not handed out yet
    this.live = new Map(); // job id -> { slot, job, progress, pose }
    this.state = this.run.done() && !this.run.resuming() ? 'done' : 'idle'; // idle | running | stopped | done
    this.trainLeft = 0; // population steps owed, with the estimate for saved rounds not replayed yet
    this.error = null;
    this.stepsSinceFrame = 0;
    // Since Train: wall time, episodes, and the time the population trained (the pool idle).
    this.session = { start: 0, ms: 0, episodes: 0, trainMs: 0 };
    this.refresh();
    // Designs and the finished schedule already reported as events (a restored run's are not
    // news).
    this.eventDesigns = this.designs.list.length;
    this.budgetReported = this.state === 'done';
    if (this.restored) this.replay();
  }

  // Finished designs and progress change only when a result is applied (or a saved round
  // replayed).
  refresh() {
    this.progress = this.run.progress();
    this.trainLeft = this.progress.pending_updates;
    this.designs = { list: this.run.designs(), summary: this.run.summary() };
    this.designsVersion = (this.designsVersion ?? 0) + 1;
  }

  // The saved rounds' replay after a reload, until Train takes over (pump then drives it).
  replay() {
    if (this.state !== 'idle' || !this.owesTraining()) return;
    this.trainSlice();
    if (!this.owesTraining()) {
      this.savedDesigns = this.progress.designs_done;
      if (this.run.done()) this.state = 'done';
      return;
    }
    this.trainTimer = setTimeout(() => this.replay(), 0);
  }

  owesTraining() {
    return this.trainLeft > 0 || this.run.resuming();
  }

  info() {
    return {
      id: this.id,
      config: this.run.config(),
      layout: this.wasm.CodesignRun.layout(),
      workers: this.workers,
      restored: this.restored,
      restoreError: this.restoreError ?? null,
      hardwareConcurrency: self.navigator?.hardwareConcurrency ?? 1,
      version: this.wasm.version(),
    };
  }

  advance() {
    return this.frame();
  }

  frame() {
    const slots = new Array(this.workers).fill(null);
    for (const [id, { slot, job, estimate, body, progress, pose }] of this.live) {
      slots[slot] = { id, kind: job.kind, design: job.design, estimate, body, episodes: job.episodes, progress, pose };
    }
    const frame = {
      state: this.state,
      error: this.error,
      slots,
      progress: this.progress,
      session: { ms: this.sessionMs(), episodes: this.session.episodes + this.liveEpisodes(), trainMs: this.session.trainMs },
      trainLeft: this.trainLeft,
      restoring: this.run.resuming(),
      stepsDone: this.stepsSinceFrame,
      savedDesigns: this.store ? this.savedDesigns : null,
    };
    this.stepsSinceFrame = 0;
    frame.events = this.newEvents();
    if (this.sentDesigns !== this.designsVersion) {
      this.sentDesigns = this.designsVersion;
      frame.designs = this.designs;
    }
    return frame;
  }

  // `design` for each design finished since the last frame, then `budgetdone` once the whole
  // schedule is.
  newEvents() {
    const { list } = this.designs;
    if (this.run.resuming()) {
      this.eventDesigns = list.length;
      return [];
    }
    const events = list.slice(this.eventDesigns).map((d, i) => ({
      type: 'design',
      detail: { id: d.index, kind: d.kind, design: d.design, maxReturn: d.max_return, designsDone: this.eventDesigns + i + 1 },
    }));
    this.eventDesigns = list.length;
    if (!this.budgetReported && this.state === 'done') {
      this.budgetReported = true;
      events.push({ type: 'budgetdone', detail: { steps: list.length } });
    }
    return events;
  }

  sessionMs() {
    return this.session.ms + (this.state === 'running' ? performance.now() - this.session.start : 0);
  }

  liveEpisodes() {
    let n = 0;
    for (const { progress } of this.live.values()) n += progress?.episodes_done ?? 0;
    return n;
  }

  start() {
    if (this.state === 'running' || this.state === 'done') return;
    this.error = null;
    this.state = 'running';
    this.session.start = performance.now();
    this.pool = new WorkerPool(new URL('./job.js', import.meta.url), this.workers, {
      init: { module: this.module },
      onMessage: (slot, data) => this.onJobMessage(slot, data),
      onError: (_slot, message) => this.fail(`job worker: ${message}`),
    });
    this.pump();
  }

  pump() {
    if (this.state !== 'running') return;
    try {
      this.dispatch();
    } catch (err) {
      this.fail(err?.message ?? String(err));
    }
  }

  // Hands the round's jobs to free workers; a new round only once every result of the last one
  // is in and the population has trained on them (the next designs are proposed from it).
  dispatch() {
    if (this.queue.length === 0 && this.live.size === 0) {
      if (this.owesTraining()) {
        this.trainSlice();
        this.trainTimer = setTimeout(() => this.pump(), 0);
        return;
      }
      this.queue = Array.from(this.run.nextJobs());
      this.progress = this.run.progress();
      if (this.queue.length === 0) {
        this.finishSession('done');
        return;
      }
    }
    for (let slot = this.pool.freeSlot(); slot >= 0 && this.queue.length; slot = this.pool.freeSlot()) {
      const job = this.queue.shift();
      // What the population critic expected of the design when it was proposed.
      const estimate = this.run.surrogate(job.design);
      this.live.set(job.id, { slot, job, estimate, body: null, progress: null, pose: null });
      this.pool.post(slot, { type: 'job', job });
    }
    this.persist();
  }

  // The gradient steps a finished round owes the population (or a saved round's replay), about
  // 30 ms at a time.
  trainSlice() {
    const t0 = performance.now();
    const before = this.run.progress().designs_done;
    let left;
    do left = this.run.train(8); while (left > 0 && performance.now() - t0 < 30);
    if (this.state === 'running') this.session.trainMs += performance.now() - t0;
    if (this.run.progress().designs_done !== before) this.refresh();
    this.trainLeft = left;
  }

  onJobMessage(slot, data) {
    const entry = this.live.get(data.id);
    if (this.state !== 'running' || !entry) return;
    try {
      if (data.type === 'body') {
        entry.body = { lengths: data.lengths, width: data.width };
      } else if (data.type === 'progress') {
        this.stepsSinceFrame += data.progress.steps_done - (entry.progress?.steps_done ?? 0);
        entry.progress = data.progress;
        entry.pose = data.pose;
      } else if (data.type === 'result') {
        this.session.episodes += entry.job.episodes;
        this.live.delete(data.id);
        this.pool.release(slot);
        this.run.submit(data.result);
        this.unsaved = true;
        this.refresh();
        this.pump();
        this.persist();
      } else if (data.type === 'error') {
        this.fail(`design ${data.id}: ${data.message}`);
      }
    } catch (err) {
      this.fail(err?.message ?? String(err));
    }
  }

  // Saves the run while the job workers are busy (this worker has nothing else to do then; between
  // rounds the save waits for the next round to start, so it never delays one). A saved run holds
  // every transition (2.8 MB a design at the default schedule, 55 MB at its end) and saveState
  // blocks this worker while it encodes them (0.1-0.3 s at the end), so saves are spaced to keep
  // that under a tenth of the time and the writes under 2 MB/s. The run goes on while IndexedDB
  // writes; a failed save (private mode, quota) only costs the reload. `savedDesigns` counts the
  // finished designs of the last completed write.
  persist(force = false) {
    if (!this.store || !this.unsaved) return;
    clearTimeout(this.saveTimer);
    if (!force && this.live.size === 0) return;
    const now = performance.now();
    const wait = this.saved.at + Math.max(10 * this.saved.ms, this.saved.chars / 2000) - now;
    if (!force && wait > 0) {
      this.saveTimer = setTimeout(() => this.persist(), wait);
      return;
    }
    const json = this.run.saveState();
    const designs = this.progress.designs_done;
    this.saved = { at: now, ms: performance.now() - now, chars: json.length };
    this.unsaved = false;
    save(this.store, json).then(() => { this.savedDesigns = Math.max(this.savedDesigns, designs); }, () => {});
  }

  fail(message) {
    this.error = message;
    this.stop();
  }

  // The run keeps every finished design; `nextJobs()` hands out the jobs in flight again.
  stop() {
    if (this.state === 'running') this.finishSession('stopped');
  }

  finishSession(state) {
    if (this.unsaved) this.persist(true);
    this.session.ms += performance.now() - this.session.start;
    this.state = state;
    clearTimeout(this.trainTimer);
    this.pool?.terminate();
    this.pool = null;
    this.live.clear();
    this.queue = [];
  }

  // A new pool size for the same run (the results do not depend on it); a running pool restarts
  // at once, so the designs in flight start again.
  setWorkers(workers) {
    const n = poolSize(workers);
    if (n === this.workers) return;
    const running = this.state === 'running';
    this.stop();
    this.workers = n;
    if (running) this.start();
  }

  command(name, args) {
    switch (name) {
      case 'setWorkers':
        this.setWorkers(args.workers);
        return null;
      case 'start':
        this.start();
        return null;
      case 'stop':
        this.stop();
        return null;
      case 'poll': // the reply carries a frame: the page asks while a restore replays
        return null;
      case 'exportCsv':
        return this.run.exportCsv();
      case 'historyCsv':
        return [{ file: 'codesign-designs.csv', csv: this.run.exportCsv() }];
      case 'exportJson':
        return this.run.exportJson();
      default:
        throw new Error(`unknown codesign command '${name}'`);
    }
  }

  dispose() {
    clearTimeout(this.trainTimer);
    clearTimeout(this.saveTimer);
    this.pool?.terminate();
    this.pool = null;
    this.state = 'idle';
    this.run.free();
  }
}
