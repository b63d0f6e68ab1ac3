// Page side of the light-seeking passive snake (after the light-seeking snake-robot paper): the top
// view (links, both wires with their tension, the light, pegs), the sensor and state, the 35×3
// Q-table, the learning curve, the state-transition graphs of the empty and the peg arena side by
// side (the paper's Figs. 11–12) with their total variation distance, the reward switch, the
// one-click transfer to the peg arena, settings and export/import. It only draws what the worker
// sends.
//
// Pace: the speed menu counts simulated time against wall time ("real time" = one simulated
// second per second; the `speed` attribute is that factor, or `max`). "As fast as it goes" runs
// whole 2.5 s decisions without recording poses, so the top view then jumps from decision to
// decision. Step moves on by one decision (2.5 s). At finite speeds the simulation runs up to
// one decision ahead of the shown moment, so the Q-table and graphs lead the picture by ≤ 2.5 s.
import { LiveChart } from '../../chart.js';
import { STEP_SECONDS } from './settings.js';
import { SavedRun, storeKey } from '../saved-run.js';
import { agentName, agentUrl } from '../student.js';
import { AGENT_ATTRIBUTE } from '../../attributes.js';
import { download, el, heat, onFileDrop } from '../ui.js';
import { ArenaView } from './arena.js';
import { readPose, StateSpace } from './scene.js';
import { deg, signed } from './canvas.js';
import { StateGraphs } from './state-graph.js';
import { robotPanel } from '../robot-link/panel.js';
import { EXPLAIN_ATTRIBUTE, ExplainPanel } from '../explain.js';

const REAL_TIME = 1 / STEP_SECONDS; // clock steps per second
const REWARDS = { circle: 'circle-the-light', approach: 'approach-the-light' };

// The embed attributes that set a form field: attribute → field.
const FORM_ATTRIBUTES = { seed: 'seed', alpha: 'learning_rate', gamma: 'discount', epsilon: 'epsilon', 'trial-seconds': 'trial_seconds', arena: 'arena' };

export class View {
  static attributes = [...Object.keys(FORM_ATTRIBUTES), 'reward', AGENT_ATTRIBUTE, EXPLAIN_ATTRIBUTE];
  static title = 'Light-seeking passive snake — six links, two wires, Q-learning, after the paper on a light-seeking snake robot with abstracted state-action spaces';

  static clock = {
    speeds: [
      ['slow motion (¼×)', REAL_TIME / 4], ['real time', REAL_TIME], ['3× real time', 3 * REAL_TIME],
      ['10× real time', 10 * REAL_TIME], ['30× real time', 30 * REAL_TIME], ['100× real time', 100 * REAL_TIME],
      ['as fast as it goes', Infinity],
    ],
    speedScale: REAL_TIME,
    defaultSpeed: 10,
    stepSize: Math.round(2.5 * REAL_TIME),
    rate: (stepsPerSecond) => `${(stepsPerSecond / REAL_TIME).toFixed(stepsPerSecond < 10 * REAL_TIME ? 1 : 0)}× real time`,
  };

  constructor(root, lab) {
    this.lab = lab;
    this.info = null;
    this.frame = null;
    this.graphs = null;
    this.trials = 0;
    this.lastTrial = null;

    // The fields are filled from the lab's effective config (onInfo).
    const field = (label, name, extra = {}) => el('label', {}, label, el('input', { name, size: '6', ...extra }));
    this.form = el('form', { class: 'settings', onsubmit: (e) => { e.preventDefault(); lab.reset(); } },
      el('fieldset', {}, el('legend', {}, 'Learning'),
        field('seed', 'seed', { type: 'number', min: '0' }),
        field('α (learning rate)', 'learning_rate'),
        field('γ (discount)', 'discount'),
        field('ε (exploration)', 'epsilon'),
        field('trial length, s', 'trial_seconds'),
        el('label', {}, 'trials run in ', el('select', { name: 'arena' },
          new Option('the empty arena (paper: learning)', 'empty'), new Option('the peg arena', 'pegs'))),
        el('div', { class: 'presets' }, 'presets: ',
          el('button', { type: 'button', onclick: () => this.preset() }, 'paper (α 0.2, γ 0.5, ε 0.1, 50 s trials)'))),
      el('button', { type: 'submit', class: 'primary' }, 'Apply (restarts learning)'));

    this.rewardInputs = Object.entries({ circle: 'circle the light (paper)', approach: 'approach the light' }).map(([key, label]) => {
      const input = el('input', { type: 'radio', name: 'reward', value: REWARDS[key] });
      input.addEventListener('change', () => this.switchReward(input.value));
      return el('label', {}, input, ` ${label}`);
    });
    this.rewardInputs[0].firstChild.checked = true;

    this.canvas = el('canvas', { class: 'arena', 'aria-label': 'top view of the snake, the light and the pegs' });
    this.arena = new ArenaView(this.canvas);
    this.stats = el('div', { class: 'stats' });
    this.savedRun = new SavedRun(lab);
    this.applyButton = el('button', { type: 'button', class: 'primary', onclick: () => this.applyInPegs() }, 'Apply in the peg arena');
    this.learnButton = el('button', { type: 'button', onclick: () => this.learnHere() }, 'Back to learning (empty arena)');
    this.tableEl = el('table', { class: 'qtable compact' });
    this.fileInput = el('input', { type: 'file', accept: '.json,application/json', hidden: '' });
    this.fileInput.onchange = () => this.fileInput.files[0] && this.importFile(this.fileInput.files[0]);
    this.graphCanvases = ['empty', 'pegs'].map(() => el('canvas', { class: 'graph', 'data-label': 'state-transition graph' }));
    const graphCaptions = this.graphCanvases.map(() => el('figcaption'));
    const distanceEl = el('p', { class: 'distance' });
    this.stateGraphs = new StateGraphs(this.graphCanvases, graphCaptions, distanceEl);
    const charts = el('div', { class: 'charts' });
    this.robot = robotPanel(this, 'light-snake');
    // The newest decision's update with its numbers, while paused: its table cell outlined and
    // its transition drawn in the state graph.
    this.explain = new ExplainPanel({
      labels: { state: (s) => this.states?.name(s) ?? String(s), action: (a) => this.info?.actionLabels[a] ?? String(a) },
      announce: (text) => lab.announce?.(text),
      onChange: () => {
        if (!this.frame || !this.info) return;
        this.tableKey = null;
        this.updateTable();
        if (this.graphs) this.stateGraphs.draw(this);
      },
    });

    root.append(
      el('div', { class: 'columns' },
        el('div', { class: 'col arena-col' }, this.canvas, this.stats, this.savedRun.element,
          el('div', { class: 'row reward-switch' }, 'reward: ', ...this.rewardInputs),
          el('div', { class: 'row' }, this.applyButton, this.learnButton),
          el('div', { class: 'row' },
            el('button', { type: 'button', onclick: () => this.exportJson() }, 'Export JSON'),
            el('button', { type: 'button', onclick: () => this.exportC() }, 'Export C header (Arduino)'),
            el('button', { type: 'button', onclick: () => this.fileInput.click() }, 'Import JSON…'),
            this.fileInput)),
        el('div', { class: 'col charts-col' }, charts),
        el('div', { class: 'col table-col' },
          el('h3', {}, 'Q-table ', el('small', {}, '★ greedy · red high, blue low')),
          el('p', { class: 'legend' }, el('span', { class: 'swatch reward' }), 'rewarded state ',
            el('span', { class: 'swatch penalty' }), 'penalty, trial ends'),
          this.explain.element, this.tableEl)),
      el('h3', {}, 'State-transition graphs ',
        el('small', {}, 'nodes: visited states (area ∝ visits) · arrows: transitions, labelled with counts (paper Figs. 11–12)')),
      el('div', { class: 'graphs' },
        ...this.graphCanvases.map((c, i) => el('figure', {}, c, graphCaptions[i]))),
      distanceEl,
      el('p', { class: 'hint' }, 'Each graph counts every decision in its arena since the last "Clear graphs", learning included. '
        + 'For the paper\'s comparison of acquired behaviours: clear the graphs, tick "watch greedy policy" for a few trials, '
        + 'then press "Apply in the peg arena".'),
      el('div', { class: 'row' }, el('button', { type: 'button', onclick: () => lab.command('clearGraphs').catch(() => {}) }, 'Clear graphs')),
      this.robot.element,
      el('details', { class: 'settings-box' }, el('summary', {}, 'Settings'), this.form));
    this.rewardChart = new LiveChart(charts, {
      title: 'Reward per trial (learning curve)', xLabel: 'trial', width: 330, height: 200,
      series: ['learning', 'greedy, empty', 'greedy, pegs'],
    });
    this.lengthChart = new LiveChart(charts, { title: 'Trial length, simulated s', xLabel: 'trial', width: 330, height: 170, series: ['seconds'] });
    onFileDrop(root, (file) => this.importFile(file));
  }

  // The paper's settings: the lab's defaults.
  preset() {
    const f = this.form.elements;
    const d = this.info.defaults;
    f.learning_rate.value = String(d.learning.learning_rate);
    f.discount.value = String(d.learning.discount);
    f.epsilon.value = String(d.learning.epsilon.start);
    f.trial_seconds.value = String(d.trial_seconds);
  }

  // The form shows the effective config of each new lab, so a blank field never hides what runs.
  fillForm(config) {
    const key = JSON.stringify([config.seed, config.trial_seconds, config.env.arena, config.learning]);
    if (key === this.filled) return;
    this.filled = key;
    const f = this.form.elements;
    f.seed.value = String(config.seed);
    f.trial_seconds.value = String(config.trial_seconds);
    f.arena.value = config.env.arena;
    f.learning_rate.value = String(config.learning.learning_rate);
    f.discount.value = String(config.learning.discount);
    f.epsilon.value = String(config.learning.epsilon.start);
  }

  reward() {
    return this.rewardInputs.map((l) => l.firstChild).find((i) => i.checked).value;
  }

  setRewardInput(preset) {
    for (const label of this.rewardInputs) label.firstChild.checked = label.firstChild.value === preset;
  }

  // `opening`: the page's first build, which continues the lab saved in this browser, if any;
  // a later attribute change builds a new one.
  configFromAttributes(host, { opening = false } = {}) {
    // One saved lab per light snake of a page, kept in this browser; opening the page continues it.
    this.store = storeKey(host, 'light-snake');
    this.agent = agentUrl(host); // the student's own agent, if any
    const f = this.form.elements;
    for (const [attr, name] of Object.entries(FORM_ATTRIBUTES)) {
      if (host.hasAttribute(attr)) f[name].value = host.getAttribute(attr);
    }
    if (host.hasAttribute('reward')) {
      const wanted = host.getAttribute('reward');
      this.setRewardInput(REWARDS[wanted] ?? wanted);
      if (this.reward() !== (REWARDS[wanted] ?? wanted)) throw new Error(`unknown reward '${wanted}' (known: circle, approach)`);
    }
    if (opening || host.hasAttribute(EXPLAIN_ATTRIBUTE)) this.explain.enabled = host.hasAttribute(EXPLAIN_ATTRIBUTE);
    return { ...this.config(), restore: opening };
  }

  onRunning(running) {
    this.explain.setRunning(running);
  }

  // The form as a LightSnakeLabConfig: a blank field is left out (the lab's default), a
  // non-number is passed through so Rust names the bad field. ε stays constant, as the paper's.
  config() {
    const f = this.form.elements;
    const num = (name) => (f[name].value.trim() === '' ? undefined : Number(f[name].value));
    return {
      seed: num('seed'),
      trial_seconds: num('trial_seconds'),
      env: { reward: this.reward(), arena: f.arena.value },
      learning: {
        learning_rate: num('learning_rate'),
        discount: num('discount'),
        epsilon: { start: num('epsilon') },
      },
      store: this.store ?? null,
      agent: this.agent,
    };
  }

  // What an experiment of several runs draws as bands (runs/panel.js): the Rust lab, its record
  // number's name, and each learning chart with its field in the lab's records (every trial,
  // training and greedy, as the lab records them).
  runCurves() {
    return {
      lab: 'light-snake',
      x: 'trial',
      charts: [
        { chart: this.rewardChart, metric: 'total_reward' },
        { chart: this.lengthChart, metric: 'seconds' },
      ],
    };
  }

  // The trials a frame of any run brings, with the Rust lab's record fields.
  records(frame) {
    return frame.history.map(({ trial, decisions, total_reward, seconds, epsilon }) => ({ trial, decisions, total_reward, seconds, epsilon }));
  }

  beforeReset() {
    this.rewardChart.clear();
    this.lengthChart.clear();
    this.trials = 0;
    this.lastTrial = null;
  }

  onInfo(info) {
    if (!this.info && info.restoreError) this.lab.error(`The lab saved in this browser could not be continued, so a new one starts: ${info.restoreError}`);
    this.info = info;
    // The transfer to the peg arena freezes the lab's own table; a student's agent picks its
    // arena by the `arena` attribute instead.
    this.applyButton.parentElement.hidden = Boolean(info.agent);
    this.states ??= new StateSpace(info.layout);
    this.fillForm(info.config);
    if (!this.tableRows) this.buildTable();
  }

  buildTable() {
    const head = el('tr', {}, el('th', { title: "Table I: the light direction x's bin" }, 'light'), el('th', { title: 'Table II: the tail angle' }, 'tail'),
      ...this.info.actionLabels.map((l) => el('th', {}, l.replace(' deg', '°').replace('tail ', '').replace('-', '−'))));
    const body = el('tbody');
    this.tableRows = [];
    const { lightBins, tailDeg, tails, outOfView } = this.states;
    const actions = this.info.shape[1];
    for (let s = 0; s < outOfView; s++) {
      const light = Math.floor(s / tails);
      const tail = s % tails;
      const tr = body.insertRow();
      if (tail === 0) {
        const [lo, hi] = lightBins[light];
        const side = light < 3 ? 'right' : light === 3 ? 'ahead' : 'left';
        const th = el('th', { rowspan: String(tails), class: 'light', scope: 'rowgroup' },
          el('b', {}, String(light)), ` ${side}`, el('br'), el('small', {}, `x ${light === 0 ? '[' : '('}${lo}, ${hi}]`));
        tr.append(th);
      }
      tr.append(el('th', { class: 'label', scope: 'row' }, `${signed(tailDeg[tail])}°`));
      const cells = [];
      for (let a = 0; a < actions; a++) cells.push(tr.insertCell());
      if (tail === 0) tr.classList.add('group');
      this.tableRows.push({ tr, cells, lightCell: tail === 0 ? tr.cells[0] : null });
    }
    this.tableEl.replaceChildren(el('thead', {}, head), body);
    this.tableKey = null;
  }

  // Frames can come faster than the display (at full speed the next request goes out as soon
  // as a frame is handled): keep the newest and draw it at the next animation frame, so
  // handling a frame stays short and the worker is not kept waiting on the drawing.
  onFrame(frame) {
    this.frame = frame;
    this.savedRun.update(frame.saved);
    if (frame.history.length) this.addTrials(frame.history);
    if (frame.graphs) {
      this.graphs = frame.graphs;
      this.graphsChanged = true;
    }
    if (!this.info || this.drawPending) return;
    this.drawPending = true;
    requestAnimationFrame(() => {
      this.drawPending = false;
      this.draw();
    });
  }

  draw() {
    const frame = this.frame;
    this.setRewardInput(frame.reward);
    this.applyButton.disabled = frame.frozen;
    this.learnButton.disabled = !frame.frozen && frame.arena === 'empty';
    this.scene = readPose(frame.pose, this.info.layout);
    this.arena.draw({ frame, info: this.info, states: this.states, scene: this.scene, trials: this.trials });
    this.updateTable();
    this.updateStats();
    // After the status line, so the live region says the explanation rather than the count.
    this.explain.show(frame.explain);
    if (this.graphsChanged) {
      this.graphsChanged = false;
      this.stateGraphs.draw(this);
    }
  }

  // The arena's text alternative: the stats' first lines (trial, time, what the snake does).
  describe(canvas) {
    return canvas === this.canvas ? this.stats.textContent.split('\n').slice(0, 2).join('; ') : '';
  }

  addTrials(records) {
    const rewards = [];
    const lengths = [];
    for (const r of records) {
      const series = r.mode === 'train' ? 0 : r.arena === 'empty' ? 1 : 2;
      const row = [r.trial, null, null, null];
      row[1 + series] = r.total_reward;
      rewards.push(row);
      lengths.push([r.trial, r.seconds]);
    }
    this.rewardChart.append(rewards);
    this.lengthChart.append(lengths);
    this.trials = records[records.length - 1].trial;
    this.lastTrial = records[records.length - 1];
  }

  // --- Q-table --------------------------------------------------------------------------------

  updateTable() {
    const q = this.frame.qTable;
    const current = this.states.stateOf(this.frame.pose);
    const preset = this.frame.reward;
    const actions = this.info.shape[1];
    const kind = (s) => this.states.kind(preset, s);
    const explained = this.explain.cell;
    const key = `${preset}|${current}|${explained?.state},${explained?.action}|${q.join(',')}`;
    if (key === this.tableKey) return;
    this.tableKey = key;
    let scale = 0;
    for (const v of q) scale = Math.max(scale, Math.abs(v));
    this.tableRows.forEach(({ tr, cells, lightCell }, s) => {
      tr.classList.toggle('current', s === current);
      tr.classList.toggle('reward', kind(s) === 'reward');
      tr.classList.toggle('penalty', kind(s) === 'penalty');
      if (lightCell) lightCell.classList.toggle('penalty', kind(s) === 'penalty');
      const values = Array.from({ length: actions }, (_, a) => q[s * actions + a]);
      const best = Math.max(...values);
      const tied = values.every((v) => v === best);
      values.forEach((v, a) => {
        const td = cells[a];
        const isBest = !tied && v === best;
        td.textContent = `${v.toFixed(1)}${isBest ? ' ★' : ''}`;
        td.style.background = heat(v, scale);
        td.classList.toggle('best', isBest);
        td.classList.toggle('explained', explained?.state === s && explained?.action === a);
      });
    });
  }


  // --- text, buttons, files -------------------------------------------------------------------

  updateStats() {
    const {
      time, sensor_x: x, state, tail_angle: psi, tail_target: target,
      tension_left: tl, tension_right: tr, wire_setting: setting, joint_sum: sum,
    } = this.scene.header;
    const f = this.frame;
    const where = `in the ${f.arena === 'pegs' ? 'peg' : 'empty'} arena`;
    const doing = this.info.agent ? `your agent: ${agentName(this.info.agent)}, ${f.mode === 'greedy' ? 'greedy' : 'training'}, ${where}`
      : f.frozen ? 'applying the learned table among pegs (greedy, learns nothing)'
        : f.mode === 'greedy' ? `watching the greedy policy ${where} (learns nothing)`
          : `learning (ε ${this.info.config.learning.epsilon.start}) ${where}`;
    const last = this.lastTrial;
    this.stats.textContent = [
      `trial ${this.trials + 1}, ${time.toFixed(1)} s — ${doing}`,
      `sensor x = ${Number.isNaN(x) ? '— (light out of view)' : x.toFixed(2)} · ${this.states.name(state)}`,
      `tail ψ ${signed(deg(psi), 1)}° (target ${signed(deg(target), 0)}°) · wires left ${tl.toFixed(2)} N, right ${tr.toFixed(2)} N`,
      `joint-angle sum ${signed(deg(sum), 1)}° (the wires hold ${signed(deg(setting), 1)}°)`,
      last ? `last trial ${last.trial} (${last.mode}, ${last.arena}): reward ${last.total_reward}, ${last.seconds.toFixed(1)} s, ended by ${last.end}` : '',
    ].filter(Boolean).join('\n');
    this.lab.status(`${this.trials} trials`);
  }

  async switchReward(preset) {
    await this.lab.command('setReward', { preset }).catch(() => {});
  }

  async applyInPegs() {
    await this.lab.command('applyInPegs');
    this.lab.play();
  }

  async learnHere() {
    await this.lab.command('learnHere').catch(() => {});
  }

  async exportJson() {
    download('light-snake-q-table.json', await this.lab.command('exportJson'), 'application/json');
  }

  async exportC() {
    download('light_snake.h', await this.lab.command('exportC'), 'text/x-c');
  }

  async importFile(file) {
    await this.lab.command('importJson', { json: await file.text() }).catch(() => {});
  }
}
