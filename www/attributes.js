// The attributes a <snake-lab> element reads, and the warning for one it does not: an unknown or
// misspelled attribute is named in the console with the closest known one (by edit distance),
// instead of being silently ignored.

/**
 * The element's own attributes; each task's view adds its own (`static attributes`). `runs="8"`
 * trains that many seeds at once (www/runs/); `compare="learning.learning_rate:0.5"` trains each
 * of them twice, A at the lab's own value of that setting (a path into the lab's config) and B at
 * the value after the colon (JSON, or an enum's name), and shows "A vs B": the difference of
 * their final values with its 95 % interval and a permutation test's p, from the Rust summary.
 */
export const ELEMENT_ATTRIBUTES = Object.freeze(['task', 'speed', 'autoplay', 'config', 'runs', 'compare', 'activity']);

/**
 * `agent="my-agent.js"`: a student's own agent (a module exporting `act(obs, info)` and
 * optionally `learn(transition)`, `reset({greedy})`, `values()`, `epsilon`), resolved against
 * the page, runs in place of the lab's learner against the same environment. Read by the maze,
 * light-snake (either arena), Snake-game (board or endless map) and crawler views. The co-design
 * lab takes none: it is a search over bodies in which every design is scored by training a fresh
 * SAC learner in a job worker, so there is no one agent to swap in (drive one serpent yourself
 * with the package's `new Env('serpent', {design})`).
 */
export const AGENT_ATTRIBUTE = 'agent';

/** Set by the element itself while the clock runs; never a setting. */
export const STATE_ATTRIBUTES = Object.freeze(['running']);

// HTML's global attributes (and the prefixes of its families), which any element may carry.
const GLOBAL_ATTRIBUTES = new Set(['id', 'class', 'style', 'title', 'hidden', 'lang', 'dir', 'tabindex', 'slot',
  'part', 'role', 'is', 'draggable', 'translate', 'inert', 'nonce', 'accesskey', 'autofocus', 'contenteditable',
  'enterkeyhint', 'exportparts', 'inputmode', 'itemid', 'itemprop', 'itemref', 'itemscope', 'itemtype', 'popover',
  'spellcheck', 'autocapitalize']);
const GLOBAL_PREFIXES = ['aria-', 'data-', 'on'];

/** Levenshtein distance between `a` and `b`: the fewest one-letter edits between them. */
export function editDistance(a, b) {
  let row = Array.from({ length: b.length + 1 }, (_, j) => j);
  for (let i = 1; i <= a.length; i++) {
    const next = [i];
    for (let j = 1; j <= b.length; j++) {
      next[j] = Math.min(row[j] + 1, next[j - 1] + 1, row[j - 1] + (a[i - 1] === b[j - 1] ? 0 : 1));
    }
    row = next;
  }
  return row[b.length];
}

/** The known name nearest `name` (the first of equals, in `known`'s order). */
export function closest(name, known) {
  let best = known[0];
  for (const candidate of known) if (editDistance(name, candidate) < editDistance(name, best)) best = candidate;
  return best;
}

/** Whether `name` is one of HTML's global attributes, which the element leaves alone. */
export function isGlobalAttribute(name) {
  return GLOBAL_ATTRIBUTES.has(name) || GLOBAL_PREFIXES.some((p) => name.startsWith(p));
}

/**
 * The console warning for `name` if a lab of `task` does not read it (`known`: the element's
 * and the view's attributes), or null.
 */
export function unknownAttributeWarning(task, name, known) {
  if (known.includes(name) || STATE_ATTRIBUTES.includes(name) || isGlobalAttribute(name)) return null;
  return `<snake-lab task="${task}">: unknown attribute "${name}", ignored; did you mean "${closest(name, known)}"?`;
}
