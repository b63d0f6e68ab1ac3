// <snake-lab task="maze" seed="3" speed="300" autoplay></snake-lab>
//
// One robot lab: a module Web Worker with its own wasm instance trains; this element owns the
// clock (requestAnimationFrame), the pause button and the drawing. Works from a plain HTML page
// with one <script type="module" src=".../www/snake-lab.js">; no build step.
//
// The element loads the task's view from tasks/registry.js; the worker loads the task's worker
// side from the same registry. The messages and the View contract (`static title`, `clock`,
// `controls`, `attributes`, the methods called here) are written down in protocol.js.
//
// For a teaching page: the element dispatches `ready`, `episode`, `trial`, `goal`, `budgetdone`,
// `design` and `error` (bubbling, composed CustomEvents; their details are in events.js), has
// `play()`, `pause()`, `reset()` and `step()`, and applies an attribute change at once (see
// `onAttributesChanged`); an attribute it does not read is warned about in the console.
import { startModuleWorker } from './module-worker.js';
import { taskModules } from './tasks/registry.js';
import { dispatch } from './events.js';
import { ELEMENT_ATTRIBUTES, unknownAttributeWarning } from './attributes.js';

// The clock's speeds when a view's `static clock` names none.
const SPEEDS = [
  ['1 step/s', 1], ['3 steps/s', 3], ['10 steps/s', 10], ['30 steps/s', 30], ['100 steps/s', 100],
  ['300 steps/s', 300], ['1k steps/s', 1000], ['10k steps/s', 10000], ['as fast as it goes', Infinity],
];

// The host controls, by `data-act`; a view's `static controls` names the ones it uses.
const CONTROLS = ['train', 'pause', 'step', 'reset', 'greedy', 'speed'];

// The element's own files (worker.js, style.css, vendor/): beside this module, unless an app
// that bundles the element serves them elsewhere and says where in `SnakeLab.assets`.
const here = (path) => new URL(path, new URL(SnakeLab.assets ?? import.meta.url, document.baseURI)).href;

export class SnakeLab extends HTMLElement {
  /**
   * The URL (absolute, or relative to the page) of the folder holding worker.js and style.css,
   * for an app whose bundler moved this module away from them; null: this module's folder.
   * @type {string | null}
   */
  static assets = null;

  constructor() {
    super();
    this.shadow = this.attachShadow({ mode: 'open' });
    this.pending = new Map();
    this.nextId = 1;
    this.running = false;
    this.greedy = false;
    this.inFlight = false;
    this.credit = 0;
    this.lastTick = 0;
    this.frameTimes = [];
    this.stepsPerSecond = 0;
    this.rateWindow = [];
    this.clock = {};
    this.viewAttributes = [];
    // Steps the clock's advance requests have run, for the pause test.
    this.stepsDone = 0;
  }

  speeds() {
    return this.clock.speeds ?? SPEEDS;
  }

  async connectedCallback() {
    if (this.worker) return;
    // A lab already in the page is upgraded as this module runs, before a bundled app's next
    // line can set `SnakeLab.assets`: wait for it (a microtask, before anything is drawn).
    await null;
    const task = this.getAttribute('task') || 'maze';
    this.task = task;
    this.shadow.innerHTML = `
      <link rel="stylesheet" href="${here('./vendor/uPlot.min.css')}">
      <link rel="stylesheet" href="${here('./style.css')}">
      <section class="lab">
        <header><h2 class="title"></h2><span class="status" role="status"></span></header>
        <div class="controls">
          <button data-act="train" class="primary">Train</button>
          <button data-act="pause">Pause</button>
          <button data-act="step">Step</button>
          <button data-act="reset">Reset</button>
          <label><input type="checkbox" data-act="greedy"> watch greedy policy</label>
          <label>speed <select data-act="speed"></select></label>
          <span class="rate"></span>
        </div>
        <div class="error" hidden></div>
        <div class="view"></div>
      </section>`;
    const $ = (sel) => this.shadow.querySelector(sel);
    this.statusEl = $('.status');
    this.rateEl = $('.rate');
    this.errorEl = $('.error');
    const speedSelect = $('[data-act=speed]');
    speedSelect.onchange = () => { this.speedIndex = Number(speedSelect.value); };
    $('[data-act=train]').onclick = () => this.play();
    $('[data-act=pause]').onclick = () => this.pause();
    $('[data-act=step]').onclick = () => this.step();
    $('[data-act=reset]').onclick = () => this.reset();
    $('[data-act=greedy]').onchange = (e) => { this.greedy = e.target.checked; };

    let modules;
    try {
      modules = taskModules(task);
    } catch (err) {
      this.showError(err.message);
      return;
    }
    const { View } = await modules.view();
    this.clock = View.clock ?? {};
    this.viewAttributes = View.attributes ?? [];
    this.watchAttributes();
    this.hideUnusedControls(View.controls ?? CONTROLS);
    this.speeds().forEach(([label], i) => speedSelect.add(new Option(label, String(i))));
    const badSpeed = this.setSpeed(this.getAttribute('speed'));
    $('.title').textContent = View.title;
    this.view = new View($('.view'), {
      command: (name, args, options) => this.command(name, args, options),
      reset: () => this.reset(),
      play: () => this.play(),
      pause: () => this.pause(),
      error: (message) => this.showError(message),
      status: (text) => { this.statusEl.textContent = text; },
    });
    this.startWorker();
    let built = false;
    try {
      await this.init(this.view.configFromAttributes(this));
      built = true;
    } catch (err) {
      this.showError(err.message);
    }
    // After init, whose success clears the error line, so a bad `speed` stays shown.
    if (badSpeed) this.showError(badSpeed);
    if (built && this.hasAttribute('autoplay')) this.play();
  }

  // A worker that dies (it fails to load, wasm traps, a message cannot be read) takes its lab
  // with it: the element says so and offers Restart instead of waiting on it.
  startWorker() {
    this.stopped = null;
    this.worker = startModuleWorker(here('./worker.js'));
    this.worker.onmessage = ({ data }) => this.onMessage(data);
    this.worker.onerror = (e) => {
      e.preventDefault?.();
      this.workerStopped(e.message || 'it could not load');
    };
    this.worker.onmessageerror = () => this.workerStopped('a message from it could not be read');
  }

  workerStopped(reason) {
    if (!this.worker) return;
    this.pause();
    this.worker.terminate();
    this.worker = null;
    this.stopped = reason;
    const pending = [...this.pending.values()];
    this.pending.clear();
    for (const { reject } of pending) reject(new Error(`the lab's worker stopped: ${reason}`));
    const restart = document.createElement('button');
    restart.dataset.act = 'restart';
    restart.textContent = 'Restart';
    restart.onclick = () => this.restart();
    this.errorEl.replaceChildren(`The lab's worker stopped: ${reason}. `, restart);
    this.errorEl.hidden = false;
    dispatch(this, 'error', { task: this.task, message: `The lab's worker stopped: ${reason}.`, fatal: true });
  }

  // A new worker with the config the lab last ran (its settings; the training is lost).
  async restart() {
    this.startWorker();
    this.errorEl.replaceChildren();
    this.clearError();
    try {
      this.view.beforeReset?.();
      await this.init(this.config ?? this.view.configFromAttributes(this));
    } catch (err) {
      this.showError(err.message);
    }
  }

  // A control the view does not use is hidden with its label (greedy's checkbox, the speed menu).
  hideUnusedControls(used) {
    for (const name of CONTROLS.filter((c) => !used.includes(c))) {
      const control = this.shadow.querySelector(`[data-act=${name}]`);
      (control.closest('label') ?? control).hidden = true;
    }
  }

  disconnectedCallback() {
    this.pause();
    this.attributeObserver?.disconnect();
    this.attributeObserver = null;
    this.speedIndex = undefined;
    this.worker?.terminate();
    this.worker = null;
  }

  // Warns about the attributes already there, then about every one set later, and applies each
  // change (a MutationObserver, since the view's attributes are known only once it has loaded).
  watchAttributes() {
    for (const name of this.getAttributeNames()) this.warnIfUnknown(name);
    this.attributeObserver = new MutationObserver((records) => {
      const changed = records.filter((r) => r.oldValue !== this.getAttribute(r.attributeName));
      this.onAttributesChanged([...new Set(changed.map((r) => r.attributeName))]);
    });
    this.attributeObserver.observe(this, { attributes: true, attributeOldValue: true });
  }

  warnIfUnknown(name) {
    const warning = unknownAttributeWarning(this.task, name, [...ELEMENT_ATTRIBUTES, ...this.viewAttributes]);
    if (warning) console.warn(warning);
  }

  // An attribute change applies at once: `task` builds the other task's lab, `speed` sets the
  // clock, adding `autoplay` starts it (removing it pauses), and any of the view's attributes
  // (`seed`, ...) rebuilds the lab from the attributes, as Reset does from the form.
  onAttributesChanged(names) {
    if (names.length === 0) return;
    for (const name of names) this.warnIfUnknown(name);
    if (names.includes('task')) {
      this.disconnectedCallback();
      this.connectedCallback();
      return;
    }
    const badSpeed = names.includes('speed') && this.setSpeed(this.getAttribute('speed'));
    if (badSpeed) this.showError(badSpeed);
    if (names.includes('autoplay')) {
      if (this.hasAttribute('autoplay')) this.play();
      else this.pause();
    }
    if (names.some((n) => this.viewAttributes.includes(n))) this.rebuild(() => this.view.configFromAttributes(this));
  }

  // Sets the clock from a `speed` attribute. One that is neither a positive number nor `max`
  // leaves the clock as it was (at its default, the first time) and returns the error to show.
  setSpeed(value) {
    const { speedScale = 1, defaultSpeed = 300 } = this.clock;
    let speed = value === 'max' ? Infinity : Number(value || defaultSpeed);
    let error = null;
    if (!(speed > 0)) {
      error = `speed must be a positive number of steps per second or "max", got '${value}'`;
      if (this.speedIndex !== undefined) return error;
      speed = defaultSpeed;
    }
    const wanted = speed * speedScale;
    const speeds = this.speeds();
    const index = speeds.findIndex(([, v]) => v >= wanted);
    this.speedIndex = index < 0 ? speeds.length - 1 : index;
    const select = this.shadow.querySelector('[data-act=speed]');
    if (select) select.value = String(this.speedIndex);
    return error;
  }

  // Every request but `init` waits for the lab being built (at load, Restart or Reset), so a
  // Train pressed meanwhile runs on the new lab instead of reaching a worker without one.
  request(message) {
    if (message.type !== 'init' && this.building) return this.building.then(() => this.request(message));
    return this.send(message);
  }

  send(message) {
    if (!this.worker) return Promise.reject(new Error(`the lab's worker stopped: ${this.stopped}`));
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage({ ...message, id });
    });
  }

  onMessage(data) {
    const waiter = this.pending.get(data.id);
    this.pending.delete(data.id);
    if (data.type === 'error' && data.fatal) {
      waiter?.reject(new Error(data.message));
      this.workerStopped(data.message);
      return;
    }
    if (data.type === 'error') {
      if (waiter) waiter.reject(new Error(data.message));
      else this.showError(data.message);
      return;
    }
    if (data.info) this.view.onInfo(data.info);
    if (data.type === 'ready') dispatch(this, 'ready', { task: this.task, config: data.info?.config });
    if (data.frame) this.view.onFrame(data.frame);
    for (const { type, detail } of data.frame?.events ?? []) dispatch(this, type, { task: this.task, ...detail });
    waiter?.resolve(data);
  }

  async init(config) {
    const built = this.request({ type: 'init', task: this.task, config });
    const building = built.then(() => {}, () => {});
    this.building = building;
    try {
      await built;
    } finally {
      if (this.building === building) this.building = null;
    }
    this.config = config;
    this.clearError();
  }

  // Rebuilds the lab from the view's form. A bad config is reported and the old lab is kept.
  reset() {
    return this.rebuild(() => this.view.config());
  }

  // Rebuilds the lab from `configOf()` (the form's or the attributes'), running on if it ran.
  async rebuild(configOf) {
    const wasRunning = this.running;
    this.pause();
    let config;
    try {
      config = configOf();
      this.view.beforeReset?.();
      await this.init(config);
    } catch (err) {
      this.showError(err.message);
      return;
    }
    if (wasRunning) this.play();
  }

  // `keepError`: a periodic command (a view's own clock) whose success says nothing about the
  // message shown, so it must not hide it.
  async command(name, args, { keepError = false } = {}) {
    try {
      const reply = await this.request({ type: 'command', name, args });
      if (!keepError) this.clearError();
      return reply.result;
    } catch (err) {
      this.showError(err.message);
      throw err;
    }
  }

  play() {
    if (this.running || !this.worker) return;
    this.running = true;
    this.lastTick = performance.now();
    this.credit = 0;
    const tick = (now) => {
      if (!this.running) return;
      // rAF's timestamp is the frame's start, which can precede the performance.now() read in
      // play(): clamp, or the first interval is negative (and Infinity × negative poisons credit).
      const elapsed = Math.max(0, now - this.lastTick);
      this.lastTick = now;
      this.frameTimes.push(elapsed);
      if (this.frameTimes.length > 600) this.frameTimes.shift();
      const speed = this.speeds()[this.speedIndex][1];
      if (speed === Infinity) {
        if (!this.inFlight) this.advance(Infinity);
      } else {
        // At most a quarter second of backlog, so a slow frame does not cause a burst.
        this.credit = Math.min(this.credit + (speed * elapsed) / 1000, Math.max(1, speed / 4));
        if (!this.inFlight && this.credit >= 1) {
          const steps = Math.floor(this.credit);
          this.credit -= steps;
          this.advance(steps);
        }
      }
      this.raf = requestAnimationFrame(tick);
    };
    this.raf = requestAnimationFrame(tick);
    this.toggleAttribute('running', true);
    this.view.onRunning?.(true);
  }

  // One step of the view's size (a 2.5 s decision for the light snake), paused: the Step button.
  step() {
    this.pause();
    return this.advance(this.clock.stepSize ?? 1);
  }

  pause() {
    const wasRunning = this.running;
    this.running = false;
    cancelAnimationFrame(this.raf);
    this.toggleAttribute('running', false);
    if (wasRunning) this.view?.onRunning?.(false);
  }

  async advance(steps) {
    if (this.inFlight) return;
    this.inFlight = true;
    try {
      const { frame } = await this.request({ type: 'advance', steps, greedy: this.greedy, budgetMs: 20 });
      this.stepsDone += frame.stepsDone;
      this.countRate(frame.stepsDone);
    } catch (err) {
      this.pause();
      this.showError(err.message);
    } finally {
      this.inFlight = false;
    }
    // As fast as it goes: ask again at once rather than at the next animation frame, so the
    // worker is never idle waiting for the page (frames are still drawn as they arrive).
    if (this.running && steps === Infinity && this.speeds()[this.speedIndex][1] === Infinity) this.advance(Infinity);
  }

  // Steps per second of wall clock over the last second or so, as the user experiences it.
  countRate(steps) {
    const now = performance.now();
    this.rateWindow = this.rateWindow.filter(([t]) => now - t < 1000);
    this.rateWindow.push([now, steps]);
    const span = Math.max(now - this.rateWindow[0][0], 250);
    const total = this.rateWindow.reduce((sum, [, n]) => sum + n, 0);
    this.stepsPerSecond = (total / span) * 1000;
    this.rateEl.textContent = this.clock.rate?.(this.stepsPerSecond) ?? `${Math.round(this.stepsPerSecond).toLocaleString()} steps/s`;
  }

  // Frame intervals seen by requestAnimationFrame while training, for the end-to-end test.
  frameStats() {
    const t = this.frameTimes.slice(5).sort((a, b) => a - b);
    if (t.length === 0) return null;
    const at = (q) => t[Math.min(t.length - 1, Math.floor(q * t.length))];
    return { frames: t.length, median: at(0.5), p95: at(0.95), max: t[t.length - 1] };
  }

  // A stopped worker's message and Restart button stay until Restart.
  showError(message) {
    if (this.stopped) return;
    this.errorEl.textContent = message;
    this.errorEl.hidden = false;
    dispatch(this, 'error', { task: this.task, message, fatal: false });
  }

  clearError() {
    if (this.stopped) return;
    this.errorEl.hidden = true;
  }
}

customElements.define('snake-lab', SnakeLab);
