// A fixed pool of module Web Workers, each with its own wasm instance, for jobs that run on their
// own until they post a result. Slots are numbered so the page can show "worker 2 is training
// design 7"; terminating the pool drops whatever the workers were doing.
//
// Every worker gets `init` (e.g. a compiled WebAssembly.Module) as its first message: compiling
// once for the pool saves each worker its own compile, and V8 shares the optimised code.

import { startModuleWorker } from '../module-worker.js';

export class WorkerPool {
  // `onMessage(slot, data)` gets every message a worker posts; `onError(slot, message)` a worker
  // that failed to load or threw outside its own error handling.
  constructor(url, size, { init, onMessage, onError }) {
    this.busy = new Array(size).fill(false);
    this.workers = this.busy.map((_, slot) => {
      const worker = startModuleWorker(url);
      worker.onmessage = ({ data }) => onMessage(slot, data);
      worker.onerror = (e) => {
        e.preventDefault?.();
        onError(slot, e.message || `job worker ${slot + 1} failed to load`);
      };
      worker.postMessage({ type: 'init', ...init });
      return worker;
    });
  }

  get size() {
    return this.workers.length;
  }

  // The lowest free slot, or -1 when every worker is busy.
  freeSlot() {
    return this.busy.indexOf(false);
  }

  post(slot, message, transfer = []) {
    this.busy[slot] = true;
    this.workers[slot].postMessage(message, transfer);
  }

  release(slot) {
    this.busy[slot] = false;
  }

  terminate() {
    for (const worker of this.workers) worker.terminate();
    this.workers = [];
    this.busy = [];
  }
}
