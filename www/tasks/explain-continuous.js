// "Explain the last step" for the continuous learners (SAC, CrossQ): the decision the step took
// as the Rust learner sees it (a frame's `explain`, src/agent/sac_explain.rs), drawn as small
// bars beside the robot: per joint the policy's ±σ band within the action range with its greedy
// rate and the rate taken, the two critics' Q of the action taken, the temperature α; and the
// last gradient step's losses. Shown while paused (after Step), never while it trains; the
// `explain` attribute turns it on for an embed. Nothing here computes a learning number: every
// figure is Rust's, only rounded for reading; the bars place Rust's numbers on their range.
import { el } from './ui.js';
import { figure, fmt } from './explain.js';

// A value's place on [lo, hi], in percent of the bar (clamped, so a bar never overflows).
const at = (v, lo, hi) => Math.min(100, Math.max(0, ((v - lo) / (hi - lo)) * 100));

// A decorative bar: the numbers beside it say the same in text.
const track = (...parts) => el('span', { class: 'bar-track', 'aria-hidden': 'true' }, ...parts);
const mark = (cls, left, width) => el('span', { class: cls, style: `left:${left}%${width === undefined ? '' : `;width:${width}%`}` });

export class ContinuousExplainPanel {
  // `announce(text)`: the element's live region; `unit`: the actions' unit ("rad/s").
  constructor({ announce, unit = '' }) {
    this.announce = announce;
    this.unit = unit;
    this.running = false;
    this.explain = null;
    this.toggle = el('input', { type: 'checkbox', class: 'explain-toggle' });
    this.toggle.onchange = () => this.render();
    this.body = el('div', { class: 'explain-body' });
    this.element = el('section', { class: 'explain explain-continuous', 'aria-label': 'the last step explained' },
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
   * The last decision as the frame carries it (`null` before the first step); a frame without
   * the field (a student's own agent, not Rust's learner) has nothing to explain: hidden.
   */
  show(explain) {
    this.element.hidden = explain === undefined;
    const same = JSON.stringify(explain) === JSON.stringify(this.explain);
    this.explain = explain ?? null;
    if (!same) this.render();
  }

  get visible() {
    return this.enabled && !this.running;
  }

  render() {
    const e = this.explain;
    this.body.hidden = !this.visible;
    if (!this.visible) return this.body.replaceChildren();
    if (!e) return this.body.replaceChildren(el('p', {}, 'No step yet: press Step to take one and see how the learner values it.'));
    const joints = e.action.map((_, j) => this.joint(e, j));
    this.body.replaceChildren(
      el('p', { class: 'explain-rule' }, this.heading(e)),
      el('div', { class: 'explain-bars' }, ...this.critics(e), this.alpha(e), ...joints),
      el('p', { class: 'legend' }, el('span', { class: 'key-band' }), ' policy mean ± σ (after tanh) ',
        el('span', { class: 'key-mean' }), ' greedy ', el('span', { class: 'key-taken' }), ' taken'),
      el('p', { class: 'explain-losses' }, ...this.losses(e)));
    this.announce(this.sentence(e));
  }

  heading(e) {
    if (e.update === 0) {
      return el('span', {}, `Step ${e.steps}: no gradient step yet; learning starts after `, figure('learningStarts', e.learningStarts), ' steps of random actions.');
    }
    return el('span', {}, 'After update ', figure('update', e.update), ` (step ${e.steps}): how the learner sees the action it just took.`);
  }

  // Q₁ and Q₂ of the taken action, on one scale around zero (the larger |Q| fills half the bar).
  critics(e) {
    const scale = Math.max(Math.abs(e.q[0] ?? 0), Math.abs(e.q[1] ?? 0)) || 1;
    return e.q.map((q, c) => {
      const w = (Math.abs(q ?? 0) / scale) * 50;
      return el('div', { class: 'explain-bar' }, el('span', { class: 'bar-name' }, `Q${c === 0 ? '₁' : '₂'}(s, a)`),
        track(mark('bar-zero', 50), mark('bar-q', q < 0 ? 50 - w : 50, w)), el('span', { class: 'bar-value' }, this.num(`q.${c}`, q)));
    });
  }

  // α on [0, 1] (it starts at 1 and falls as the policy's entropy reaches its target).
  alpha(e) {
    return el('div', { class: 'explain-bar' }, el('span', { class: 'bar-name' }, 'α'),
      track(mark('bar-q', 0, Math.min(1, e.alpha ?? 0) * 100)), el('span', { class: 'bar-value' }, this.num('alpha', e.alpha)));
  }

  // Joint j: the ±σ band, the greedy rate and the taken rate within the action range.
  joint(e, j) {
    const [lo, hi] = [e.low[j], e.high[j]];
    const [a, b] = [at(e.bandLow[j], lo, hi), at(e.bandHigh[j], lo, hi)];
    return el('div', { class: 'explain-bar explain-joint', 'data-joint': String(j) },
      el('span', { class: 'bar-name' }, `joint ${j + 1}`),
      track(mark('bar-band', a, b - a), mark('bar-mean', at(e.greedy[j], lo, hi)), mark('bar-taken', at(e.action[j], lo, hi))),
      el('span', { class: 'bar-value' }, 'mean ', this.num(`mean.${j}`, e.mean[j]), ' ± ', this.num(`std.${j}`, e.std[j]),
        ' before tanh; took ', this.num(`action.${j}`, e.action[j]), ` ${this.unit}`));
  }

  losses(e) {
    if (e.update === 0) return ['α ', this.num('alpha', e.alpha), ' is the starting temperature; the critics and the policy are still as initialised.'];
    return ['Last batch: critic loss ', this.num('criticLoss', e.criticLoss), ', actor loss ', this.num('actorLoss', e.actorLoss), '.'];
  }

  // One of Rust's figures (`null`: not a finite number, a diverged critic).
  num(name, v) {
    return v === null ? el('span', { 'data-field': name }, 'not a number') : figure(name, v);
  }

  // The same in one sentence, for a screen reader.
  sentence(e) {
    const n = (v) => (v === null ? 'not a number' : fmt(v));
    const joints = e.action.map((_, j) => `joint ${j + 1} mean ${n(e.mean[j])} ± ${n(e.std[j])}, took ${n(e.action[j])}`).join('; ');
    const start = e.update === 0 ? `Step ${e.steps}, before learning starts` : `Update ${e.update}`;
    const losses = e.update === 0 ? '' : `; critic loss ${n(e.criticLoss)}, actor loss ${n(e.actorLoss)}`;
    return `${start}: critics value the taken action at ${n(e.q[0])} and ${n(e.q[1])}; α = ${n(e.alpha)}${losses}; ${joints}.`;
  }
}
