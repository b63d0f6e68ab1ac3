// The training worker: one wasm instance per <snake-lab> element. It owns the lab and answers
// the page's messages with plain data; the page owns the clock and only draws.
//
// in:  {type:'init', id, task, config}             -> {type:'ready', id, info, frame}
//      {type:'advance', id, steps, greedy, budgetMs} -> {type:'frame', id, frame}
//      {type:'command', id, name, args}           -> {type:'result', id, result, info, frame}
//      {type:'trap', id, uncaught} (tests only)    -> traps the wasm instance for real
// any failure                                     -> {type:'error', id, message, fatal, kind, field}
//   (fatal: wasm trapped; the element replaces the worker. kind, field: the package's error's)
// Every field is described in protocol.js. A task's create/advance/command may return a
// promise; the reply waits for it.
import init from './wasm.js';
import * as wasm from './wasm.js';
import { taskModules } from './tasks/registry.js';

const ready = init();
let task = null;

/** @param {import('./protocol.js').Reply} message */
function reply(message, transfer = []) {
  self.postMessage(message, transfer);
}

function transferables(frame) {
  return Object.values(frame).filter((v) => ArrayBuffer.isView(v)).map((v) => v.buffer);
}

/** @param {{data: import('./protocol.js').Request}} event */
self.onmessage = async ({ data: msg }) => {
  try {
    if (msg.type === 'init') {
      await ready;
      const { create } = await taskModules(msg.task).worker();
      const created = await create(wasm, msg.config);
      // A task may own resources beyond its wasm objects (the co-design task's job workers);
      // a bad config throws above and keeps the old task.
      task?.dispose?.();
      task = created;
      const frame = task.frame();
      reply({ type: 'ready', id: msg.id, info: task.info(), frame }, transferables(frame));
      return;
    }
    // The end-to-end tests' way to a real trap (wasm `unreachable`) in this instance; the page
    // never sends it. `uncaught`: from a timer, outside any request, as a bug in a task's own
    // timer would, so the browser reports it as this worker's `error` event.
    if (msg.type === 'trap') {
      await ready;
      if (msg.uncaught) setTimeout(() => wasm.trapForTests());
      else wasm.trapForTests();
      return;
    }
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
