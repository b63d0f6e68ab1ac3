// The page's way to the Rust experiment summary (summary-worker.js): `summarize(request)`
// resolves to what the package's summary of those recorded runs is, or rejects with why not.
// One request at a time; a newer one replaces a waiting one (the panel asks again as runs
// train, and only the latest answer is drawn).
import { startModuleWorker } from '../module-worker.js';

export class Summaries {
  constructor(url) {
    this.url = url;
    this.worker = null;
    this.nextId = 1;
    this.pending = new Map();
  }

  summarize(request) {
    if (!this.worker) {
      this.worker = startModuleWorker(this.url);
      this.worker.onmessage = ({ data }) => {
        const waiter = this.pending.get(data.id);
        this.pending.delete(data.id);
        if (data.error) waiter?.reject(new Error(data.error));
        else waiter?.resolve(data.summary);
      };
      this.worker.onerror = (e) => {
        e.preventDefault?.();
        for (const { reject } of this.pending.values()) reject(new Error(`the summary worker stopped: ${e.message || 'it could not load'}`));
        this.pending.clear();
        this.worker = null;
      };
    }
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage({ id, request });
    });
  }

  terminate() {
    this.worker?.terminate();
    this.worker = null;
    for (const { reject } of this.pending.values()) reject(new Error('the experiment was replaced'));
    this.pending.clear();
  }
}
