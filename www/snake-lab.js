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
//
// The element is this class (its shadow DOM, controls, attributes and error line) with its other
// ideas mixed in from their own modules: the clock (lab-clock.js), the worker's lifecycle and lazy
// start (lab-lifecycle.js), requests, replies and events (lab-messages.js), and the toolbar's
// share/export tools and text alternatives (lab-tools.js).
import { Announcer } from './a11y.js';
import { ELEMENT_ATTRIBUTES, unknownAttributeWarning } from './attributes.js';
import { dispatch } from './events.js';
import { clockMethods } from './lab-clock.js';
import { lifecycleMethods } from './lab-lifecycle.js';
import { messageMethods } from './lab-messages.js';
import { toolMethods } from './lab-tools.js';
import { configFromAttribute } from './share.js';
import { plotOf } from './chart.js';
import { RunsPanel } from './runs/panel.js';
import { onSchemeChange } from './theme.js';
import { taskModules } from './tasks/registry.js';
import { TryThis } from './tasks/try-this.js';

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

  /** The URL of one of the element's own files (`./worker.js`, ...), as `SnakeLab.assets` says. */
  asset(path) {
    return here(path);
  }

  async connectedCallback() {
    if (this.worker || this.idle) return;
    // A lab already in the page is upgraded as this module runs, before a bundled app's next
    // line can set `SnakeLab.assets`: wait for it (a microtask, before anything is drawn).
    await null;
    const task = this.getAttribute('task') || 'maze';
    this.task = task;
    this.shadow.innerHTML = `
      <link rel="stylesheet" href="${here('./vendor/uPlot.min.css')}">
      <link rel="stylesheet" href="${here('./style.css')}">
      <section class="lab" part="lab">
        <header part="header"><h2 class="title" part="title"></h2><span class="status" part="status"></span></header>
        <span class="announce" role="status"></span>
        <div class="controls" part="controls">
          <button data-act="train" class="primary" part="control train">Train</button>
          <button data-act="pause" part="control">Pause</button>
          <button data-act="step" part="control">Step</button>
          <button data-act="reset" part="control">Reset</button>
          <label><input type="checkbox" data-act="greedy"> watch greedy policy</label>
          <label>speed <select data-act="speed" part="control"></select></label>
          <span class="rate"></span>
        </div>
        <div class="error" role="alert" part="error" hidden></div>
        <div class="view" part="view"></div>
        <div class="share" part="share"></div>
      </section>`;
    const $ = (sel) => this.shadow.querySelector(sel);
    this.statusEl = $('.status');
    this.announcer = new Announcer($('.announce'));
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
    // Several seeds at once (runs/panel.js), for a view that names its learning charts.
    this.runsPanel = new RunsPanel(this, here);
    this.runsPanel.control.hidden = !View.prototype.runCurves;
    $('.controls').insertBefore(this.runsPanel.control, this.rateEl);
    $('.view').after(this.runsPanel.element);
    const badSpeed = this.setSpeed(this.getAttribute('speed')) || this.wantRuns();
    $('.title').textContent = View.title;
    this.view = new View($('.view'), {
      command: (name, args, options) => this.command(name, args, options),
      reset: () => this.reset(),
      play: () => this.play(),
      pause: () => this.pause(),
      error: (message) => this.showError(message),
      status: (text) => this.status(text),
      announce: (text) => this.announcer.say(text),
    });
    // A bad `speed` is shown now and again once the lab is built (a build clears the line).
    this.badSpeed = badSpeed;
    if (badSpeed) this.showError(badSpeed);
    this.viewRoot = $('.view');
    this.mountTools($('.share'));
    this.tryThis = new TryThis(this);
    $('.view').before(this.tryThis.element);
    this.stopSchemeWatch = onSchemeChange(this, () => this.redrawInTheme());
    this.idle = true;
    this.started = new Promise((resolve) => { this.onStarted = resolve; });
    this.startWhenSeen();
  }

  // The visible status line follows every frame; the live region repeats it now and then.
  status(text) {
    this.statusEl.textContent = text;
    this.announcer.say(text);
  }

  // A control the view does not use is hidden with its label (greedy's checkbox, the speed menu).
  hideUnusedControls(used) {
    for (const name of CONTROLS.filter((c) => !used.includes(c))) {
      const control = this.shadow.querySelector(`[data-act=${name}]`);
      (control.closest('label') ?? control).hidden = true;
    }
  }

  // After a colour-scheme change: the charts and the view's canvases in the new palette (while
  // training the next frame would; a paused lab is redrawn here).
  redrawInTheme() {
    for (const root of this.shadow.querySelectorAll('.uplot')) plotOf(root)?.redraw();
    this.view?.redraw?.();
  }

  // The runs the `runs` attribute asks for, and the comparison the `compare` attribute asks for;
  // returns the error to show for a bad one.
  wantRuns() {
    try {
      this.runsPanel.want(this.getAttribute('runs'));
      this.runsPanel.wantCompare(this.getAttribute('compare'));
      return null;
    } catch (err) {
      return err.message;
    }
  }

  disconnectedCallback() {
    this.runsPanel?.dispose();
    this.stopSchemeWatch?.();
    this.visibility?.disconnect();
    clearTimeout(this.dwell);
    this.idle = false;
    this.pause();
    this.announcer?.stop();
    window.removeEventListener('hashchange', this.onHashChange);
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
    const runsChanged = names.includes('runs') || names.includes('compare');
    const badRuns = runsChanged && this.wantRuns();
    if (badRuns) this.showError(badRuns);
    if (names.includes('autoplay')) {
      if (this.hasAttribute('autoplay')) this.play();
      else this.pause();
    }
    if (names.includes('config')) this.rebuild(() => configFromAttribute(this) ?? this.view.configFromAttributes(this));
    else if (names.includes('activity')) this.rebuild(() => this.activityConfig());
    else if (names.some((n) => this.viewAttributes.includes(n)) || (runsChanged && !badRuns)) this.rebuild(() => this.view.configFromAttributes(this));
  }

  // A stopped worker's message and Restart button stay until Restart.
  // `kind` and `field`: those of the package's error behind the message, if one is.
  showError(message, { kind = null, field = null } = {}) {
    if (this.stopped) return;
    this.errorEl.textContent = message;
    this.errorEl.hidden = false;
    dispatch(this, 'error', { task: this.task, message, fatal: false, kind, field });
  }

  clearError() {
    if (this.stopped) return;
    this.errorEl.hidden = true;
  }
}

Object.assign(SnakeLab.prototype, clockMethods, lifecycleMethods, messageMethods, toolMethods);

customElements.define('snake-lab', SnakeLab);
