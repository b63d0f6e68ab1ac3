// "Explain the last step" for the Snake game's DQN: its newest gradient step on the first
// transition of its minibatch, written out with the numbers the Rust learner returned (the
// frame's `learners.dqn.explain`, src/agent/dqn_update.rs): the target y = r + γ (1 − done) max
// Q_target(s′, ·), Q(s, a) before and after, that transition's squared error and the batch's
// mean loss, the greedy action at the learner's current state, and how ε-greedy chose the newest
// move. Shown while the lab is paused, as the tabular panel is (its checkbox turns both on).
// Nothing here computes a learning number: each figure is Rust's, only rounded for reading.
import { el } from '../ui.js';
import { figure, fmt, term } from '../explain.js';

// Small numbers (a loss of 0.00004) keep two significant digits rather than rounding to 0.
const small = (v) => (v !== 0 && Math.abs(v) < 0.001 ? v.toPrecision(2).replace('-', '−') : fmt(v));

// An observation as the page can show it: 0/1 features as a bit string, else its first values.
export function describeObs(obs) {
  if (obs.length <= 16 && obs.every((v) => v === 0 || v === 1)) return obs.join('');
  const head = obs.slice(0, 6).map((v) => fmt(v)).join(', ');
  return `${obs.length} values (${head}${obs.length > 6 ? ', …' : ''})`;
}

export class DqnExplainPanel {
  // `enabled()`: whether the explanation is wanted (the tabular panel's checkbox); `labels`:
  // the action labels; `announce(text)`: the element's live region.
  constructor({ enabled, announce }) {
    this.isEnabled = enabled;
    this.announce = announce;
    this.labels = ['straight', 'left', 'right'];
    this.running = false;
    this.update = undefined;
    this.element = el('section', { class: 'explain explain-dqn', 'aria-label': 'DQN’s last update explained', hidden: '' });
  }

  setLabels(labels) {
    this.labels = labels;
  }

  setRunning(running) {
    this.running = running;
    this.render();
  }

  get visible() {
    return this.isEnabled() && !this.running && this.update !== undefined;
  }

  /** The frame's `learners.dqn.explain` (`null` before the first step; `undefined`: no DQN). */
  show(update) {
    const same = update?.update === this.update?.update && (update === undefined) === (this.update === undefined);
    this.update = update;
    if (!same) this.render();
  }

  render() {
    const u = this.update;
    this.element.hidden = !this.visible;
    if (!this.visible) {
      this.element.replaceChildren();
      return;
    }
    const title = el('h4', {}, 'DQN: the last gradient step');
    if (!u) {
      this.element.replaceChildren(title, el('p', {}, 'No gradient step yet: DQN fills its replay buffer first (learning starts after its first steps), then learns on every step.'));
      return;
    }
    const label = (a) => this.labels[a] ?? String(a);
    const done = u.terminated;
    const rule = done ? 'y = r (the game ended)' : 'y = r + γ max_a′ Q_target(s′, a′)';
    const target = done
      ? el('p', { class: 'explain-numbers' }, 'y = ', figure('reward', u.reward), ' = ', el('strong', {}, figure('target', u.target)))
      : el('p', { class: 'explain-numbers' }, 'y = ', figure('reward', u.reward), ' + ', figure('gamma', u.gamma), ' × ',
        figure('maxNext', u.maxNext, term(u.maxNext)), ' = ', el('strong', {}, figure('target', u.target)));
    const loss = el('p', { class: 'explain-numbers' }, 'loss = (Q(s, a) − y)² = (', figure('qOld', u.qOld), ' − ', figure('target', u.target, term(u.target)),
      ')² = ', el('strong', {}, figure('sampleLoss', u.sampleLoss, small(u.sampleLoss))), '; the batch’s mean (MSE) ', figure('batchLoss', u.batchLoss, small(u.batchLoss)));
    const nextQ = u.nextQ.map((v, a) => el('span', {}, a ? ', ' : '', `${label(a)} `, figure(`nextQ.${a}`, v), a === u.nextAction ? ' ★' : ''));
    const list = el('dl', { class: 'explain-list' },
      ...pair('s', describeObs(u.obs)), ...pair('a', label(u.action)), ...pair('r', figure('reward', u.reward)),
      ...pair('s′', `${describeObs(u.nextObs)}${done ? ' (game over)' : ''}`),
      ...pair('Q_target(s′, ·)', el('span', {}, ...nextQ)),
      ...pair('Q(s, a)', el('span', {}, figure('qOld', u.qOld), ' → ', figure('qNew', u.qNew), ' after the step')),
      ...pair('error', figure('error', u.error, small(u.error))));
    this.element.replaceChildren(title,
      el('p', { class: 'explain-rule' }, `Update ${u.update} (after ${u.step.toLocaleString()} moves), on the first of its ${u.batch} sampled transitions: `, el('code', {}, rule)),
      target, loss, list, el('p', { class: 'explain-choice' }, this.choice(u, label)));
    this.announce(this.sentence(u, label));
  }

  choice(u, label) {
    const eps = figure('epsilon', u.epsilon);
    const how = u.explored
      ? el('span', {}, 'The newest move was chosen by exploring: with probability ε = ', eps, ' a random move.')
      : el('span', {}, 'The newest move was chosen greedily (ε = ', eps, ').');
    const g = u.greedy;
    const now = g ? el('span', {}, ` Now the greedy move is ${label(g.action)}, Q = `, figure('greedy.q', g.q), '.') : ' A new game starts at the next step.';
    return el('span', {}, how, now);
  }

  sentence(u, label) {
    const target = u.terminated ? `the game ended, so the target is the reward ${fmt(u.reward)}`
      : `the target is ${fmt(u.reward)} plus ${fmt(u.gamma)} times ${fmt(u.maxNext)}, ${fmt(u.target)}`;
    const now = u.greedy ? ` Greedy now: ${label(u.greedy.action)}, Q ${fmt(u.greedy.q)}.` : '';
    return `DQN update ${u.update}: for a sampled move ${label(u.action)} with reward ${fmt(u.reward)}, ${target}; `
      + `Q(s, a) was ${fmt(u.qOld)}, loss ${small(u.sampleLoss)} (batch mean ${small(u.batchLoss)}), and is ${fmt(u.qNew)} after the step; `
      + `ε ${fmt(u.epsilon)}, the last move ${u.explored ? 'explored' : 'greedy'}.${now}`;
  }
}

function pair(name, value) {
  return [el('dt', {}, name), el('dd', {}, value)];
}
