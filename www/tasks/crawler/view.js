// Page side of the crawler (after Szklarski, Zawidzka and Zawidzki): the side view (modules in
// alternating colours as in the paper's Fig. 3, the floor with metre marks, a camera that follows
// the chain), training progress against a budget in steps, the learning curves (return and distance
// per episode), the paper's Fig. 4 for the current greedy policy from the start pose (reward,
// actions and joint angles over 100 steps, the path of module 6), preset and reward selectors, and
// save / load / resume of the policy (also by dropping a file on the lab). It only draws what the
// worker sends.
//
// Pace: one clock step is one action (0.5 s of simulated time), so 2 steps/s is real time. The
// worker sends the pose after each action; when a frame is exactly one step on from the last,
// the side view glides from the old pose to the new one over the interval between frames (so
// real time looks like motion, not jumps); bigger leaps are drawn at once.
import { LiveChart } from '../../chart.js';
import { STEP_SECONDS, TRACE_STEPS } from './settings.js';
import { SavedRun, storeKey } from '../saved-run.js';
import { agentUrl } from '../student.js';
import { AGENT_ATTRIBUTE } from '../../attributes.js';
import { download, el, onFileDrop } from '../ui.js';
import { canvasTheme, fillThemeBackground } from '../../theme.js';
import { EXPLAIN_ATTRIBUTE } from '../explain.js';
import { ContinuousExplainPanel } from '../explain-continuous.js';

const REAL_TIME = 1 / STEP_SECONDS;
const MODULE_COLORS = ['#e0902b', '#3b6fb6'];
const SCALE = 56; // px per metre in the side view
const FLOOR = 46; // px from the canvas bottom to the floor
// The Fig. 4 trace is refreshed after a finished training episode, at most this often (it runs
// 100 greedy steps in the worker, ~50 ms).
const TRACE_EVERY_MS = 1500;

const fmt = (n) => Math.round(n).toLocaleString('en-US');

// The learner menu's entry until the lab's info lists them all (Rust's `LEARNERS`, labelled by
// what each runs): the `preset` attribute's, or the first.
const FIRST_LEARNER = 'browser';

const duration = (seconds) => (!Number.isFinite(seconds) ? '–'
  : seconds < 90 ? `${Math.round(seconds)} s` : `${Math.floor(seconds / 60)} min ${Math.round(seconds % 60)} s`);

// The embed attributes that set a number input (`<name>Input`).
const NUMBER_ATTRIBUTES = ['budget', 'seed'];

export class View {
  static attributes = ['preset', 'reward', AGENT_ATTRIBUTE, EXPLAIN_ATTRIBUTE, ...NUMBER_ATTRIBUTES];
  static title = 'Modular crawler — six Arm-Z-like modules on a floor, SAC, after Szklarski, Zawidzka and Zawidzki';

  static clock = {
    speeds: [
      ['real time', REAL_TIME], ['5× real time', 5 * REAL_TIME], ['25× real time', 25 * REAL_TIME],
      ['100× real time', 100 * REAL_TIME], ['as fast as it goes', Infinity],
    ],
    defaultSpeed: Infinity,
    rate: (sps) => `${fmt(sps)} steps/s (${(sps * STEP_SECONDS).toFixed(sps * STEP_SECONDS < 10 ? 1 : 0)}× real time)`,
  };

  constructor(root, lab) {
    this.lab = lab;
    this.info = null;
    this.frame = null;
    this.episodes = 0;
    this.trace = null;
    // Fig. 4 of the untrained policy as soon as the lab (re)starts.
    this.needTrace = true;
    this.traceAt = 0;
    this.traceBusy = false;
    this.camera = null;
    this.glide = null;
    this.gliding = false;
    this.rate = { t: 0, steps: 0, value: 0 };

    const select = (name, options, onchange) => el('select', { name, onchange }, ...options.map(([label, value]) => new Option(label, value)));
    this.presetSelect = select('preset', [[FIRST_LEARNER, FIRST_LEARNER]], () => lab.reset());
    this.rewardSelect = select('reward', [['forward progress of the centre of mass', 'forward'], ['paper: summed distance of module centres', 'paper']], () => lab.reset());
    this.budgetInput = el('input', { name: 'budget', type: 'number', min: '0', step: '1000', value: '20000', size: '7', onchange: () => this.setBudget() });
    this.seedInput = el('input', { name: 'seed', type: 'number', min: '0', value: '0', size: '4', onchange: () => lab.reset() });
    this.fileInput = el('input', { type: 'file', accept: '.json,application/json', hidden: '' });
    this.fileInput.onchange = () => this.fileInput.files[0] && this.importFile(this.fileInput.files[0]);

    this.canvas = el('canvas', { class: 'side-view', width: '760', height: '250', 'data-label': 'side view of the crawler' });
    this.progressBar = el('progress', { class: 'budget', max: '1', value: '0' });
    this.progressText = el('span', { class: 'progress' });
    this.stats = el('div', { class: 'stats' });
    this.savedRun = new SavedRun(lab);
    this.pathCanvas = el('canvas', { class: 'path', width: '380', height: '170', 'data-label': 'path of the last module in the greedy run' });
    // The last step's decision as the learner sees it, beside the robot while paused.
    this.explain = new ContinuousExplainPanel({ announce: (text) => lab.announce?.(text), unit: 'rad/s' });
    const curves = el('div', { class: 'charts' });
    const fig4 = el('div', { class: 'charts' });
    root.append(
      el('div', { class: 'row crawler-settings' },
        el('label', {}, 'learner ', this.presetSelect),
        el('label', {}, 'reward ', this.rewardSelect),
        el('label', {}, 'budget ', this.budgetInput, ' steps'),
        el('label', {}, 'seed ', this.seedInput)),
      el('div', { class: 'crawler-stage' }, this.canvas, this.explain.element),
      el('div', { class: 'row' }, this.progressBar, this.progressText),
      this.stats,
      this.savedRun.element,
      el('div', { class: 'row' },
        el('button', { type: 'button', onclick: () => this.exportJson() }, 'Save policy (JSON)'),
        el('button', { type: 'button', onclick: () => this.fileInput.click() }, 'Load policy…'),
        this.fileInput,
        el('button', { type: 'button', onclick: () => this.exportPolicy('exportC', 'h', {}) }, 'Export C'),
        el('button', { type: 'button', onclick: () => this.exportPolicy('exportC', 'int8.h', { int8: true }) }, 'Export C (int8)'),
        el('button', { type: 'button', onclick: () => this.exportPolicy('exportOnnx', 'onnx') }, 'Export ONNX'),
        el('span', { class: 'hint' }, 'or drop a saved policy on the lab; training resumes from it')),
      el('div', { class: 'columns' },
        el('div', { class: 'col crawler-col' }, el('h3', {}, 'Learning curve'), curves),
        el('div', { class: 'col crawler-col' },
          el('h3', {}, 'Greedy policy from the start pose ', el('small', {}, '(paper Fig. 4, refreshed as it learns)')),
          fig4,
          el('div', { class: 'path-box' }, el('div', { class: 'u-title' }, 'Path of module 6 (side view: x along the floor, height)'), this.pathCanvas))));
    this.returnChart = new LiveChart(curves, { title: 'Return per training episode', series: ['return'] });
    this.distanceChart = new LiveChart(curves, { title: 'Distance travelled per episode (m)', series: ['distance'] });
    this.rewardChart = new LiveChart(fig4, { title: 'Reward per step', series: ['reward'], xLabel: 'step', maxPoints: 400 });
    const joints = [1, 2, 3, 4, 5];
    this.actionChart = new LiveChart(fig4, { title: 'Actions ω_i (rad/s)', series: joints.map((i) => `ω${i}`), xLabel: 'step', maxPoints: 400 });
    this.angleChart = new LiveChart(fig4, { title: 'Joint angles s_i (deg, 0 = straight)', series: joints.map((i) => `s${i}`), xLabel: 'step', maxPoints: 400 });
    onFileDrop(root, (file) => this.importFile(file));
  }

  // `opening`: the page's first build, which continues the lab saved in this browser, if any;
  // a later attribute change builds a new one.
  configFromAttributes(host, { opening = false } = {}) {
    // One saved lab per crawler of a page, kept in this browser; opening the page continues it.
    this.store = storeKey(host, 'crawler');
    const preset = host.getAttribute('preset');
    if (preset) this.chooseLearner(preset);
    const reward = host.getAttribute('reward');
    if (reward) this.rewardSelect.value = reward;
    for (const name of NUMBER_ATTRIBUTES) {
      if (host.hasAttribute(name)) this[`${name}Input`].value = host.getAttribute(name);
    }
    if (opening || host.hasAttribute(EXPLAIN_ATTRIBUTE)) this.explain.enabled = host.hasAttribute(EXPLAIN_ATTRIBUTE);
    this.agent = agentUrl(host); // the student's own agent, if any
    return { ...this.config(), restore: opening };
  }

  // Non-numbers are passed through, so Rust names the bad field.
  config() {
    const num = (input) => (input.value.trim() === '' ? NaN : Number(input.value));
    return { seed: num(this.seedInput), learner: this.presetSelect.value, crawler: { reward: this.rewardSelect.value }, budget: this.budget(), store: this.store ?? null, agent: this.agent };
  }

  budget() {
    const b = Number(this.budgetInput.value);
    if (!Number.isFinite(b) || b < 0) throw new Error(`budget must be a number of steps >= 0, got '${this.budgetInput.value}'`);
    return b;
  }

  async setBudget() {
    try {
      await this.lab.command('setBudget', { budget: this.budget() });
    } catch (err) {
      this.lab.error(err.message);
    }
  }

  // What an experiment of several runs draws as bands (runs/panel.js): the Rust lab, its record
  // number's name, and each learning chart with its field in the lab's records.
  runCurves() {
    return {
      lab: 'deep',
      x: 'episode',
      charts: [
        { chart: this.returnChart, metric: 'total_reward' },
        { chart: this.distanceChart, metric: 'distance' },
      ],
    };
  }

  // The episodes a frame of any run brings, named as the Rust lab's records are.
  records(frame) {
    return frame.history.map(({ reward, ...rest }) => ({ ...rest, total_reward: reward }));
  }

  beforeReset() {
    for (const chart of [this.returnChart, this.distanceChart, this.rewardChart, this.actionChart, this.angleChart]) chart.clear();
    this.episodes = 0;
    this.trace = null;
    this.needTrace = true;
    this.glide = null;
    this.camera = null;
    this.rate = { t: 0, steps: 0, value: 0 };
  }

  onInfo(info) {
    const first = !this.info;
    this.info = info;
    if (!first) return;
    // A student's own agent learns by itself: its info lists no learners, the menu stays.
    if (info.learners) {
      const chosen = this.presetSelect.value;
      this.presetSelect.replaceChildren(...info.learners.map(({ label, value }) => new Option(label, value)));
      this.chooseLearner(info.learner ?? chosen);
    }
    if (info.restored) this.showRestoredSettings(info);
    if (info.restoreError) this.lab.error(`The lab saved in this browser could not be continued, so a new one starts: ${info.restoreError}`);
  }

  // Selects the learner menu's entry `value`, adding it if the menu does not list it yet (an
  // attribute read before the info came: Rust names a value it does not know).
  chooseLearner(value) {
    if (![...this.presetSelect.options].some((o) => o.value === value)) this.presetSelect.add(new Option(value, value));
    this.presetSelect.value = value;
  }

  // A restored lab runs the settings it was saved with: the form shows them (its learner entry
  // is set from `info.learner` in `onInfo`).
  showRestoredSettings({ config, budget }) {
    this.rewardSelect.value = config.crawler.reward;
    this.seedInput.value = String(config.seed);
    this.budgetInput.value = String(budget);
  }

  onFrame(frame) {
    this.frame = frame;
    this.savedRun.update(frame.saved);
    const h = frame.history;
    if (h.length) {
      this.returnChart.append(h.map((e) => [e.episode, e.reward]));
      this.distanceChart.append(h.map((e) => [e.episode, e.distance]));
      this.episodes = h.at(-1).episode;
      if (performance.now() - this.traceAt > TRACE_EVERY_MS) this.refreshTrace();
    }
    if (this.needTrace && this.info) {
      this.needTrace = false;
      this.refreshTrace();
    }
    this.countRate(frame);
    this.startGlide(frame);
    this.updateStats();
    // After the status line, so the live region says the explanation rather than the episode.
    this.explain.show(frame.explain);
  }

  onRunning(running) { this.explain.setRunning(running); }

  // The side view's text alternative: the stats' first lines (episode, step, distance).
  describe(canvas) {
    return canvas === this.canvas ? this.stats.textContent.split('\n').slice(0, 2).join('; ') : '';
  }

  startGlide(frame) {
    const now = performance.now();
    const prev = this.glide;
    const oneStep = prev && frame.episodeSteps === prev.steps + 1 && prev.to.length === frame.pose.length;
    this.glide = {
      from: oneStep ? this.shownPose(now) : frame.pose,
      to: frame.pose,
      t0: now,
      ms: oneStep ? Math.min(600, Math.max(16, now - prev.t0)) : 0,
      steps: frame.episodeSteps,
    };
    if (!this.gliding) {
      this.gliding = true;
      const tick = () => {
        const t = performance.now();
        this.drawSideView(this.shownPose(t));
        if (t - this.glide.t0 < this.glide.ms) requestAnimationFrame(tick);
        else this.gliding = false;
      };
      tick();
    }
  }

  // The pose on screen at time `t`: linear in centres and angles between the last two frames.
  shownPose(t) {
    const { from, to, t0, ms } = this.glide;
    const u = ms > 0 ? Math.min(1, (t - t0) / ms) : 1;
    if (u >= 1) return to;
    return to.map((v, i) => {
      let d = v - from[i];
      // Angles (every third value) the short way round.
      if (i % 3 === 2) d -= 2 * Math.PI * Math.round(d / (2 * Math.PI));
      return from[i] + d * u;
    });
  }

  countRate(frame) {
    const now = performance.now();
    const r = this.rate;
    if (frame.mode !== 'train') {
      r.value = 0;
    } else if (r.t && now - r.t > 500) {
      const value = ((frame.totalSteps - r.steps) / (now - r.t)) * 1000;
      r.value = r.value ? 0.7 * r.value + 0.3 * value : value;
    }
    if (!r.t || now - r.t > 500) Object.assign(r, { t: now, steps: frame.totalSteps });
  }

  async refreshTrace() {
    if (this.traceBusy) return;
    this.traceBusy = true;
    this.traceAt = performance.now();
    try {
      this.trace = await this.lab.command('trace', { steps: TRACE_STEPS }, { keepError: true });
      this.drawTrace();
    } catch {
      // Shown by the lab already.
    } finally {
      this.traceBusy = false;
    }
  }

  drawTrace() {
    const t = this.trace;
    if (!t) return;
    const joints = t.steps ? t.actions.length / t.steps : 5;
    const rows = (values, scale = 1) => Array.from({ length: t.steps }, (_, k) => [k + 1, ...values.slice(k * joints, (k + 1) * joints).map((v) => v * scale)]);
    this.rewardChart.clear();
    this.rewardChart.append(t.rewards.map((r, k) => [k + 1, r]));
    this.actionChart.clear();
    this.actionChart.append(rows(t.actions));
    this.angleChart.clear();
    this.angleChart.append(rows(t.angles, 180 / Math.PI));
    this.drawPath();
  }

  drawPath() {
    const c = this.pathCanvas;
    const ctx = c.getContext('2d');
    const path = this.trace.path;
    ctx.clearRect(0, 0, c.width, c.height);
    fillThemeBackground(ctx);
    const xs = [];
    const ys = [];
    for (let i = 0; i < path.length; i += 2) { xs.push(path[i]); ys.push(path[i + 1]); }
    const pad = 34;
    const [x0, x1] = [Math.min(...xs, 0), Math.max(...xs, 0)];
    const [y0, y1] = [0, Math.max(...ys, 1)];
    const s = Math.min((c.width - 2 * pad) / Math.max(x1 - x0, 1e-3), (c.height - 2 * pad) / Math.max(y1 - y0, 1e-3));
    const px = (x) => pad + (x - x0) * s;
    const py = (y) => c.height - pad - (y - y0) * s;
    ctx.strokeStyle = canvasTheme(ctx.canvas).muted ?? '#888';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(pad, py(0));
    ctx.lineTo(c.width - pad / 2, py(0));
    ctx.stroke();
    ctx.fillStyle = canvasTheme(ctx.canvas).muted ?? '#555';
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillText(`${x0.toFixed(1)} m`, pad - 8, c.height - pad + 14);
    ctx.fillText(`${x1.toFixed(1)} m`, px(x1) - 22, c.height - pad + 14);
    ctx.fillText(`height ≤ ${y1.toFixed(2)} m`, pad, 14);
    ctx.strokeStyle = MODULE_COLORS[1];
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    xs.forEach((x, i) => (i ? ctx.lineTo(px(x), py(ys[i])) : ctx.moveTo(px(x), py(ys[i]))));
    ctx.stroke();
    ctx.fillStyle = '#3a9b5c';
    ctx.beginPath();
    ctx.arc(px(xs[0]), py(ys[0]), 3.5, 0, 2 * Math.PI);
    ctx.fill();
    ctx.fillStyle = '#d9534f';
    ctx.beginPath();
    ctx.arc(px(xs[xs.length - 1]), py(ys[ys.length - 1]), 3.5, 0, 2 * Math.PI);
    ctx.fill();
    ctx.fillStyle = canvasTheme(ctx.canvas).ink ?? '#333';
    ctx.fillText(`${this.trace.steps} steps: ${this.trace.distance.toFixed(2)} m, return ${this.trace.total_reward.toFixed(1)}  (● start, ● end)`, pad, c.height - 6);
  }

  drawSideView(pose) {
    const f = this.frame;
    const info = this.info;
    if (!f || !info) return;
    const c = this.canvas;
    const ctx = c.getContext('2d');
    const { width: W, height: H } = c;
    const { length, width } = info.config.crawler.module;
    // Module i's [x, y, angle], by the lab's layout of a pose.
    const { fields: at, length: stride } = info.layout.crawler_module;
    const module = (i) => [pose[stride * i + at.x], pose[stride * i + at.y], pose[stride * i + at.angle]];
    const n = pose.length / stride;
    let com = 0;
    for (let i = 0; i < n; i++) com += module(i)[0];
    com /= n;
    // Follow the chain smoothly; jump when it is off screen (a reset).
    const target = com;
    this.camera = this.camera == null || Math.abs(target - this.camera) * SCALE > W / 2 ? target : this.camera + 0.25 * (target - this.camera);
    const X = (x) => W / 2 + (x - this.camera) * SCALE;
    const Y = (y) => H - FLOOR - y * SCALE;
    ctx.clearRect(0, 0, W, H);
    fillThemeBackground(ctx);
    ctx.fillStyle = canvasTheme(ctx.canvas).grid ?? '#f4f1ea';
    ctx.fillRect(0, Y(0), W, FLOOR);
    ctx.strokeStyle = canvasTheme(ctx.canvas).muted ?? '#8a8272';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(0, Y(0));
    ctx.lineTo(W, Y(0));
    ctx.stroke();
    // Metre marks, labelled every 5 m, so motion shows while the camera follows.
    ctx.fillStyle = canvasTheme(ctx.canvas).muted ?? '#6b6559';
    ctx.font = '11px system-ui, sans-serif';
    ctx.lineWidth = 1;
    const first = Math.floor(this.camera - W / 2 / SCALE);
    for (let m = first; m <= first + W / SCALE + 1; m++) {
      const x = X(m);
      ctx.beginPath();
      ctx.moveTo(x, Y(0));
      ctx.lineTo(x, Y(0) + (m % 5 === 0 ? 10 : 5));
      ctx.stroke();
      if (m % 5 === 0) ctx.fillText(`${m} m`, x - 8, Y(0) + 22);
    }
    // The start (the centre of mass at step 0).
    ctx.strokeStyle = '#3a9b5c';
    ctx.setLineDash([4, 4]);
    ctx.beginPath();
    ctx.moveTo(X(0), Y(0));
    ctx.lineTo(X(0), 18);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = '#3a9b5c';
    ctx.fillText('start', X(0) + 4, 28);
    // Modules: capsules, front (module 1) first, colours alternating.
    const r = width / 2;
    const core = (length - width) / 2;
    ctx.lineCap = 'round';
    for (let i = n - 1; i >= 0; i--) {
      const [x, y, a] = module(i);
      const [ux, uy] = [Math.cos(a) * core, Math.sin(a) * core];
      ctx.strokeStyle = MODULE_COLORS[i % 2];
      ctx.lineWidth = 2 * r * SCALE;
      ctx.beginPath();
      ctx.moveTo(X(x - ux), Y(y - uy));
      ctx.lineTo(X(x + ux), Y(y + uy));
      ctx.stroke();
      ctx.fillStyle = '#fff';
      ctx.font = 'bold 11px system-ui, sans-serif';
      ctx.fillText(String(i + 1), X(x) - 3, Y(y) + 4);
    }
    // Joints at the module tips.
    ctx.fillStyle = canvasTheme(ctx.canvas).ink ?? '#1d2127';
    for (let i = 0; i + 1 < n; i++) {
      const [x, y, a] = module(i);
      ctx.beginPath();
      ctx.arc(X(x - Math.cos(a) * length / 2), Y(y - Math.sin(a) * length / 2), 3, 0, 2 * Math.PI);
      ctx.fill();
    }
    ctx.fillStyle = canvasTheme(ctx.canvas).ink ?? '#1d2127';
    ctx.font = '13px system-ui, sans-serif';
    const { maxSteps, stepSeconds } = this.info;
    ctx.fillText(`distance travelled ${f.distance >= 0 ? '+' : '−'}${Math.abs(f.distance).toFixed(2)} m   step ${f.episodeSteps} / ${maxSteps} (${(f.episodeSteps * stepSeconds).toFixed(1)} s)`, 10, 18);
    ctx.fillStyle = canvasTheme(ctx.canvas).muted ?? '#666';
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillText(f.mode === 'train' ? 'training (exploring)' : 'greedy policy', 10, 34);
    ctx.fillText('front →', W - 52, 18);
  }

  updateStats() {
    const f = this.frame;
    const done = f.totalSteps;
    const left = Math.max(0, f.budget - done);
    this.progressBar.value = f.budget > 0 ? Math.min(1, done / f.budget) : 1;
    const rate = this.rate.value;
    let text = `${fmt(done)} / ${fmt(f.budget)} steps`;
    if (left === 0) text += ' — budget reached: watching the greedy policy (raise the budget to train on)';
    else if (f.mode === 'train') text += ` · ${rate ? `${fmt(rate)} steps/s · ${duration(left / rate)} left` : 'measuring speed…'}`;
    else text += ' · watching the greedy policy';
    this.progressText.textContent = text;
    const last = f.history.at(-1) ?? null;
    const l = f.learner;
    this.stats.textContent = [
      `episode ${this.episodes + 1}: step ${f.episodeSteps}, return ${f.episodeReturn.toFixed(2)}, distance ${f.distance.toFixed(2)} m`,
      this.lastEpisode(last),
      `actions ω = [${Array.from(f.action, (v) => v.toFixed(2)).join(', ')}] rad/s`,
      this.info?.agent ? `your agent: ${this.info.agent.split('/').pop()}`
        : `${this.info?.learnerName ?? 'learner'}: ${fmt(l.updates)} updates, α ${l.alpha?.toFixed(4) ?? '–'}, critic loss ${l.loss.toFixed(3)}, mean Q ${l.mean_q.toFixed(2)}`,
    ].join('\n');
  }

  lastEpisode(last) {
    if (last) this.lastText = `last episode ${last.episode}: return ${last.reward.toFixed(2)}, distance ${last.distance.toFixed(2)} m in ${last.steps} steps`;
    return this.lastText ?? 'no finished training episode yet';
  }

  async exportJson() {
    try {
      const json = await this.lab.command('exportJson');
      download(`crawler-policy-${this.frame?.totalSteps ?? 0}-steps.json`, json, 'application/json');
    } catch {
      // Shown by the lab already.
    }
  }

  /** Downloads the actor as a C header (`choice` {own_tanh, int8}) or as ONNX bytes. */
  async exportPolicy(command, extension, choice) {
    try {
      const data = await this.lab.command(command, { choice });
      download(`crawler_actor.${extension}`, data, extension === 'onnx' ? 'application/octet-stream' : 'text/x-c');
    } catch {
      // Shown by the lab already (an int8 export before any training step, for one).
    }
  }

  async importFile(file) {
    try {
      await this.lab.command('importJson', { json: await file.text() });
      this.lab.status(`loaded ${file.name}; training resumes from it`);
      this.refreshTrace();
    } catch {
      // Shown by the lab already.
    }
  }
}
