// Page side of the Snake game (from the project report of Giri et al.): the lab's wiring of the
// race (race.js: one board per agent, all on the same seed, at its own speed), the learners'
// curves, the tabular agent's Q-values in its race board's current state, the leaderboard (played
// in the worker in chunks, with progress), settings and export/import of the tabular table. It
// only draws what the worker sends.
//
// Two clocks: the element's Train/Pause/Step/speed train the learners; the race has its own
// play/pause and speed (race.js).
import { LiveChart } from '../../chart.js';
import { lastRecord, readRecord, readRecords } from '../layout.js';
import { SavedRun, storeKey } from '../saved-run.js';
import { download, el, heat, onFileDrop } from '../ui.js';
import { agentName, agentUrl } from '../student.js';
import { AGENT_ATTRIBUTE } from '../../attributes.js';
import { snakePlay } from '../play.js';
import { EXPLAIN_ATTRIBUTE, ExplainPanel } from '../explain.js';
import { DqnExplainPanel } from './explain-dqn.js';
import { Race } from './race.js';

// The agents, the learners' titles, the end codes and what DQN may observe come from Rust, with
// the lab's info (`agents`, `learnerTitles`, `ends`, `dqnFeatures`).
// A learner's title: the lab's own, or the student's agent by its file name.
const learnerTitle = (info, learner) => info.learnerTitles[learner] ?? `your agent ${learner}`;
const HEADING_ARROWS = ['↑', '→', '↓', '←'];

const fmt = (v, d = 1) => (Number.isFinite(v) ? v.toFixed(d) : '–');
const signed = (v) => `${v < 0 ? '−' : ''}${Math.abs(v).toFixed(2)}`;

// The embed attributes that set a learning field: attribute → field.
const LEARNING_ATTRIBUTES = { alpha: 'learning_rate', gamma: 'discount', epsilon: 'eps_start', 'epsilon-decay': 'eps_decay' };

export class View {
  static attributes = ['board-size', 'seed', 'agents', 'games', 'race-speed', 'map', AGENT_ATTRIBUTE, EXPLAIN_ATTRIBUTE, ...Object.keys(LEARNING_ATTRIBUTES)];
  static title = 'Snake game — Q-learning, DQN and path-finding planners racing, from the project report “Autonomous Agent Using Reinforcement Learning” (Giri et al.)';

  // Training pace, in learner steps.
  static clock = {
    speeds: [['10 steps/s', 10], ['100 steps/s', 100], ['1k steps/s', 1000], ['10k steps/s', 10000], ['100k steps/s', 100000], ['as fast as it goes', Infinity]],
    defaultSpeed: 10000,
    stepSize: 1,
  };

  constructor(root, lab) {
    this.lab = lab;
    this.info = null;
    this.frame = null;
    this.leaderboardRun = null;

    const field = (label, name, value, extra = {}) =>
      el('label', {}, label, el('input', { name, value: String(value), size: '6', ...extra }));
    // The agents' boxes arrive with the lab's info (setAgentBoxes); until then the racers are
    // the `agents` attribute's, or Rust's default.
    this.agentBoxes = [];
    this.agentOrder = null;
    this.agentsEl = el('div', { class: 'agents' });
    this.form = el('form', { class: 'settings', onsubmit: (e) => { e.preventDefault(); lab.reset(); } },
      el('fieldset', {}, el('legend', {}, 'Board and race'),
        field('board side', 'side', '', { type: 'number', min: '4', max: '32', title: 'Hamiltonian needs an even side' }),
        field('seed', 'seed', '', { type: 'number', min: '0' }),
        field('steps per food (blank: 4 × cells)', 'max_steps_per_food', '', { type: 'number', min: '1' }),
        this.agentsEl),
      el('fieldset', {}, el('legend', {}, 'Tabular Q-learning'),
        field('α', 'learning_rate', ''),
        field('γ', 'discount', ''),
        field('ε start', 'eps_start', ''),
        field('ε decay / episode', 'eps_decay', ''),
        field('ε min', 'eps_min', ''),
        field('greedy evaluation every (episodes)', 'eval_every', '', { type: 'number', min: '0' }),
        field('games per evaluation', 'eval_games', '', { type: 'number', min: '1' })),
      el('fieldset', {}, el('legend', {}, 'DQN (when it races)'),
        field('learning rate', 'dqn_lr', ''),
        field('γ', 'dqn_gamma', ''),
        field('batch', 'dqn_batch', '', { type: 'number', min: '1' }),
        field('hidden layers', 'dqn_hidden', ''),
        // Its options arrive with the lab's info (setFeatureOptions); until then it is blank
        // and the lab takes Rust's default.
        el('label', {}, 'observes ', el('select', { name: 'dqn_features' }))),
      el('button', { type: 'submit', class: 'primary' }, 'Apply (restarts everything)'));

    // Learning.
    this.chartsEl = el('div', { class: 'charts snake-charts' });
    this.savedRun = new SavedRun(lab);
    this.qEl = el('div', { class: 'qview' });
    this.fileInput = el('input', { type: 'file', accept: '.json,application/json', hidden: '' });
    this.fileInput.onchange = () => this.fileInput.files[0] && this.importFile(this.fileInput.files[0]);

    // Leaderboard.
    this.gamesInput = el('input', { type: 'number', name: 'games', min: '1', max: '100000', value: '1000', 'aria-label': 'games per agent' });
    this.lbSide = el('input', { type: 'number', name: 'lb_side', min: '4', max: '32', value: '10', 'aria-label': 'leaderboard board side' });
    this.lbButton = el('button', { type: 'button', class: 'primary', onclick: () => this.runLeaderboard() }, 'Run leaderboard');
    this.lbProgress = el('progress', { max: '1', value: '0' });
    this.lbStatus = el('span', { class: 'lb-status' });
    this.lbTable = el('table', { class: 'leaderboard' });
    this.lbCopy = el('button', { type: 'button', hidden: '', onclick: () => navigator.clipboard?.writeText(this.lbMarkdown ?? '') }, 'Copy as markdown');

    // The tabular learner's newest training update with its numbers, while paused (its cell
    // outlined when the race board shows the same state).
    this.explain = new ExplainPanel({
      labels: { state: (s) => s.toString(2).padStart(11, '0'), action: (a) => this.info?.actionLabels[a] ?? String(a) },
      announce: (text) => lab.announce?.(text),
      onChange: () => this.explainChanged(),
    });
    // DQN's newest gradient step (the same checkbox); the race draws the planners' searches on
    // their boards while it is paused.
    this.dqnExplain = new DqnExplainPanel({ enabled: () => this.explain.enabled, announce: (text) => lab.announce?.(text) });
    this.race = new Race(lab, { explaining: () => this.explain.enabled });
    root.append(
      this.race.element,
      el('div', { class: 'columns' },
        el('div', { class: 'col learn-col' },
          el('h3', {}, 'Learning ', el('small', {}, 'Train / Pause / Step above train the learners; their race boards play the greedy policy')),
          this.chartsEl, this.savedRun.element),
        el('div', { class: 'col q-col' },
          el('h3', {}, 'Tabular Q-values now ', el('small', {}, 'on its race board; ★ greedy')),
          this.qEl, this.explain.element, this.dqnExplain.element,
          el('div', { class: 'row' },
            el('button', { type: 'button', onclick: () => this.exportJson() }, 'Export table JSON'),
            el('button', { type: 'button', onclick: () => this.exportPolicy('exportC', 'tabular-q', 'snake_q_table.h') }, 'Export table C'),
            el('button', { type: 'button', onclick: () => this.exportPolicy('exportC', 'dqn', 'snake_dqn.h') }, 'Export DQN C'),
            el('button', { type: 'button', onclick: () => this.exportPolicy('exportOnnx', 'dqn', 'snake_dqn.onnx') }, 'Export DQN ONNX'),
            el('button', { type: 'button', onclick: () => this.fileInput.click() }, 'Import table JSON…'),
            this.fileInput))),
      el('h3', {}, 'Leaderboard ', el('small', {}, 'every agent on the same seeds; learners enter with a frozen copy of their current greedy policy')),
      el('div', { class: 'row' }, el('label', {}, 'games per agent ', this.gamesInput),
        el('label', {}, 'on a ', this.lbSide, ' board (the public records are on 8×8)'), this.lbButton, this.lbProgress, this.lbStatus, this.lbCopy),
      this.lbTable,
      (this.play = snakePlay(this)).element,
      el('details', { class: 'settings-box' }, el('summary', {}, 'Settings'), this.form));
    // The race boards already play the learners' greedy policies: the element's "watch greedy
    // policy" box has nothing to add here.
    root.getRootNode().querySelector('[data-act=greedy]')?.closest('label')?.setAttribute('hidden', '');
    onFileDrop(root, (file) => this.importFile(file));
  }

  // One box per agent Rust knows (`agents`: [{name, label, learns}]), made once.
  setAgentBoxes(agents) {
    if (this.agentBoxes.length) return;
    this.agentBoxes = agents.map(({ name, label, learns }) =>
      el('label', { title: learns ? 'learns by trial and error (Train)' : 'a fixed planner' },
        el('input', { type: 'checkbox', name: `agent-${name}`, value: name }), ` ${label}`));
    this.agentsEl.replaceChildren(el('span', {}, 'agents: '), ...this.agentBoxes);
  }

  // Boards follow `names`' order; agents ticked later go after them.
  setAgents(names) {
    this.agentOrder = names;
    for (const box of this.agentBoxes) {
      const input = box.querySelector('input');
      input.checked = names.includes(input.value);
    }
  }

  // Embed attributes: board-size, seed, agents (comma list), race-speed (ticks/s), games,
  // alpha, gamma, epsilon, epsilon-decay, map (board|endless), agent (the student's own);
  // speed and autoplay are the element's.
  // `opening`: the page's first build, which continues the lab saved in this browser, if any;
  // a later attribute change builds a new one.
  configFromAttributes(host, { opening = false } = {}) {
    // One saved lab per Snake game of a page, kept in this browser; opening the page continues it.
    this.store = storeKey(host, 'snake-game');
    const f = this.form.elements;
    const attr = (name) => host.getAttribute(name);
    this.agent = agentUrl(host);
    this.endless = host.hasAttribute('map') && attr('map') === 'endless';
    if (host.hasAttribute('map') && !['board', 'endless'].includes(attr('map'))) throw new Error(`unknown map '${attr('map')}' (known: board, endless)`);
    if (host.hasAttribute('board-size')) f.side.value = attr('board-size');
    if (host.hasAttribute('seed')) f.seed.value = attr('seed');
    if (host.hasAttribute('agents')) this.setAgents(attr('agents').split(',').map((s) => s.trim()).filter(Boolean));
    if (host.hasAttribute('games')) this.gamesInput.value = attr('games');
    for (const [a, name] of Object.entries(LEARNING_ATTRIBUTES)) if (host.hasAttribute(a)) f[name].value = attr(a);
    if (host.hasAttribute('race-speed')) this.race.setSpeed(Number(attr('race-speed')));
    if (opening || host.hasAttribute(EXPLAIN_ATTRIBUTE)) this.explain.enabled = host.hasAttribute(EXPLAIN_ATTRIBUTE);
    // The race plays from the start unless race-speed="0".
    this.raceAutoplay = attr('race-speed') !== '0';
    return { ...this.config(), restore: opening };
  }

  // The form as a partial SnakeGameLabConfig: only the fields that hold something (a blank one
  // keeps Rust's default, which the worker lays underneath); non-numbers are passed through so
  // Rust names the bad field.
  config() {
    const f = this.form.elements;
    const given = (name) => f[name].value.trim() !== '';
    const num = (name) => Number(f[name].value);
    // `{key: value}` for each form field that holds something.
    const pick = (pairs) => Object.fromEntries(pairs.filter(([, name]) => given(name)).map(([key, name]) => [key, num(name)]));
    const order = this.agentOrder ?? [];
    const rank = (name) => (order.includes(name) ? order.indexOf(name) : order.length);
    // Before the lab's info there are no boxes: the attribute's agents, else Rust's default.
    const racers = this.agentBoxes.length
      ? this.agentBoxes.map((b) => b.querySelector('input')).filter((i) => i.checked).map((i) => i.value).sort((a, b) => rank(a) - rank(b))
      : this.agentOrder ?? undefined;
    const board = pick([['rows', 'side'], ['cols', 'side'], ['max_steps_per_food', 'max_steps_per_food']]);
    const epsilon = pick([['start', 'eps_start'], ['decay', 'eps_decay'], ['min', 'eps_min']]);
    const learning = pick([['learning_rate', 'learning_rate'], ['discount', 'discount']]);
    if (Object.keys(epsilon).length) learning.epsilon = epsilon;
    const map = this.endless ? { endless: {} } : { board };
    const config = { map, racers, learning, ...pick([['seed', 'seed'], ['eval_every', 'eval_every'], ['eval_games', 'eval_games']]), agent: this.agent, store: this.store ?? null };
    if (racers?.includes('dqn')) {
      config.dqn = pick([['learning_rate', 'dqn_lr'], ['gamma', 'dqn_gamma'], ['batch_size', 'dqn_batch']]);
      if (given('dqn_hidden')) config.dqn.hidden = f.dqn_hidden.value.split(',').map((s) => Number(s.trim()));
      if (given('dqn_features')) config.dqn_features = f.dqn_features.value;
    }
    return config;
  }

  // The form shows the settings the lab runs with (Rust's defaults where nothing was set).
  fillForm(config) {
    const f = this.form.elements;
    const set = (name, value) => { if (value !== undefined && value !== null) f[name].value = String(value); };
    const board = config.map.board;
    if (board) {
      set('side', board.rows);
      set('max_steps_per_food', board.max_steps_per_food);
    }
    set('seed', config.seed);
    set('eval_every', config.eval_every);
    set('eval_games', config.eval_games);
    set('learning_rate', config.learning.learning_rate);
    set('discount', config.learning.discount);
    set('eps_start', config.learning.epsilon.start);
    set('eps_decay', config.learning.epsilon.decay);
    set('eps_min', config.learning.epsilon.min);
    set('dqn_lr', config.dqn.learning_rate);
    set('dqn_gamma', config.dqn.gamma);
    set('dqn_batch', config.dqn.batch_size);
    set('dqn_hidden', config.dqn.hidden.join(','));
    set('dqn_features', config.dqn_features);
  }

  // The DQN "observes" menu: one option per choice Rust accepts (`features`: [{name, label}],
  // the default first); the choice is kept when the list is the same.
  setFeatureOptions(features) {
    const select = this.form.elements.dqn_features;
    const have = [...select.options].map((o) => o.value);
    if (have.join('\n') === features.map((f) => f.name).join('\n')) return;
    const chosen = select.value;
    select.replaceChildren(...features.map(({ name, label }) => new Option(label, name)));
    if (features.some((f) => f.name === chosen)) select.value = chosen;
  }

  // Every command's reply carries the info too; a new lab id means a reset took effect (a
  // rejected setting keeps the old lab, its boards, curves and leaderboard).
  // What an experiment of several runs draws as a band (runs/panel.js): the Rust lab's records
  // are its curve learner's (the tabular Q-learner, this chart's), and the chart is its final
  // length per training game.
  runCurves() {
    return { lab: 'snake-game', x: 'episode', charts: [{ chart: this.lengthChart, metric: 'length' }] };
  }

  // The tabular learner's games a frame of any run brings, with the Rust lab's record fields.
  records(frame, info) {
    const games = frame.learners?.[this.qLearner(info)]?.history;
    if (!games) return [];
    return readRecords(games, info.layout.history).map(({ episode, length, steps, reward, epsilon }) => ({ episode, length, steps, total_reward: reward, epsilon }));
  }

  onInfo(info) {
    const fresh = info.id !== this.info?.id;
    this.info = info;
    if (!fresh) {
      this.race.sync(info);
      return;
    }
    if (info.restoreError) this.lab.error(`The lab saved in this browser could not be continued, so a new one starts: ${info.restoreError}`);
    this.lastEval = null;
    this.leaderboardRun = null;
    this.lbConfig = null; // a new lab has no table yet
    this.lbTable.replaceChildren();
    this.lbProgress.value = 0;
    this.lbStatus.textContent = '';
    this.lbCopy.hidden = true;
    this.lbButton.disabled = false;
    this.setAgentBoxes(info.agents);
    // A student's agent races alone: the boxes keep the lab's racers for when it goes.
    this.setAgents(info.agent ? (this.agentOrder ?? info.defaults.racers) : info.racers);
    this.setFeatureOptions(info.dqnFeatures);
    this.play.setActions(info.actionLabels);
    this.fillForm(info.config);
    const board = info.config.map.board;
    if (board) this.lbSide.value = String(board.rows);
    this.race.build(info);
    this.buildCharts();
    if (this.raceAutoplay !== false && !this.raceStarted) {
      this.raceStarted = true;
      this.race.play();
    }
  }

  buildCharts() {
    this.chartsEl.replaceChildren();
    this.charts = {};
    for (const learner of this.info.learners) {
      const box = el('div', {});
      this.chartsEl.append(box);
      this.charts[learner] = new LiveChart(box, {
        title: `${learnerTitle(this.info, learner)}: final length per training game`,
        series: ['training (ε-greedy)', 'greedy evaluation mean'],
        width: 560,
        height: 200,
        sparse: [1],
      });
    }
    this.stats = el('div', { class: 'stats' });
    this.chartsEl.append(this.stats);
    // For the end-to-end test and the status line.
    this.lengthChart = this.charts[this.qLearner()];
  }

  onFrame(frame) {
    this.frame = frame;
    this.savedRun.update(frame.saved);
    if (!this.info) return;
    for (const [learner, data] of Object.entries(frame.learners)) {
      const chart = this.charts[learner];
      if (!chart) continue;
      const { history, evaluation } = this.info.layout;
      const rows = readRecords(data.history, history).map((r) => [r.episode, r.length, null]);
      const evals = data.evals;
      // An evaluation runs after its episode: put it right after that episode's row.
      for (const ev of readRecords(evals, evaluation)) rows.push([ev.episode - 0.5, null, ev.length_mean]);
      rows.sort((a, b) => a[0] - b[0]);
      chart.append(rows);
      if (evals.length) this.lastEval = { ...this.lastEval, [learner]: lastRecord(evals, evaluation) };
    }
    this.race.draw(frame, this.info);
    this.drawQ();
    this.updateStats();
    // After the status line, so the live region says the explanation rather than the count.
    this.explain.show(frame.learners['tabular-q']?.explain);
    this.dqnExplain.setLabels(this.info.actionLabels);
    this.dqnExplain.show(frame.learners.dqn?.explain);
    this.race.say();
  }

  onRunning(running) {
    this.explain.setRunning(running);
    this.dqnExplain.setRunning(running);
  }

  // The explanation turned on or off: the panels, the outlined cell and the boards' searches.
  explainChanged() {
    this.dqnExplain?.render();
    if (this.frame && this.info) this.drawQ();
    this.race?.redraw();
  }

  // A race board's canvas in words: what its planner searched, while that is drawn.
  describe(canvas) {
    return this.race.describe(canvas);
  }

  // The boards again, in the palette of a new colour scheme (the element's redrawInTheme).
  redraw() {
    this.race.redraw();
  }

  // The learner whose Q-values the table shows: the tabular one, or the student's agent.
  qLearner(info = this.info) {
    return info.agent ? agentName(info.agent) : 'tabular-q';
  }

  drawQ() {
    const q = this.frame.learners[this.qLearner()]?.q;
    const layout = this.info.layout.q_view;
    if (!q || q.length < layout.length) {
      const hint = this.info.agent ? 'Your agent has no values() export of 2048 × 3 Q-values to show.' : 'The tabular agent is not racing: add it in Settings to see its Q-values.';
      this.qEl.replaceChildren(el('p', { class: 'hint' }, hint));
      return;
    }
    const { state, q_straight: straight, q_left: left, q_right: right, greedy } = readRecord(q, 0, layout);
    const values = [straight, left, right];
    const bit = (i) => (state >> i) & 1;
    const danger = ['straight', 'left', 'right'].filter((_, i) => bit(i));
    const heading = [0, 1, 2, 3].find((h) => bit(3 + h));
    const food = ['left', 'right', 'up', 'down'].filter((_, i) => bit(7 + i));
    const labels = this.info.actionLabels;
    const scale = Math.max(...values.map(Math.abs), 1e-9);
    const explained = this.explain.cell;
    const table = el('table', { class: 'qtable snake-q' },
      el('thead', {}, el('tr', {}, ...labels.map((l) => el('th', {}, l)))),
      el('tbody', {}, el('tr', {}, ...values.map((v, a) => {
        const td = el('td', {}, `${signed(v)}${a === greedy ? ' ★' : ''}`);
        td.style.background = heat(v, scale);
        if (a === greedy) td.className = 'best';
        if (!this.info.agent && explained?.state === state && explained.action === a) td.classList.add('explained');
        return td;
      }))));
    const bits = state.toString(2).padStart(11, '0');
    this.qEl.replaceChildren(table,
      el('div', { class: 'stats' },
        `state ${bits} (bits 10…0)\n`
        + `danger: ${danger.length ? danger.join(', ') : 'none'} · heading ${HEADING_ARROWS[heading] ?? '?'} · food: ${food.length ? food.join(' and ') : '—'}`));
  }

  updateStats() {
    const lines = [];
    for (const [learner, data] of Object.entries(this.frame.learners)) {
      const ev = this.lastEval?.[learner];
      lines.push(`${learnerTitle(this.info, learner)}: ${data.episodes.toLocaleString()} training games, ε ${fmt(data.epsilon, 3)}`
        + (ev ? ` · last greedy evaluation after ${ev.steps_trained.toLocaleString()} steps: length ${fmt(ev.length_mean)} ± ${fmt(ev.length_std)} (min ${ev.length_min}, max ${ev.length_max})` : ''));
    }
    if (this.stats) this.stats.textContent = lines.join('\n');
    const t = this.frame.learners[this.qLearner()];
    const who = this.info.agent ? `your agent ${this.qLearner()}` : 'tabular Q';
    this.lab.status(t ? `${who}: ${t.episodes.toLocaleString()} games` : '');
  }

  async runLeaderboard() {
    const games = Number(this.gamesInput.value);
    const run = {};
    this.leaderboardRun = run;
    this.lbButton.disabled = true;
    this.lbCopy.hidden = true;
    this.lbProgress.max = games;
    this.lbProgress.value = 0;
    const t0 = performance.now();
    const side = Number(this.lbSide.value);
    try {
      const config = this.leaderboardConfig();
      let view = await this.lab.command('leaderboardStart', { config });
      this.lbConfig = JSON.stringify(config);
      // A game played by hand on these settings enters the new table too.
      if (this.player?.config === this.lbConfig) view = await this.lab.command('leaderboardPlayer', { moves: this.player.moves });
      this.lbStatus.textContent = `${side}×${side}, ${games} games each: starting…`;
      while (!view.done && this.leaderboardRun === run) {
        view = await this.lab.command('leaderboardPlay', { sliceMs: 40 }, { keepError: true });
        this.lbProgress.value = view.games_played;
        this.lbStatus.textContent = `${view.games_played} / ${games} games per agent`;
        this.drawLeaderboard(view);
      }
      if (this.leaderboardRun !== run) return;
      this.lbMarkdown = view.markdown;
      this.lbCopy.hidden = !view.markdown;
      this.lbStatus.textContent = `done: ${games} games per agent on ${side}×${side} boards (seeds 0…${games - 1}) in ${((performance.now() - t0) / 1000).toFixed(1)} s`;
      this.lbTable.classList.add('done');
    } catch {
      this.lbStatus.textContent = 'failed (see the message above)';
    } finally {
      if (this.leaderboardRun === run) {
        this.lbButton.disabled = false;
        this.leaderboardRun = null;
      }
    }
  }

  // What the leaderboard plays: the games and board side of its controls, seeds from 0.
  leaderboardConfig() {
    const side = Number(this.lbSide.value);
    const { map } = this.config();
    return { games: Number(this.gamesInput.value), seed: 0, map: { board: { ...map.board, rows: side, cols: side } } };
  }

  // A game played by hand (play.js) on the leaderboard `config`: Rust replays its `moves` on the
  // leaderboard's first game and ranks it as "you"; with no table on those settings yet, one is
  // run (the row is entered as it starts).
  async enterPlayer(config, moves) {
    this.player = { config: JSON.stringify(config), moves };
    if (this.lbConfig !== this.player.config) return this.runLeaderboard();
    const view = await this.lab.command('leaderboardPlayer', { moves }).catch(() => null);
    if (view) this.drawLeaderboard(view);
  }

  drawLeaderboard(view) {
    const rows = view.standings ?? [];
    const header = ['#', 'agent', 'avg final length', 'min–max', 'avg steps', 'won', 'wall', 'body', 'starved', 'note'];
    const best = Math.max(...rows.map((r) => r.length.mean));
    this.lbTable.replaceChildren(
      el('thead', {}, el('tr', {}, ...header.map((h) => el('th', {}, h)))),
      el('tbody', {}, ...rows.map((r, i) => el('tr', { class: r.length.mean === best ? 'top' : '' },
        el('td', {}, String(i + 1)),
        el('td', { class: 'name' }, r.name),
        el('td', {}, `${fmt(r.length.mean, 2)} ± ${fmt(r.length.std, 2)}`),
        el('td', {}, `${r.length.min}–${r.length.max}`),
        el('td', {}, `${fmt(r.steps.mean, 0)} ± ${fmt(r.steps.std, 0)}`),
        el('td', {}, String(r.won)),
        el('td', {}, String(r.died_wall + r.died_obstacle)),
        el('td', {}, String(r.died_body)),
        el('td', {}, String(r.starved + (r.time_up ?? 0))),
        el('td', { class: 'note' }, r.note ?? '')))));
  }

  async exportJson() {
    download('snake-q-table.json', await this.lab.command('exportJson', { learner: 'tabular-q' }), 'application/json');
  }

  /** Downloads a learner's policy as C or ONNX; the lab shows the error when DQN does not race. */
  async exportPolicy(command, learner, name) {
    const data = await this.lab.command(command, { learner }).catch(() => null);
    if (data !== null) download(name, data, name.endsWith('.onnx') ? 'application/octet-stream' : 'text/x-c');
  }

  async importFile(file) {
    await this.lab.command('importJson', { json: await file.text(), learner: 'tabular-q' }).catch(() => {});
  }
}
