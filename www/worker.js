// The training worker: one wasm instance per <snake-lab> element. It owns the lab and answers
// the page's messages with plain data; the page owns the clock and only draws.
//
// in:  {type:'init', id, task, config}             -> {type:'ready', id, info, frame}
//      {type:'advance', id, steps, greedy, sliceMs} -> {type:'frame', id, frame}
//      {type:'command', id, name, args}           -> {type:'result', id, result, info, frame}
//      {type:'trap', id, uncaught} (tests only)    -> a real wasm trap in this worker
// any failure                                     -> {type:'error', id, message, fatal, kind, field}
//   (fatal: wasm trapped; the element replaces the worker. kind, field: the package's error's)
// Every field is described in protocol.js. A task's create/advance/command may return a
// promise; the reply waits for it. A request's optional `run` names one of several labs this
// worker holds (an experiment's runs, www/runs/run-set.js, when there are more runs than
// workers); without it, run 0, the element's one lab.
import init from './wasm.js';
import * as wasm from './wasm.js';
import { taskModules } from './tasks/registry.js';

// A WebAssembly module of one exported function, `t`, whose body is `unreachable`: calling it
// traps for real, with the same `WebAssembly.RuntimeError` a trap of the lab's instance throws,
// while the package itself exports nothing that traps (no call a page can make kills its
// instance on purpose).
const TRAP_MODULE = new Uint8Array([0, 0x61, 0x73, 0x6d, 1, 0, 0, 0, 1, 4, 1, 0x60, 0, 0, 3, 2, 1, 0,
  7, 5, 1, 1, 0x74, 0, 0, 0x0a, 5, 1, 3, 0, 0, 0x0b]);
const trap = () => new WebAssembly.Instance(new WebAssembly.Module(TRAP_MODULE)).exports.t();

const ready = init();
// The labs this worker holds, by run.
const tasks = new Map();

/** @param {import('./protocol.js').Reply} message */
function reply(message, transfer = []) {
  self.postMessage(message, transfer);
}

function transferables(frame) {
  return Object.values(frame).filter((v) => ArrayBuffer.isView(v)).map((v) => v.buffer);
}

/** @param {{data: import('./protocol.js').Request}} event */
self.onmessage = async ({ data: msg }) => {
  const run = msg.run ?? 0;
  try {
    if (msg.type === 'init') {
      await ready;
      const { create } = await taskModules(msg.task).worker();
      const created = await create(wasm, msg.config, msg.task);
      // A task may own resources beyond its wasm objects (the co-design task's job workers);
      // a bad config throws above and keeps the old task.
      tasks.get(run)?.dispose?.();
      tasks.set(run, created);
      const task = created;
      const frame = task.frame();
      reply({ type: 'ready', id: msg.id, info: task.info(), frame }, transferables(frame));
      return;
    }
    // The end-to-end tests' way to a real trap; the page never sends it. `uncaught`: from a
    // timer, outside any request, as a bug in a task's own timer would, so the browser reports
    // it as this worker's `error` event.
    if (msg.type === 'trap') {
      await ready;
      if (msg.uncaught) setTimeout(trap);
      else trap();
      return;
    }
    const task = tasks.get(run);
    if (!task) throw new Error('the lab is not initialised yet');
    if (msg.type === 'advance') {
      const frame = await task.advance(msg);
      reply({ type: 'frame', id: msg.id, frame }, transferables(frame));
    } else if (msg.type === 'command') {
      const result = await task.command(msg.name, msg.args ?? {});
      const frame = task.frame();
      reply({ type: 'result', id: msg.id, result, info: task.info(), frame }, transferables(frame));
    } else {
      throw new Error(`unknown message type '${msg.type}'`);
    }
  } catch (err) {
    // A trap leaves the wasm instance in an unknown state: the element replaces this worker.
    const fatal = err instanceof WebAssembly.RuntimeError;
    const message = fatal ? `wasm ${err}` : err?.message ?? String(err);
    reply({ type: 'error', id: msg.id, message, fatal, kind: err?.kind ?? null, field: err?.field ?? null });
  }
};
