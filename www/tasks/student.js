// A student's own agent, loaded in the lab's worker: a module exporting `act(obs, info)` and
// optionally `learn(transition)` and `reset({greedy})` (called when each episode starts). Every
// call into it is guarded: a throw becomes an Error that names the function, the message and the
// line in the student's file, so the lab shows it and lives on. The views import `agentUrl`
// from here too (this module has no side effects).

import { AGENT_ATTRIBUTE } from '../attributes.js';

let loads = 0;

/**
 * The element's `agent` attribute as an absolute URL, resolved against the page (the worker
 * would resolve it against itself), or undefined when the element has none.
 * @param {Element} host
 */
export function agentUrl(host) {
  return host.hasAttribute(AGENT_ATTRIBUTE) ? new URL(host.getAttribute(AGENT_ATTRIBUTE), document.baseURI).href : undefined;
}

/** The error for a lab command (export, import, …) that only the lab's own learner can do. */
export function ownLearnerOnly(name, url) {
  return new Error(`'${name}' works on the lab's own learner, not on your agent (${fileName(url)})`);
}

/** The last part of an agent's URL, `my-agent.js`: how the labs name it. */
export function agentName(url) {
  return fileName(url);
}

/**
 * Imports the module at `url` (absolute; the element resolves it against the page). Each load
 * is a fresh instance (a query string keeps the browser from reusing the last one), so a lab's
 * Reset starts an untrained agent.
 * @param {string} url
 */
export async function loadAgent(url) {
  const fresh = `${url}${url.includes('?') ? '&' : '?'}lab=${++loads}`;
  let module;
  try {
    module = await import(fresh);
  } catch (err) {
    throw new Error(`your agent ${fileName(url)} did not load: ${err?.message ?? err}${where(err, fresh, url)}`);
  }
  if (typeof module.act !== 'function') throw new Error(`your agent ${fileName(url)} must export a function act(obs, info)`);
  return new StudentAgent(module, url, fresh);
}

function fileName(url) {
  return url.split('?')[0].split('/').pop();
}

// " (my-agent.js line 12, column 5)" from the first stack frame in the student's file.
function where(err, loadedUrl, url) {
  const stack = String(err?.stack ?? '');
  const base = loadedUrl.split('?')[0];
  for (const line of stack.split('\n')) {
    const at = line.indexOf(base);
    if (at < 0) continue;
    const match = /:(\d+):(\d+)\)?\s*$/.exec(line.slice(at));
    if (match) return ` (${fileName(url)} line ${match[1]}, column ${match[2]})`;
  }
  return '';
}

class StudentAgent {
  constructor(module, url, loadedUrl) {
    this.module = module;
    this.url = url;
    this.loadedUrl = loadedUrl;
  }

  /** Calls export `name` (if the module has it) with `args`; a throw names it and its line. */
  call(name, ...args) {
    const fn = this.module[name];
    if (typeof fn !== 'function') return undefined;
    try {
      return fn(...args);
    } catch (err) {
      throw new Error(`your agent's ${name}() threw: ${err?.message ?? err}${where(err, this.loadedUrl, this.url)}`);
    }
  }

  /** The optional `values()` export: the agent's Q-table, row-major, for the view to draw. */
  values() {
    return this.call('values');
  }

  /** The optional `epsilon` export (a number, or a function returning one), for the stats line. */
  epsilon() {
    const e = typeof this.module.epsilon === 'function' ? this.call('epsilon') : this.module.epsilon;
    return Number.isFinite(e) ? e : 0;
  }
}

/**
 * Runs the student's agent against `env` (a wasm `Env`) one step at a time, as the labs' own
 * learners run: `reset()` and a reset env at each episode start, `act`, `env.step`, then
 * `learn({obs, action, reward, nextObs, terminated, truncated, info})` unless watching greedily.
 * `onEpisode({steps, reward, terminated, truncated, greedy})` hears each finished episode.
 */
export class StudentRun {
  constructor(agent, env, seed, onEpisode) {
    this.agent = agent;
    this.env = env;
    this.seed = seed;
    this.onEpisode = onEpisode;
    this.obs = null;
    this.steps = 0;
    this.reward = 0;
    this.greedy = false;
    this.lastAction = null;
  }

  startEpisode(greedy) {
    const options = this.seed === undefined ? undefined : { seed: this.seed };
    this.seed = undefined; // the first reset is seeded, the rest go on from it
    this.obs = this.env.reset(options).obs;
    this.steps = 0;
    this.reward = 0;
    this.greedy = greedy;
    this.agent.call('reset', { greedy });
  }

  /** Runs up to `n` steps (a new episode starts when the mode changes); returns how many ran. */
  run(n, greedy) {
    for (let i = 0; i < n; i++) {
      if (this.obs === null || this.greedy !== greedy) this.startEpisode(greedy);
      const info = { step: this.steps, greedy };
      const action = this.agent.call('act', this.obs, info);
      this.lastAction = action;
      let step;
      try {
        step = this.env.step(action);
      } catch (err) {
        throw new Error(`your agent's act() returned ${JSON.stringify(action)}, which the env refused: ${err.message}`);
      }
      this.steps++;
      this.reward += step.reward;
      if (!greedy) {
        this.agent.call('learn', {
          obs: this.obs, action, reward: step.reward, nextObs: step.obs,
          terminated: step.terminated, truncated: step.truncated, info: step.info,
        });
      }
      this.obs = step.obs;
      if (step.terminated || step.truncated) {
        this.onEpisode({ steps: this.steps, reward: this.reward, terminated: step.terminated, truncated: step.truncated, greedy });
        this.obs = null;
      }
    }
    return n;
  }
}
