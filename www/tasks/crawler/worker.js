// Worker side of the crawler (after Szklarski, Zawidzka and Zawidzki): wraps the wasm DeepLab built
// with task "crawler" and shapes its state into frames.
//
// One step of the page's clock is one action (settings.js). Training stops at the chosen budget
// (in steps): past it, the lab only watches the greedy policy, so a page left alone ends up
// showing the gait it learned.
//
// With `store` in the config the lab is saved (a DeepLab snapshot: networks, optimisers, replay,
// generators, history) every few seconds into IndexedDB, between training episodes, where a
// snapshot is exact; `restore: true` continues the saved lab instead of starting one, so a
// reload loses at most the episode that was running, and the resumed run is the uninterrupted one.

import { Autosave, createSaved, newEvents, withoutSave } from '../autosave.js';
import { advanceWithin } from '../budget.js';
import { recordsToCsv } from '../csv.js';
import { readRecord, readRecords } from '../layout.js';
import { checkBudget, PRESETS, STEP_SECONDS, TRACE_STEPS } from './settings.js';
import { createStudentTask } from '../student.js';

// `config.agent` (a module URL) runs the student's own agent instead of the lab's SAC learner.
export function create(wasm, config) {
  // A student's agent is not saved: its state lives in its own module.
  if (config?.agent) return createStudentTask(wasm, 'crawler', { ...withoutSave(config), budget: checkBudget(config.budget ?? 20000) });
  return createSaved(config, (rest, store, saves) => new CrawlerTask(wasm, rest, store, saves));
}

class CrawlerTask {
  constructor(wasm, { budget = 20000, ...config } = {}, store = null, saves = []) {
    this.wasm = wasm;
    this.autosave = new Autosave(store, () => this.snapshot());
    const { lab, error } = this.autosave.restore(saves, 'crawler', (s) => [wasm.DeepLab.restore(s.snapshot), checkBudget(s.budget)]);
    [this.restored, this.restoreError] = [lab !== null, error];
    [this.lab, this.budget] = lab ?? [new wasm.DeepLab({ ...config, task: 'crawler' }), checkBudget(budget)];
    // The flat arrays' record layouts, from the lab's class (the one source of their fields).
    this.layout = wasm.DeepLab.layout();
    this.sentEpisodes = 0;
    this.mode = 'train';
    // Whether `budgetdone` was sent for the current budget (raising it arms it again); a
    // restored lab's saved episodes and spent budget reach the charts but are not news.
    this.budgetReported = this.restored && this.lab.totalSteps() >= this.budget;
    this.restoredEpisodes = this.restored ? (this.episodesSince(0).at(-1)?.episode ?? null) : null;
  }

  info() {
    const lab = this.lab;
    const config = lab.config();
    return {
      config,
      layout: this.layout,
      budget: this.budget,
      modules: config.crawler.modules,
      joints: config.crawler.modules - 1,
      stepSeconds: STEP_SECONDS,
      // The menu's presets as Rust defines them, so the page's labels describe what runs.
      presets: Object.fromEntries(Object.entries(PRESETS).map(([value, name]) => [value, this.wasm.DeepLab.sacPreset(name)])),
      version: this.wasm.version(),
      restored: this.restored,
      restoreError: this.restoreError,
    };
  }

  advance(request) {
    const greedy = request.greedy || this.lab.totalSteps() >= this.budget;
    this.mode = greedy ? 'greedy' : 'train';
    const run = (n) => {
      // Never train past the budget within one request.
      const room = greedy ? n : Math.min(n, this.budget - this.lab.totalSteps());
      if (room <= 0) return 0;
      if (greedy || !this.autosave.due()) return this.lab.advance(room, greedy).steps;
      // A save is due: train to the end of the episode (the same steps), then snapshot there.
      const steps = this.lab.advanceToEpisodeEnd(room).steps;
      // The write goes on while the lab trains; its status reaches the view with the next frames.
      if (this.lab.atEpisodeBoundary()) this.autosave.save();
      return steps;
    };
    // A handful of steps per chunk: one step is 50 physics steps plus a gradient step (~3 ms).
    return advanceWithin(request, 4, run, () => this.frame());
  }

  frame() {
    const lab = this.lab;
    // The finished episodes, each `{episode, steps, reward, terminated, end_step, distance}`.
    const history = this.episodesSince(this.sentEpisodes);
    this.sentEpisodes += history.length;
    const events = newEvents(history.map(({ episode, steps, reward, distance }) => ({ type: 'episode', detail: { episode, steps, reward, distance } })), this.restoredEpisodes);
    const totalSteps = lab.totalSteps();
    if (!this.budgetReported && totalSteps >= this.budget) {
      this.budgetReported = true;
      events.push({ type: 'budgetdone', detail: { steps: totalSteps } });
    }
    const { steps: episodeSteps, reward: episodeReturn, watching } = readRecord(lab.episode(), 0, this.layout.episode);
    return {
      pose: lab.crawlerPose(),
      action: lab.crawlerAction(),
      distance: lab.crawlerDistance(),
      episodeSteps,
      episodeReturn,
      watching: watching === 1,
      totalSteps,
      budget: this.budget,
      mode: this.mode,
      history,
      learner: lab.stats(),
      events,
      saved: this.autosave.status(),
    };
  }

  // The finished episodes from `from` on, each `{episode, steps, reward, terminated, end_step, distance}`.
  episodesSince(from) {
    const history = readRecords(this.lab.historySince(from), this.layout.history);
    const distances = this.lab.distancesSince(from);
    history.forEach((e, i) => { e.distance = distances[i]; });
    return history;
  }

  // What the autosave writes (between episodes only: see advance).
  snapshot() {
    const totalSteps = this.lab.totalSteps();
    return { value: { task: 'crawler', budget: this.budget, totalSteps, snapshot: this.lab.snapshot() }, totalSteps };
  }

  command(name, args) {
    const lab = this.lab;
    switch (name) {
      case 'trace':
        return lab.crawlerTrace(args.steps ?? TRACE_STEPS);
      case 'setBudget':
        this.budget = checkBudget(args.budget);
        this.budgetReported &&= this.lab.totalSteps() >= this.budget;
        return this.budget;
      case 'historyCsv':
        return [{ file: 'crawler-episodes.csv', csv: recordsToCsv(this.episodesSince(0)) }];
      case 'exportJson':
        return lab.exportJson();
      case 'exportC':
        return lab.exportC(args.choice);
      case 'exportOnnx':
        return lab.exportOnnx();
      case 'importJson':
        lab.importJson(args.json);
        return null;
      case 'forgetSaved':
        return this.autosave.forget().then(() => null);
      case 'savedStatus':
        return this.autosave.settled();
      default:
        throw new Error(`unknown crawler command '${name}'`);
    }
  }
}
