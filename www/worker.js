// The training worker: one wasm instance per <snake-lab> element. It owns the lab and answers
// the page's messages with plain data; the page owns the clock and only draws.
//
// in:  {type:'init', task, config}            -> {type:'ready', info, frame}
//      {type:'advance', id, steps, greedy, budgetMs} -> {type:'frame', id, frame}
//      {type:'command', id, name, args}       -> {type:'result', id, result, frame}
// any failure                                 -> {type:'error', id, message}
// A task's create/advance/command may return a promise; the reply waits for it.
import init from '../pkg/snakelab.js';
import * as wasm from '../pkg/snakelab.js';

const adapters = {
  maze: () => import('./tasks/maze.worker.js'),
  'light-snake': () => import('./tasks/light-snake.worker.js'),
  'snake-game': () => import('./tasks/snake-game.worker.js'),
  crawler: () => import('./tasks/crawler.worker.js'),
  codesign: () => import('./tasks/codesign.worker.js'),
};

const ready = init();
let task = null;

function reply(message, transfer = []) {
  self.postMessage(message, transfer);
}

function transferables(frame) {
  return Object.values(frame).filter((v) => ArrayBuffer.isView(v)).map((v) => v.buffer);
}

self.onmessage = async ({ data: msg }) => {
  try {
    if (msg.type === 'init') {
      await ready;
      const load = adapters[msg.task];
      if (!load) throw new Error(`unknown task '${msg.task}' (known: ${Object.keys(adapters).join(', ')})`);
      const { create } = await load();
      const created = await create(wasm, msg.config);
      // A task may own resources beyond its wasm objects (the co-design task's job workers);
      // a bad config throws above and keeps the old task.
      task?.dispose?.();
      task = created;
      const frame = task.frame();
      reply({ type: 'ready', id: msg.id, info: task.info(), frame }, transferables(frame));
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
    reply({ type: 'error', id: msg.id, message: err?.message ?? String(err) });
  }
};
