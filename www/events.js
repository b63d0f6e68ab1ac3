// The events a <snake-lab> element dispatches, written down once: their names, the shape of each
// one's `detail`, and how a task's worker asks for one. Every event is a `CustomEvent` that
// bubbles and is composed (it crosses shadow roots), so a page can listen on the element, on a
// container or on `document`:
//
//   lab.addEventListener('goal', (e) => alert(`found the exit after ${e.detail.episode} episodes`));
//
// A task's worker puts the events its frame brings into `frame.events` (`[{type, detail}]`, in
// the order they happened); the element dispatches them after the view has drawn the frame.
// `ready` and `error` come from the element itself.
//
// After a restore: a lab that continues the run saved in this browser (a reload) sends one
// `ready` with `restored: true`. Its charts and CSV show the saved history, but no `episode`,
// `trial`, `goal`, `design` or `budgetdone` of the saved run is sent again: events are for what
// finishes after the restore (a page that needs the count so far reads it from the history).

/**
 * The lab is built (on load, and again after Reset, Restart or an attribute change).
 * @typedef {object} ReadyDetail
 * @property {string} task the `task` attribute
 * @property {object} config the lab's effective config (the task's `info().config`)
 * @property {boolean} restored the lab continues a run saved in this browser (see "After a
 *   restore" above); false for a new lab
 */

/**
 * A training episode finished (maze, Snake game, crawler).
 * @typedef {object} EpisodeDetail
 * @property {string} task
 * @property {number} episode 1-based (the Snake game's count from 0, per learner)
 * @property {number} steps the episode's steps
 * @property {number} reward its return
 * @property {string} [learner] Snake game: `tabular-q` or `dqn`
 * @property {boolean} [reachedGoal] maze: whether it ended at the goal
 * @property {number} [epsilon] maze, Snake game: ε it ran with
 * @property {number} [length] Snake game: the snake's final length
 * @property {number} [distance] crawler: metres crawled forward
 */

/**
 * A light-snake trial finished (the light snake's episode).
 * @typedef {object} TrialDetail
 * @property {string} task
 * @property {number} trial 1-based
 * @property {string} mode `train` or `greedy`
 * @property {string} arena `empty` or `pegs`
 * @property {number} decisions
 * @property {number} reward the trial's total reward
 * @property {number} seconds simulated seconds
 * @property {string} end how it ended
 */

/**
 * A training episode reached the goal (maze: the exit).
 * @typedef {object} GoalDetail
 * @property {string} task
 * @property {number} episode the episode that reached it, 1-based
 * @property {number} steps its path length
 */

/**
 * Training used up its budget (crawler: `budget` steps; co-design: every design of the schedule).
 * @typedef {object} BudgetDoneDetail
 * @property {string} task
 * @property {number} steps environment steps trained (crawler) or designs trained (co-design)
 */

/**
 * A co-design design finished training.
 * @typedef {object} DesignDetail
 * @property {string} task
 * @property {number} id the design's index in the run, 0-based
 * @property {string} kind `initial`, `optimised`, `random` or `cmaes`
 * @property {number[]} design its 8 variable segment lengths, m
 * @property {number} maxReturn the best episode return it reached
 * @property {number} designsDone designs finished so far, this one included
 */

/**
 * Something failed: a bad attribute or config, a failed command, or the worker stopped.
 * @typedef {object} ErrorDetail
 * @property {string} task
 * @property {string} message what the lab shows on its error line
 * @property {boolean} fatal the worker stopped (Restart starts a new one)
 * @property {string | null} kind the failed call's error `kind` (the package's
 *   `SnakelabErrorKind`: `"config"`, `"policy-file"`, ...), null when the failure is not one
 * @property {string | null} field that error's `field` (a config field's path or an argument's
 *   name), null when it names none
 */

/**
 * Every event by name, with its `CustomEvent` type.
 * @typedef {object} SnakeLabEventMap
 * @property {CustomEvent<ReadyDetail>} ready
 * @property {CustomEvent<EpisodeDetail>} episode
 * @property {CustomEvent<TrialDetail>} trial
 * @property {CustomEvent<GoalDetail>} goal
 * @property {CustomEvent<BudgetDoneDetail>} budgetdone
 * @property {CustomEvent<DesignDetail>} design
 * @property {CustomEvent<ErrorDetail>} error
 */

/** An event a task's frame carries: what the element dispatches. @typedef {{type: string, detail: object}} LabEvent */

/**
 * The events' names, in the order of the typedefs above. A value, so a page imports it from the
 * element's folder (`import { EVENT_NAMES, on } from './www/events.js'`): `snakelab/element`
 * re-exports only the types.
 */
export const EVENT_NAMES = Object.freeze(['ready', 'episode', 'trial', 'goal', 'budgetdone', 'design', 'error']);

/**
 * Dispatches `type` with `detail` from `element`: bubbling, composed, not cancelable. The
 * element's own (its API reference leaves it out).
 * @internal
 * @param {EventTarget} element
 * @param {string} type one of {@link EVENT_NAMES}
 * @param {object} detail
 */
export function dispatch(element, type, detail) {
  if (!EVENT_NAMES.includes(type)) throw new Error(`unknown snake-lab event '${type}'`);
  element.dispatchEvent(new CustomEvent(type, { detail, bubbles: true, composed: true }));
}

/**
 * `element.addEventListener(type, listener)` with the listener's event typed by name, for
 * TypeScript and editors; returns a function that removes it. Imported from the element's
 * folder, as {@link EVENT_NAMES} is.
 * @template {keyof SnakeLabEventMap} K
 * @param {EventTarget} element
 * @param {K} type
 * @param {(event: SnakeLabEventMap[K]) => void} listener
 * @param {AddEventListenerOptions} [options]
 * @returns {() => void}
 */
export function on(element, type, listener, options) {
  const handler = /** @type {EventListener} */ (listener);
  element.addEventListener(type, handler, options);
  return () => element.removeEventListener(type, handler, options);
}
