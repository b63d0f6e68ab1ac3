// The one list of tasks: a task's name (the <snake-lab task="..."> attribute) → its worker module
// (a Task, loaded in the lab's worker: lab-task.js for every lab Rust runs for the page) and its
// view module (a View, loaded by the element). The contracts are in ../protocol.js. Adding a task
// means its own folder here plus one line below.

/** @type {Record<string, import('../protocol.js').TaskModules>} */
export const TASKS = {
  maze: { worker: () => import('./lab-task.js'), view: () => import('./maze/view.js') },
  'light-snake': { worker: () => import('./lab-task.js'), view: () => import('./light-snake/view.js') },
  'snake-game': { worker: () => import('./lab-task.js'), view: () => import('./snake-game/view.js') },
  crawler: { worker: () => import('./lab-task.js'), view: () => import('./crawler/view.js') },
  codesign: { worker: () => import('./codesign/coordinator.js'), view: () => import('./codesign/view.js') },
};

/**
 * The modules of task `name`; throws, naming the known tasks, on an unknown one.
 * @param {string} name
 * @returns {import('../protocol.js').TaskModules}
 */
export function taskModules(name) {
  if (!Object.hasOwn(TASKS, name)) throw new Error(`unknown task '${name}' (known: ${Object.keys(TASKS).join(', ')})`);
  return TASKS[name];
}
