// "Explain the last step": the rule of a tabular Q-learner's newest update, written out with
// the numbers the Rust learner returned for it (a frame's `explain`, src/agent/q_update.rs), and
// how ε-greedy chose the action. Shown while the lab is paused (after Step), never while it
// trains; the `explain` attribute turns it on for an embed. Nothing here computes a learning
// number: every figure shown is one of Rust's, only rounded for reading. Shared by the maze,
// light-snake and Snake-game views.
import { el } from './ui.js';

/** The attribute that opens the explanation in an embed (each view lists it in `static attributes`). */
export const EXPLAIN_ATTRIBUTE = 'explain';

// A number for reading: at most three decimals, a true minus sign.
export function fmt(v) {
  return String(Number(v.toFixed(3))).replace('-', '−');
}

// A number placed after an operator: negative ones in parentheses, as `0.9 × (−4.62)`.
export const term = (v) => (v < 0 ? `(${fmt(v)})` : fmt(v));

// One of Rust's figures in the panel: its rounded text, the exact value in `data-value` (what the
// e2e test compares with the learner's report).
export function figure(name, v, text = fmt(v)) {
  return el('span', { class: 'figure', 'data-field': name, 'data-value': String(v) }, text);
}

export class ExplainPanel {
  // `labels`: `{state(s), action(a)}` naming a state and an action as the view shows them;
  // `announce(text)`: the element's live region; `onChange()`: redraw what the panel highlights.
  constructor({ labels, announce, onChange = () => {} }) {
    this.labels = labels;
    this.announce = announce;
    this.onChange = onChange;
    this.running = false;
    this.update = null;
    this.toggle = el('input', { type: 'checkbox', class: 'explain-toggle' });
    this.toggle.onchange = () => this.render();
    this.body = el('div', { class: 'explain-body' });
    this.element = el('section', { class: 'explain', 'aria-label': 'the last update explained' },
      el('label', {}, this.toggle, ' explain each step (while paused: press Step)'), this.body);
  }

  /** Whether the explanation is wanted (the checkbox; the `explain` attribute ticks it). */
  set enabled(on) {
    this.toggle.checked = on;
    this.render();
  }

  get enabled() {
    return this.toggle.checked;
  }

  /** The clock started (the explanation hides) or stopped (it shows again). */
  setRunning(running) {
    this.running = running;
    this.render();
  }

  /**
   * The newest update as the frame carries it (`null` before the first); a frame without the
   * field (a student's own agent, which is not Rust's learner) has nothing to explain: hidden.
   */
  show(update) {
    this.element.hidden = update === undefined;
    const same = update?.update === this.update?.update;
    this.update = update ?? null;
    if (!same) this.render();
  }

  /** The table cell to highlight, `{state, action}`, while the explanation is shown; else null. */
  get cell() {
    return this.visible && this.update ? { state: this.update.state, action: this.update.action } : null;
  }

  /** The state transition `[s, s′]` to highlight (the light snake's state graph), or null. */
  get transition() {
    return this.cell ? [this.update.state, this.update.nextState] : null;
  }

  get visible() {
    return this.enabled && !this.running;
  }

  render() {
    const u = this.update;
    this.body.hidden = !this.visible;
    if (!this.visible) {
      this.body.replaceChildren();
      this.onChange();
      return;
    }
    if (!u) {
      this.body.replaceChildren(el('p', {}, 'No update yet: press Step to take one and see how it changes the table.'));
      this.onChange();
      return;
    }
    const q = `Q(${this.labels.state(u.state)}, ${this.labels.action(u.action)})`;
    const rule = u.terminated ? `${q} ← Q + α (r − Q)` : `${q} ← Q + α (r + γ max Q(s′, ·) − Q)`;
    const target = u.terminated
      ? [figure('reward', u.reward)]
      : [figure('reward', u.reward), ' + ', figure('gamma', u.gamma), ' × ', figure('maxNext', u.maxNext, term(u.maxNext))];
    const numbers = el('p', { class: 'explain-numbers' }, '= ', figure('old', u.old), ' + ', figure('alpha', u.alpha), ' × (',
      ...target, ' − ', figure('old', u.old, term(u.old)), ') = ', el('strong', {}, figure('new', u.new)));
    const list = el('dl', { class: 'explain-list' },
      ...pair('s', this.labels.state(u.state)), ...pair('a', this.labels.action(u.action)),
      ...pair('r', figure('reward', u.reward)), ...pair('s′', `${this.labels.state(u.nextState)}${u.terminated ? ' (episode over)' : ''}`),
      ...pair('TD target', figure('target', u.target)), ...pair('TD error', figure('tdError', u.tdError)),
      ...pair('Q(s, a)', el('span', {}, figure('old', u.old), ' → ', figure('new', u.new))));
    this.body.replaceChildren(
      el('p', { class: 'explain-rule' }, `Update ${u.update}: `, el('code', {}, rule)), numbers, list,
      el('p', { class: 'explain-choice' }, this.choice(u)));
    this.announce(this.sentence(u));
    this.onChange();
  }

  // How ε-greedy chose the action, with its probability (Rust's).
  choice(u) {
    const p = figure('probability', u.probability);
    const eps = figure('epsilon', u.epsilon);
    if (u.explored) return el('span', {}, 'Chosen by exploring: with probability ε = ', eps, ' a random action; this one had probability ', p, ' in all.');
    return el('span', {}, `Chosen greedily: the highest Q in row ${this.labels.state(u.state)} (ε = `, eps, '); probability ', p, '.');
  }

  // The same in one sentence, for a screen reader.
  sentence(u) {
    const how = u.explored ? 'explored' : 'greedy';
    const target = u.terminated ? `the episode ended, so the target is the reward ${fmt(u.reward)}`
      : `target ${fmt(u.reward)} plus ${fmt(u.gamma)} times ${fmt(u.maxNext)} is ${fmt(u.target)}`;
    return `Update ${u.update}: in state ${this.labels.state(u.state)} the action ${this.labels.action(u.action)} (${how}, probability ${fmt(u.probability)}) `
      + `got reward ${fmt(u.reward)} and led to state ${this.labels.state(u.nextState)}; ${target}; `
      + `Q went from ${fmt(u.old)} to ${fmt(u.new)}, by α ${fmt(u.alpha)} times the error ${fmt(u.tdError)}.`;
  }
}

function pair(name, value) {
  return [el('dt', {}, name), el('dd', {}, value)];
}
