// Page side of the maze task: the maze canvas (with editor), the paper's two plots, the Q-table
// heatmap, the settings form and export/import. It only draws what the worker sends.
import { LiveChart } from '../../chart.js';
import { readRecord, readRecords } from '../layout.js';
import { SavedRun, storeKey } from '../saved-run.js';
import { agentUrl } from '../student.js';
import { AGENT_ATTRIBUTE } from '../../attributes.js';
import { download, el, heat, onFileDrop } from '../ui.js';
import { canvasTheme } from '../../theme.js';
import { robotPanel } from '../robot-link/panel.js';
import { mazePlay } from '../play.js';
import { EXPLAIN_ATTRIBUTE, ExplainPanel } from '../explain.js';

const HEADING_ARROWS = ['↑', '→', '↓', '←'];
const HEADING_NAMES = ['up', 'right', 'down', 'left'];
// The editor cursor's moves by arrow key: [row, col] steps.
const CURSOR_KEYS = { ArrowUp: [-1, 0], ArrowDown: [1, 0], ArrowLeft: [0, -1], ArrowRight: [0, 1] };

// The embed attributes that set a form field: attribute → field.
const FORM_ATTRIBUTES = {
  seed: 'seed', encoding: 'encoding', moves: 'moves', maze: 'maze', rows: 'rows', cols: 'cols', 'max-steps': 'max_steps',
  alpha: 'learning_rate', gamma: 'discount', epsilon: 'eps_start', 'epsilon-decay': 'eps_decay', 'maze-seed': 'maze_seed',
};

export class View {
  // `max_steps`: the deprecated spelling of `max-steps`, known so that it warns only as deprecated.
  static attributes = [...Object.keys(FORM_ATTRIBUTES), 'max_steps', 'preset', AGENT_ATTRIBUTE, EXPLAIN_ATTRIBUTE];
  static title = 'Maze robot — three distance sensors, tabular Q-learning, from the maze-robot project report (Giri, Manandhar, Pokhrel, Nepal)';

  constructor(root, lab) {
    this.lab = lab;
    this.info = null;
    this.frame = null;
    // Fields without a value are filled from the lab's effective config (onInfo); the maze
    // generator's have the page's suggestions, the generator having no defaults.
    const field = (label, name, value, extra = {}) =>
      el('label', {}, label, el('input', { name, ...(value === undefined ? {} : { value: String(value) }), size: '6', ...extra }));
    this.form = el('form', { class: 'settings', onsubmit: (e) => { e.preventDefault(); lab.reset(); } },
      el('fieldset', {}, el('legend', {}, 'Learning'),
        field('seed', 'seed', undefined, { type: 'number', min: '0' }),
        field('α (learning rate)', 'learning_rate'),
        field('γ (discount)', 'discount'),
        field('ε start', 'eps_start'),
        field('ε decay / episode', 'eps_decay'),
        field('ε min', 'eps_min'),
        field('max steps / episode', 'max_steps', undefined, { type: 'number', min: '1' }),
        el('div', { class: 'presets' }, 'presets: ',
          el('button', { type: 'button', onclick: () => this.preset() }, 'paper (ε 0.1)'),
          el('button', { type: 'button', onclick: () => this.preset(1.0) }, 'paper, explore first (ε 1.0)'))),
      el('fieldset', {}, el('legend', {}, 'Robot and maze'),
        el('label', {}, 'state ', el('select', { name: 'encoding' },
          new Option('3 sensors (paper, 8 states)', 'sensors'), new Option('position + heading', 'position'))),
        el('label', {}, 'moves ', el('select', { name: 'moves' },
          new Option('turn left / right / forward (paper)', 'relative'), new Option('up / right / down / left', 'absolute'))),
        el('label', {}, 'maze ', el('select', { name: 'maze' },
          new Option('paper, repaired: (13,11) opened', 'paper-repaired'),
          new Option('paper, as printed (goal unreachable)', 'paper-printed'),
          new Option('random (seeded)', 'generated'))),
        field('rows', 'rows', 15, { type: 'number', min: '3', max: '64' }),
        field('cols', 'cols', 21, { type: 'number', min: '3', max: '64' }),
        field('maze seed', 'maze_seed', 1, { type: 'number', min: '0' }),
        field('loops', 'loops', 0.1)),
      el('button', { type: 'submit', class: 'primary' }, 'Apply (restarts learning)'));

    this.canvas = el('canvas', {
      class: 'maze', width: '360', height: '450', tabindex: '0', 'data-label': 'maze and robot',
      title: 'tick "edit maze", then tap a cell, or move the cursor with the arrow keys and press space, to toggle a wall',
    });
    this.canvas.addEventListener('pointerdown', (e) => this.onCanvasPointer(e));
    this.canvas.addEventListener('keydown', (e) => this.onCanvasKey(e));
    this.canvas.addEventListener('focus', () => this.frame && this.drawMaze());
    this.canvas.addEventListener('blur', () => this.frame && this.drawMaze());
    this.cursor = null;
    // The cursor's cell, said as it moves (a key press each, so never a stream of updates).
    this.cursorLive = el('span', { class: 'announce', role: 'status' });
    this.editToggle = el('input', { type: 'checkbox' });
    this.stats = el('div', { class: 'stats' });
    this.savedRun = new SavedRun(lab);
    this.deployStats = el('div', { class: 'stats deploy' });
    this.tableEl = el('table', { class: 'qtable' });
    this.fileInput = el('input', { type: 'file', accept: '.json,application/json', hidden: '' });
    this.fileInput.onchange = () => this.fileInput.files[0] && this.importFile(this.fileInput.files[0]);
    const charts = el('div', { class: 'charts' });
    this.robot = robotPanel(this, 'maze');
    // The newest update with its numbers, while paused (the table's cell it changed outlined).
    this.explain = new ExplainPanel({
      labels: { state: (s) => this.stateLabel(s), action: (a) => this.info?.actionLabels[a] ?? String(a) },
      announce: (text) => lab.announce?.(text),
      onChange: () => this.frame && this.info && this.updateTable(),
    });
    root.append(
      el('div', { class: 'columns' },
        el('div', { class: 'col' }, this.canvas, this.cursorLive,
          el('div', { class: 'row' }, el('label', {}, this.editToggle, ' edit maze (tap, or arrow keys and space, to toggle walls)'),
            el('button', { type: 'button', title: 'the greedy table drives a rapier2d robot with three ray-cast range sensors (30 cm)', onclick: () => this.deploy() }, 'Deploy on the physics robot')),
          this.stats, this.savedRun.element, this.deployStats),
        el('div', { class: 'col' }, charts,
          el('h3', {}, 'Q-table ', el('small', {}, '★ = greedy action; red high, blue low')), this.tableEl, this.explain.element,
          el('div', { class: 'row' },
            el('button', { type: 'button', onclick: () => this.exportJson() }, 'Export JSON'),
            el('button', { type: 'button', onclick: () => this.exportC() }, 'Export C header (Arduino)'),
            el('button', { type: 'button', onclick: () => this.fileInput.click() }, 'Import JSON…'),
            this.fileInput))),
      this.robot.element,
      (this.play = mazePlay(this)).element,
      el('details', { class: 'settings-box' }, el('summary', {}, 'Settings'), this.form));
    this.lengthChart = new LiveChart(charts, { title: 'Path length per episode (paper Fig. 5.2)', series: ['steps'] });
    this.rewardChart = new LiveChart(charts, { title: 'Cumulative reward per episode (paper Fig. 5.3)', series: ['reward'] });
    onFileDrop(root, (file) => this.importFile(file));
  }

  // The paper's learning settings (the lab's defaults; blank before the first lab, which means
  // the same), optionally with another ε start.
  preset(epsStart) {
    const f = this.form.elements;
    const d = this.info?.defaults.learning;
    const show = (v) => (v === undefined ? '' : String(v));
    f.learning_rate.value = show(d?.learning_rate);
    f.discount.value = show(d?.discount);
    f.eps_start.value = show(epsStart ?? d?.epsilon.start);
    f.eps_decay.value = show(d?.epsilon.decay);
    f.eps_min.value = show(d?.epsilon.min);
  }

  // The form shows the effective config of each new lab, so a blank field never hides what runs.
  fillForm(config) {
    const key = JSON.stringify([config.seed, config.max_steps, config.env, config.learning]);
    if (key === this.filled) return;
    this.filled = key;
    const f = this.form.elements;
    f.seed.value = String(config.seed);
    f.max_steps.value = String(config.max_steps);
    f.encoding.value = config.env.encoding;
    f.moves.value = config.env.moves;
    f.learning_rate.value = String(config.learning.learning_rate);
    f.discount.value = String(config.learning.discount);
    f.eps_start.value = String(config.learning.epsilon.start);
    f.eps_decay.value = String(config.learning.epsilon.decay);
    f.eps_min.value = String(config.learning.epsilon.min);
  }

  // `opening`: the page's first build, which continues the lab saved in this browser, if any;
  // a later attribute change builds a new one.
  configFromAttributes(host, { opening = false } = {}) {
    // One saved lab per maze of a page, kept in this browser; opening the page continues it.
    this.store = storeKey(host, 'maze');
    const f = this.form.elements;
    // `max_steps` was the one snake_case attribute; it still works, with a warning.
    if (host.hasAttribute('max_steps')) {
      console.warn('<snake-lab task="maze">: the `max_steps` attribute is deprecated; use `max-steps`.');
      if (!host.hasAttribute('max-steps')) f.max_steps.value = host.getAttribute('max_steps');
    }
    for (const [attr, name] of Object.entries(FORM_ATTRIBUTES)) {
      if (host.hasAttribute(attr)) f[name].value = host.getAttribute(attr);
    }
    if (host.getAttribute('preset') === 'paper-explore-first') this.preset(1.0);
    if (opening || host.hasAttribute(EXPLAIN_ATTRIBUTE)) this.explain.enabled = host.hasAttribute(EXPLAIN_ATTRIBUTE);
    this.agent = agentUrl(host); // the student's own agent, if any
    return { ...this.config(), restore: opening };
  }

  // The form as a MazeLabConfig: a blank field is left out (the lab's default), a non-number is
  // passed through so Rust names the bad field.
  config() {
    const f = this.form.elements;
    const num = (name) => (f[name].value.trim() === '' ? undefined : Number(f[name].value));
    const choice = f.maze.value;
    const maze = choice === 'generated'
      ? { generated: { rows: num('rows'), cols: num('cols'), loops: num('loops'), seed: num('maze_seed') } }
      : choice;
    return {
      seed: num('seed'),
      max_steps: num('max_steps'),
      maze,
      env: { encoding: f.encoding.value, moves: f.moves.value },
      learning: {
        learning_rate: num('learning_rate'),
        discount: num('discount'),
        epsilon: { start: num('eps_start'), decay: num('eps_decay'), min: num('eps_min') },
      },
      store: this.store ?? null,
      agent: this.agent,
    };
  }

  // A shared link carries the maze as it is now: after an edit, the lab's config holds it cell by
  // cell (a custom maze), which the form cannot show.
  sharedConfig(config) {
    return this.info ? { ...config, maze: this.info.config.maze } : config;
  }

  // What an experiment of several runs draws as bands (runs/panel.js): the Rust lab, its record
  // number's name, and each learning chart with its field in the lab's records.
  runCurves() {
    return {
      lab: 'maze',
      x: 'episode',
      charts: [
        { chart: this.lengthChart, metric: 'steps' },
        { chart: this.rewardChart, metric: 'total_reward' },
      ],
    };
  }

  // The episodes a frame of any run brings, named as the Rust lab's records are.
  records(frame, info) {
    return readRecords(frame.history, info.layout.history).map(({ reward, ...rest }) => ({ ...rest, total_reward: reward }));
  }

  beforeReset() {
    this.lengthChart.clear();
    this.rewardChart.clear();
  }

  onInfo(info) {
    if (!this.info && info.restoreError) this.lab.error(`The lab saved in this browser could not be continued, so a new one starts: ${info.restoreError}`);
    const resized = !this.info || info.maze.grid.length !== this.info.maze.grid.length || info.maze.grid[0].length !== this.info.maze.grid[0].length;
    this.info = info;
    this.fillForm(info.config);
    this.play.setActions(info.actionLabels);
    if (resized) this.sizeCanvas();
    this.buildTable();
  }

  sizeCanvas() {
    const rows = this.info.maze.grid.length;
    const cols = this.info.maze.grid[0].length;
    this.cell = Math.max(8, Math.floor(Math.min(360 / cols, 450 / rows)));
    this.canvas.width = cols * this.cell;
    this.canvas.height = rows * this.cell;
  }

  onFrame(frame) {
    this.frame = frame;
    this.savedRun.update(frame.saved);
    if (!this.info) return;
    this.pose = readRecord(frame.pose, 0, this.info.layout.pose);
    const episodes = readRecords(frame.history, this.info.layout.history);
    if (episodes.length) {
      this.lengthChart.append(episodes.map((e) => [e.episode, e.steps]));
      this.rewardChart.append(episodes.map((e) => [e.episode, e.reward]));
    }
    this.drawMaze();
    this.updateTable();
    this.updateStats();
    // After the status line, so the live region says the explanation rather than the episode.
    this.explain.show(frame.explain);
  }

  onRunning(running) {
    this.explain.setRunning(running);
  }

  // A state as the table's rows name it: the sensor bits (left, right, front), or cell and heading.
  stateLabel(state) {
    if (this.info.config.env.encoding === 'sensors') return state.toString(2).padStart(3, '0');
    const cols = this.info.maze.grid[0].length;
    const cell = Math.floor(state / 4);
    return `(${Math.floor(cell / cols)},${cell % cols}) ${HEADING_ARROWS[state % 4]}`;
  }

  stateLabels() {
    const [states] = this.info.shape;
    if (this.info.config.env.encoding === 'sensors') {
      return Array.from({ length: states }, (_, s) => ({ state: s, label: this.stateLabel(s) }));
    }
    // Position states: show the four headings of the robot's current cell.
    const [row, col] = this.pose ? [this.pose.row, this.pose.col] : this.info.maze.start;
    const cols = this.info.maze.grid[0].length;
    return HEADING_ARROWS.map((arrow, h) => ({ state: (row * cols + col) * 4 + h, label: `(${row},${col}) ${arrow}` }));
  }

  buildTable() {
    const labels = this.info.actionLabels;
    this.tableEl.replaceChildren(
      el('thead', {}, el('tr', {}, el('th', {}, this.info.config.env.encoding === 'sensors' ? 'state LRF' : 'cell, heading'),
        ...labels.map((l) => el('th', {}, l)))),
      el('tbody'));
    this.tableRows = [];
  }

  updateTable() {
    const q = this.frame.qTable;
    const actions = this.info.shape[1];
    const rows = this.stateLabels();
    const body = this.tableEl.tBodies[0];
    while (body.rows.length < rows.length) {
      const tr = body.insertRow();
      tr.insertCell().className = 'label';
      for (let a = 0; a < actions; a++) tr.insertCell();
    }
    let scale = 0;
    for (const v of q) scale = Math.max(scale, Math.abs(v));
    const current = this.currentState();
    const explained = this.explain.cell;
    rows.forEach(({ state, label }, i) => {
      const tr = body.rows[i];
      tr.classList.toggle('current', state === current);
      tr.cells[0].textContent = label;
      let best = 0;
      for (let a = 1; a < actions; a++) if (q[state * actions + a] > q[state * actions + best]) best = a;
      // An untrained row (all equal) has no greedy action to mark: the agent breaks ties at random.
      const row = q.subarray(state * actions, (state + 1) * actions);
      if (row.every((v) => v === row[0])) best = -1;
      for (let a = 0; a < actions; a++) {
        const v = q[state * actions + a];
        const td = tr.cells[a + 1];
        td.textContent = `${v.toFixed(2)}${a === best ? ' ★' : ''}`;
        td.style.background = heat(v, scale);
        td.classList.toggle('best', a === best);
        td.classList.toggle('explained', explained?.state === state && explained?.action === a);
      }
    });
  }

  currentState() {
    const { row, col, heading } = this.pose;
    if (this.info.config.env.encoding === 'position') return (row * this.info.maze.grid[0].length + col) * 4 + heading;
    const open = (r, c) => r >= 0 && c >= 0 && r < this.info.maze.grid.length && c < this.info.maze.grid[0].length && this.info.maze.grid[r][c] === 0;
    const delta = [[-1, 0], [0, 1], [1, 0], [0, -1]];
    const blocked = (h) => { const [dr, dc] = delta[(h + 4) % 4]; return open(row + dr, col + dc) ? 0 : 1; };
    return (blocked(heading - 1) << 2) | (blocked(heading + 1) << 1) | blocked(heading);
  }

  // The maze again, in the palette of a new colour scheme (the element's redrawInTheme).
  redraw() {
    if (this.frame) this.drawMaze();
  }

  drawMaze() {
    const ctx = this.canvas.getContext('2d');
    const { grid, start, goal } = this.info.maze;
    const s = this.cell;
    const cols = grid[0].length;
    ctx.fillStyle = canvasTheme(ctx.canvas).bg ?? '#fdfdfb';
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    grid.forEach((row, r) => row.forEach((wall, c) => {
      if (wall) { ctx.fillStyle = canvasTheme(ctx.canvas).wall ?? '#34383f'; ctx.fillRect(c * s, r * s, s, s); }
    }));
    if (this.info.config.env.encoding === 'position') this.drawValues(ctx, grid, s);
    // The running episode's trail, newest darkest.
    const trail = this.frame.trail;
    const n = trail.length;
    for (let i = Math.max(0, n - 400); i < n; i++) {
      const r = Math.floor(trail[i] / cols);
      const c = trail[i] % cols;
      ctx.fillStyle = `rgba(240, 173, 78, ${0.15 + 0.5 * (i / n)})`;
      ctx.fillRect(c * s + s * 0.3, r * s + s * 0.3, s * 0.4, s * 0.4);
    }
    ctx.fillStyle = 'rgba(58, 155, 92, 0.85)';
    ctx.fillRect(goal[1] * s + 1, goal[0] * s + 1, s - 2, s - 2);
    ctx.strokeStyle = '#2f6fdf';
    ctx.lineWidth = 2;
    ctx.strokeRect(start[1] * s + 2, start[0] * s + 2, s - 4, s - 4);
    if (this.playback) {
      this.drawPhysicsRobot(ctx, s);
      return;
    }
    const { row, col, heading } = this.pose;
    this.drawRobot(ctx, row, col, heading, s);
    this.drawCursor(ctx, s);
  }

  // The keyboard editor's cursor, while the canvas has the focus in edit mode.
  drawCursor(ctx, s) {
    if (!this.cursor || !this.editToggle.checked || this.canvas.getRootNode().activeElement !== this.canvas) return;
    const [row, col] = this.cursor;
    ctx.save();
    ctx.strokeStyle = '#e0902b';
    ctx.lineWidth = Math.max(2, s / 8);
    ctx.setLineDash([s / 4, s / 8]);
    ctx.strokeRect(col * s + 1, row * s + 1, s - 2, s - 2);
    ctx.restore();
  }

  // Plays a physics deployment back at 4× simulated time on the maze canvas.
  async deploy() {
    const run = await this.lab.command('deployPhysics', { maxActions: 300 }).catch(() => null);
    if (!run) return;
    this.playback = { run, start: performance.now() };
    const verdict = run.reached_goal ? `reached the goal in ${run.actions.length} actions` : `did not reach the goal in ${run.actions.length} actions`;
    this.deployStats.textContent = `physics robot (rapier2d, ray-cast sensors at 30 cm): ${verdict}, ${run.simulated_seconds.toFixed(1)} simulated s`;
    const tick = () => {
      if (!this.playback) return;
      this.drawMaze();
      if (this.playbackIndex() < run.trajectory.length - 1) requestAnimationFrame(tick);
      else setTimeout(() => { this.playback = null; this.frame && this.drawMaze(); }, 1500);
    };
    requestAnimationFrame(tick);
  }

  playbackIndex() {
    const samplesPerSecond = 20; // one sample every 5 physics steps of 1/100 s
    const elapsed = ((performance.now() - this.playback.start) / 1000) * 4;
    return Math.min(this.playback.run.trajectory.length - 1, Math.floor(elapsed * samplesPerSecond));
  }

  drawPhysicsRobot(ctx, s) {
    const traj = this.playback.run.trajectory;
    if (traj.length === 0) return;
    const cellMetres = 0.5;
    const toCanvas = ([x, y]) => [(x / cellMetres) * s, (-y / cellMetres) * s];
    const upto = this.playbackIndex();
    ctx.strokeStyle = 'rgba(160, 95, 208, 0.8)';
    ctx.lineWidth = 2;
    ctx.beginPath();
    traj.slice(0, upto + 1).forEach((p, i) => { const [cx, cy] = toCanvas(p); if (i) ctx.lineTo(cx, cy); else ctx.moveTo(cx, cy); });
    ctx.stroke();
    const [x, y, angle] = traj[upto];
    const [cx, cy] = toCanvas([x, y]);
    const r = (0.12 / cellMetres) * s;
    ctx.fillStyle = '#a05fd0';
    ctx.beginPath();
    ctx.arc(cx, cy, r, 0, 2 * Math.PI);
    ctx.fill();
    ctx.strokeStyle = '#fff';
    ctx.beginPath();
    ctx.moveTo(cx, cy);
    ctx.lineTo(cx + r * Math.cos(angle), cy - r * Math.sin(angle));
    ctx.stroke();
  }

  // With position states the table is a value map: shade each open cell by its best Q-value
  // over headings and actions, so the values can be seen spreading back from the goal.
  drawValues(ctx, grid, s) {
    const q = this.frame.qTable;
    const actions = this.info.shape[1];
    const cols = grid[0].length;
    const values = [];
    let lo = Infinity;
    let hi = -Infinity;
    grid.forEach((row, r) => row.forEach((wall, c) => {
      if (wall) return;
      let best = -Infinity;
      const base = (r * cols + c) * 4 * actions;
      for (let i = 0; i < 4 * actions; i++) best = Math.max(best, q[base + i]);
      values.push([r, c, best]);
      lo = Math.min(lo, best);
      hi = Math.max(hi, best);
    }));
    if (!(hi > lo)) return;
    for (const [r, c, v] of values) {
      ctx.fillStyle = `rgba(58, 155, 92, ${(0.6 * (v - lo)) / (hi - lo)})`;
      ctx.fillRect(c * s, r * s, s, s);
    }
  }

  drawRobot(ctx, row, col, heading, s) {
    const cx = (col + 0.5) * s;
    const cy = (row + 0.5) * s;
    const angle = (heading * Math.PI) / 2; // 0 = up
    const state = this.currentState();
    ctx.save();
    ctx.translate(cx, cy);
    ctx.rotate(angle);
    // Sensor rays: left, right, ahead; red when the sensor reads an obstacle.
    const rays = [[-1, 0, (state >> 2) & 1], [1, 0, (state >> 1) & 1], [0, -1, state & 1]];
    for (const [dx, dy, hit] of rays) {
      ctx.strokeStyle = hit ? '#d9534f' : 'rgba(58, 155, 92, 0.9)';
      ctx.lineWidth = Math.max(1, s / 12);
      ctx.beginPath();
      ctx.moveTo(0, 0);
      ctx.lineTo(dx * s * 0.75, dy * s * 0.75);
      ctx.stroke();
    }
    ctx.fillStyle = this.pose.watching ? '#a05fd0' : '#2f6fdf';
    ctx.beginPath();
    ctx.moveTo(0, -s * 0.42);
    ctx.lineTo(s * 0.32, s * 0.32);
    ctx.lineTo(-s * 0.32, s * 0.32);
    ctx.closePath();
    ctx.fill();
    ctx.restore();
  }

  updateStats() {
    const { steps, reward, epsilon: eps, watching, episodes } = this.pose;
    const sh = this.info.shortest;
    const greedy = this.frame.lastGreedy;
    this.stats.textContent = [
      `${watching ? 'watching greedy policy' : 'training'} — episode ${episodes + (watching ? 0 : 1)}, step ${steps}, reward ${reward.toFixed(0)}`,
      `ε ${eps.toFixed(4)} · shortest route: ${sh.cell_moves} cells, ${sh.actions} actions`,
      greedy ? `last greedy run: ${greedy.terminated ? `reached the goal in ${greedy.steps} steps` : `stopped after ${greedy.steps} steps without reaching the goal`}` : '',
    ].filter(Boolean).join('\n');
    this.lab.status(`episode ${episodes}`);
  }

  // What the maze canvas shows now, for its text alternative.
  describe() {
    if (!this.pose || !this.info) return '';
    const { row, col, heading, steps, episodes, watching } = this.pose;
    const [goalRow, goalCol] = this.info.maze.goal;
    return `${watching ? 'watching the greedy policy' : 'training'}, episode ${episodes + (watching ? 0 : 1)}, step ${steps}: `
      + `the robot is at row ${row}, column ${col}, facing ${HEADING_NAMES[heading]}; the goal is at row ${goalRow}, column ${goalCol}`;
  }

  // A tap, click or pen touch toggles the wall under it (pointer events cover all three).
  async onCanvasPointer(e) {
    if (!this.editToggle.checked || !this.info || !e.isPrimary || e.button !== 0) return;
    const rect = this.canvas.getBoundingClientRect();
    const col = Math.floor(((e.clientX - rect.left) / rect.width) * this.info.maze.grid[0].length);
    const row = Math.floor(((e.clientY - rect.top) / rect.height) * this.info.maze.grid.length);
    this.cursor = [row, col];
    await this.toggleWall(row, col);
  }

  // The keyboard editor: arrow keys move the cursor, space (or Enter) toggles its wall.
  onCanvasKey(e) {
    if (!this.editToggle.checked || !this.info) return;
    const rows = this.info.maze.grid.length;
    const cols = this.info.maze.grid[0].length;
    const move = CURSOR_KEYS[e.key];
    if (move) {
      e.preventDefault();
      const [row, col] = this.cursor ?? this.info.maze.start;
      this.cursor = [Math.min(rows - 1, Math.max(0, row + move[0])), Math.min(cols - 1, Math.max(0, col + move[1]))];
      this.sayCursor();
      if (this.frame) this.drawMaze();
    } else if (e.key === ' ' || e.key === 'Enter') {
      e.preventDefault();
      this.cursor ??= [...this.info.maze.start];
      this.toggleWall(...this.cursor).then(() => this.sayCursor());
    }
  }

  sayCursor() {
    const [row, col] = this.cursor;
    this.cursorLive.textContent = `cursor at row ${row}, column ${col}: ${this.info.maze.grid[row][col] ? 'wall' : 'open'}`;
  }

  async toggleWall(row, col) {
    await this.lab.command('toggleWall', { row, col }).catch(() => {});
  }

  async exportJson() {
    download('maze-q-table.json', await this.lab.command('exportJson'), 'application/json');
  }

  async exportC() {
    download('maze_q_table.h', await this.lab.command('exportC'), 'text/x-c');
  }

  async importFile(file) {
    await this.lab.command('importJson', { json: await file.text() }).catch(() => {});
  }
}
