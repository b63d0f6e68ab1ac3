// Worker side of the crawler (after Szklarski, Zawidzka and Zawidzki): wraps the wasm DeepLab built
// with task "crawler" and shapes its state into frames. Also imported by the view for the pace
// constant (this module has no side effects).
//
// One step of the page's clock is one action: STEP_SECONDS of simulated time, so 2 steps/s is
// real time. Training stops at the chosen budget (in steps): past it, the lab only watches the
// greedy policy, so a page left alone ends up showing the gait it learned.

import { advanceWithin } from '../budget.js';
import { readRecord, readRecords } from '../layout.js';
import { createStudentTask } from './student.js';

export const STEP_SECONDS = 0.5;
// Fig. 4 shows the first 100 steps.
export const TRACE_STEPS = 100;

export function checkBudget(value) {
  const budget = Number(value);
  if (!Number.isFinite(budget) || budget < 0) throw new Error(`budget must be a number of steps >= 0, got '${value}'`);
  return budget;
}

// `config.agent` (a module URL) runs the student's own agent instead of the lab's SAC learner.
export function create(wasm, config) {
  if (config?.agent) return createStudentTask(wasm, { ...config, budget: checkBudget(config.budget ?? 20000) });
  return new CrawlerTask(wasm, config);
}

class CrawlerTask {
  constructor(wasm, { budget = 20000, ...config } = {}) {
    this.wasm = wasm;
    this.budget = checkBudget(budget);
    this.lab = new wasm.DeepLab({ ...config, task: 'crawler' });
    // The flat arrays' record layouts, from the lab's class (the one source of their fields).
    this.layout = wasm.DeepLab.layout();
    this.sentEpisodes = 0;
    this.mode = 'train';
    // Whether `budgetdone` was sent for the current budget (raising it arms it again).
    this.budgetReported = false;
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
      version: this.wasm.version(),
    };
  }

  advance(request) {
    const greedy = request.greedy || this.lab.totalSteps() >= this.budget;
    this.mode = greedy ? 'greedy' : 'train';
    const run = (n) => {
      // Never train past the budget within one request.
      const room = greedy ? n : Math.min(n, this.budget - this.lab.totalSteps());
      return room > 0 ? this.lab.advance(room, greedy).steps : 0;
    };
    // A handful of steps per chunk: one step is 50 physics steps plus a gradient step (~3 ms).
    return advanceWithin(request, 4, run, () => this.frame());
  }

  frame() {
    const lab = this.lab;
    // The finished episodes, each `{episode, steps, reward, terminated, end_step, distance}`.
    const history = readRecords(lab.historySince(this.sentEpisodes), this.layout.history);
    const distances = lab.distancesSince(this.sentEpisodes);
    history.forEach((e, i) => { e.distance = distances[i]; });
    this.sentEpisodes += history.length;
    const events = history.map(({ episode, steps, reward, distance }) => ({ type: 'episode', detail: { episode, steps, reward, distance } }));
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
    };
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
      case 'exportJson':
        return lab.exportJson();
      case 'importJson':
        lab.importJson(args.json);
        return null;
      default:
        throw new Error(`unknown crawler command '${name}'`);
    }
  }
}
