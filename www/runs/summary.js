// The page's way to the Rust experiment summary (summary-worker.js): `summarize(request)`
// resolves to what the package's summary of those recorded runs is, or rejects with why not;
// `runConfigs(plan)` to each run's config as the package's plan builds it. The panel sends one
// summary request at a time, in order (each hands on the records new since the last).
import { startModuleWorker } from '../module-worker.js';

export class Summaries {
  constructor(url) {
    this.url = url;
    this.worker = null;
    this.nextId = 1;
    this.pending = new Map();
    // Counts the workers started: a new one holds no records yet.
    this.started = 0;
  }

  // Starts the worker if it is not running; returns which worker (by `started`) will answer.
  ensure() {
    if (!this.worker) this.start();
    return this.started;
  }

  start() {
    this.started++;
    this.worker = startModuleWorker(this.url);
    this.worker.onmessage = ({ data }) => {
      const waiter = this.pending.get(data.id);
      this.pending.delete(data.id);
      if (data.error) waiter?.reject(new Error(data.error));
      else waiter?.resolve(data.result);
    };
    this.worker.onerror = (e) => {
      e.preventDefault?.();
      for (const { reject } of this.pending.values()) reject(new Error(`the summary worker stopped: ${e.message || 'it could not load'}`));
      this.pending.clear();
      this.worker = null;
    };
  }

  summarize(request) {
    return this.ask({ request });
  }

  // `plan`: `{lab, config, seeds, sweep}` (summarize.js `runConfigs`).
  runConfigs(plan) {
    return this.ask({ plan });
  }

  ask(message) {
    this.ensure();
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage({ id, ...message });
    });
  }

  terminate() {
    this.worker?.terminate();
    this.worker = null;
    this.started++;
    for (const { reject } of this.pending.values()) reject(new Error('the experiment was replaced'));
    this.pending.clear();
  }
}
