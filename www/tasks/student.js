// A student's own agent, loaded in the lab's worker: a module exporting `act(obs, info)` and
// optionally `learn(transition)`, `reset({greedy})` (called when each episode starts),
// `values()` and `epsilon` (a number, or a function returning one). Rust runs it (the package's
// `StudentLab`: the lab's runner, records, evaluation seeds and spread); this module loads it
// and guards every call into it: a throw becomes an Error that names the function, the message
// and the line in the student's file, so the lab shows it and lives on. The views import
// `agentUrl` and `agentName` from here too (this module has no side effects).

import { AGENT_ATTRIBUTE } from '../attributes.js';
import { advanceWithin } from './time-slice.js';
import { withDefaults } from './config.js';
import { readRecords } from './layout.js';

let loads = 0;
let created = 0; // student labs made by this worker: tells a view a reset took effect

/**
 * The element's `agent` attribute as an absolute URL, resolved against the page (the worker
 * would resolve it against itself), or undefined when the element has none.
 * @param {Element} host
 */
export function agentUrl(host) {
  return host.hasAttribute(AGENT_ATTRIBUTE) ? new URL(host.getAttribute(AGENT_ATTRIBUTE), document.baseURI).href : undefined;
}

/** The last part of an agent's URL, `my-agent.js`: how the labs name it. */
export function agentName(url) {
  return url.split('?')[0].split('/').pop();
}

/**
 * Imports the module at `url` (absolute; the element resolves it against the page). Each load
 * is a fresh instance (a query string keeps the browser from reusing the last one), so a lab's
 * Reset starts an untrained agent. Returns the agent `StudentLab` calls: `name` and the
 * module's functions, each guarded.
 * @param {string} url
 */
export async function loadAgent(url) {
  const fresh = `${url}${url.includes('?') ? '&' : '?'}lab=${++loads}`;
  let module;
  try {
    module = await import(fresh);
  } catch (err) {
    throw new Error(`your agent ${agentName(url)} did not load: ${err?.message ?? err}${where(err, fresh, url)}`);
  }
  if (typeof module.act !== 'function') throw new Error(`your agent ${agentName(url)} must export a function act(obs, info)`);
  const guarded = (name, fn) => (...args) => {
    try {
      return fn(...args);
    } catch (err) {
      throw new Error(`your agent's ${name}() threw: ${err?.message ?? err}${where(err, fresh, url)}`);
    }
  };
  const agent = { name: agentName(url) };
  for (const name of ['act', 'learn', 'reset', 'values']) {
    if (typeof module[name] === 'function') agent[name] = guarded(name, module[name]);
  }
  // `epsilon` is read live (an exported `let` changes as the agent learns).
  agent.epsilon = typeof module.epsilon === 'function' ? guarded('epsilon', module.epsilon) : () => module.epsilon;
  return agent;
}

// " (my-agent.js line 12, column 5)" from the first stack frame in the student's file.
function where(err, loadedUrl, url) {
  const stack = String(err?.stack ?? '');
  const base = loadedUrl.split('?')[0];
  for (const line of stack.split('\n')) {
    const at = line.indexOf(base);
    if (at < 0) continue;
    const match = /:(\d+):(\d+)\)?\s*$/.exec(line.slice(at));
    if (match) return ` (${agentName(url)} line ${match[1]}, column ${match[2]})`;
  }
  return '';
}

// The events (events.js) of a frame's new records, as the task's own learner's worker announces
// them, for the tasks whose student frames do not carry them from Rust yet (the maze's and the
// light snake's do: src/lab/contract/page).
const EVENTS = {
  crawler: (frame) => frame.history.map(({ episode, steps, reward, distance }) => ({ type: 'episode', detail: { episode, steps, reward, distance } })),
  'snake-game': (frame, layout) => Object.entries(frame.learners).flatMap(([learner, { history }]) =>
    readRecords(history, layout.history).map(({ episode, length, steps, reward, epsilon }) =>
      ({ type: 'episode', detail: { learner, episode, length, steps, reward, epsilon } }))),
};

/**
 * The Task (the worker-side contract, ARCHITECTURE.md) of `task` run by the student's agent
 * at `config.agent`: the package's `StudentLab` over the task's config (laid over the lab's
 * defaults as the lab's own learner's is), with the same `info` and frames.
 * @param {object} wasm the package
 * @param {string} task
 * @param {{agent: string}} config
 */
export async function createStudentTask(wasm, task, { agent: url, ...config }) {
  const agent = await loadAgent(url);
  const lab = new wasm.StudentLab(task, withDefaults(wasm.StudentLab.defaultConfig(task) ?? undefined, config), agent);
  const info = lab.info();
  const id = `student-${++created}`;
  const frame = () => {
    const f = lab.frame();
    if (EVENTS[task]) f.events = EVENTS[task](f, info.layout);
    return f;
  };
  return {
    info: () => ({ ...info, id, config: { ...info.config, agent: url }, agent: url, version: wasm.version() }),
    frame,
    advance: (request) => advanceWithin(request, lab.chunk, (n) => lab.advance(n, !!request.greedy), frame),
    command: (name, args = {}) => lab.command(name, args),
  };
}
