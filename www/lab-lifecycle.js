// The <snake-lab> element's worker and lab lifecycle: lazy start (when on screen, used, or named
// by a shared link), the build from the attributes, a worker's death and Restart, Reset and
// rebuilds. Mixed into SnakeLab's prototype by snake-lab.js (`this` is the element).
import { dispatch } from './events.js';
import { missingFeatures, unsupportedMessage } from './features.js';
import { startModuleWorker } from './module-worker.js';
import { configFromAttribute, configFromHash } from './share.js';
import { splitExperiment } from './runs/plan.js';
import { openedActivity } from './tasks/try-this.js';

// How long a lab must stay on screen before its worker starts.
const ON_SCREEN_MS = 200;

export const lifecycleMethods = {
  // A browser without what the labs need is told what is missing, and nothing starts. Otherwise
  // no worker starts until the lab comes on screen or is used (Train, Step, Reset; a view's own
  // commands, such as a race clock's, wait for it): a page of five labs below each other starts
  // one worker at load, not five.
  startWhenSeen() {
    const missing = missingFeatures();
    if (missing.length > 0) {
      this.showError(unsupportedMessage(missing));
      this.idle = false;
      this.stopped = `this browser lacks ${missing.map(({ name }) => name).join(' and ')}`;
      for (const control of this.shadow.querySelectorAll('button, input, select')) control.disabled = true;
      return;
    }
    // A lab a shared link names starts at once (its build scrolls it into view).
    if (this.sharedInHash()) {
      this.start();
      return;
    }
    // Only a lab that stays on screen starts: while the labs above it are still loading their
    // views the page is short, and every lab would be on screen for a moment.
    this.visibility = new IntersectionObserver((entries) => {
      clearTimeout(this.dwell);
      if (entries.at(-1).isIntersecting) this.dwell = setTimeout(() => this.start(), ON_SCREEN_MS);
    });
    this.visibility.observe(this);
  },

  // Starts the worker and builds the lab from the attributes, once; resolves to whether the lab
  // was built.
  start() {
    if (this.idle) {
      this.idle = false;
      this.visibility?.disconnect();
      this.startWorker();
      this.startup = this.buildLab();
      this.onStarted(this.startup);
    }
    return this.startup ?? Promise.resolve(false);
  },

  async buildLab() {
    let built = false;
    try {
      await this.init(this.initialConfig());
      built = true;
    } catch (err) {
      this.showError(err.message);
    }
    // After init, whose success clears the error line, so a bad `speed` stays shown.
    if (this.badSpeed) this.showError(this.badSpeed);
    if (built && this.hasAttribute('autoplay')) this.play();
    return built;
  },

  // The config a shared link carries for this task (in the page's hash), else the embed code's
  // `config` attribute, else the `activity` attribute's activity's, else the view's reading of
  // the task's own attributes. The "Try this" panel shows the activity a link or the attribute
  // names (tasks/try-this.js).
  initialConfig() {
    const shared = configFromHash(this.task);
    const activity = openedActivity(this);
    this.tryThis.show(activity);
    if (shared) {
      this.scrollIntoView?.({ block: 'start' });
      return shared;
    }
    return configFromAttribute(this) ?? activity?.config ?? this.view.configFromAttributes(this, { opening: true });
  },

  // After the `activity` attribute changed: that activity's config (unless a `config` attribute
  // says otherwise), shown in the "Try this" panel.
  activityConfig() {
    const activity = openedActivity(this);
    this.tryThis.show(activity);
    return configFromAttribute(this) ?? activity?.config ?? this.view.configFromAttributes(this);
  },

  // Whether the page's hash carries a shared config for this task (a bad one is reported by the
  // build, which reads it again).
  sharedInHash() {
    try {
      return Boolean(configFromHash(this.task));
    } catch {
      return true;
    }
  },

  // A worker that dies (it fails to load, wasm traps, a message cannot be read) takes its lab
  // with it: the element says so and offers Restart instead of waiting on it.
  // With several runs asked for, the "worker" is the experiment's RunSet (runs/run-set.js), which
  // answers as one worker for all of them.
  startWorker() {
    this.stopped = null;
    this.worker = this.runsPanel.startWorkers(this.runsPanel.total, () => startModuleWorker(this.asset('./worker.js')));
    this.worker.onmessage = ({ data }) => this.onMessage(data);
    this.worker.onerror = (e) => {
      e.preventDefault?.();
      this.workerStopped(e.message || 'it could not load');
    };
    this.worker.onmessageerror = () => this.workerStopped('a message from it could not be read');
  },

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
    dispatch(this, 'error', { task: this.task, message: `The lab's worker stopped: ${reason}.`, fatal: true, kind: null, field: null });
  },

  // A new worker with the config the lab last ran (its settings; the training is lost).
  async restart() {
    this.startWorker();
    this.errorEl.replaceChildren();
    this.clearError();
    try {
      this.view.beforeReset?.();
      await this.init(this.config ?? this.view.configFromAttributes(this, { opening: true }));
    } catch (err) {
      this.showError(err.message);
    }
  },

  // `config` may carry an experiment (`experiment: {seeds, sweep}`, from a shared link or embed
  // code): that many runs on those seeds, each on both values of the sweep's setting if it has
  // one; else the runs control's count, from the config's seed on, and the compare control's
  // (or attribute's) comparison.
  async init(config) {
    const { task, seeds, compare: given } = splitExperiment(config);
    this.runsPanel.runsFor(task, seeds);
    const compare = this.runsPanel.compareFor(given);
    const runs = this.runsPanel.total;
    if (runs !== (this.worker?.runs ?? 1)) this.replaceWorker();
    this.runsPanel.beforeBuild();
    const message = runs > 1 ? { config: task, seeds, compare } : { config: seeds ? { ...task, seed: seeds[0] } : task };
    const built = this.request({ type: 'init', task: this.task, ...message });
    const building = built.then(() => {}, () => {});
    this.building = building;
    try {
      await built;
    } catch (err) {
      this.runsPanel.buildFailed();
      throw err;
    } finally {
      if (this.building === building) this.building = null;
    }
    this.config = config;
    this.clearError();
    this.runsPanel.remember(task);
    this.runsPanel.afterBuild();
  },

  // A new worker (or runs) for a new count of runs: requests in flight on the old one fail.
  replaceWorker() {
    this.worker?.terminate();
    const pending = [...this.pending.values()];
    this.pending.clear();
    for (const { reject } of pending) reject(new Error('the lab was rebuilt with another number of runs'));
    this.startWorker();
  },

  // Rebuilds the lab from the view's form. A bad config is reported and the old lab is kept.
  reset() {
    return this.rebuild(() => this.view.config());
  },

  // Rebuilds the lab from `configOf()` (the form's or the attributes'), running on if it ran.
  async rebuild(configOf) {
    if (this.idle) return this.start();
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
  },
};
