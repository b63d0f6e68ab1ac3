// Worker side of the light-seeking snake: wraps the wasm LightSnakeLab and shapes its state into
// frames.
//
// One step of the page's clock is STEP_SECONDS of simulated time (settings.js). Finite speeds
// play the simulation back pose by pose (advanceTime); "as fast as it goes" runs whole decisions
// without recording poses until the time budget is spent (advanceDecisions), so the canvas then
// shows the robot at decision instants.
//
// With `store` in the config the lab (table, history, graphs, the trial generator, the reward
// and arena in use) is saved into IndexedDB every few seconds, between trials, where a snapshot
// is exact; `restore: true` continues the saved lab instead of starting one.

import { Autosave, createSaved, newEvents, withoutSave } from '../autosave.js';
import { advanceWithin } from '../budget.js';
import { withDefaults } from '../config.js';
import { recordsToCsv } from '../csv.js';
import { STEP_SECONDS } from './settings.js';
import { createStudentTask } from '../student.js';
import { trialEvent } from './trial-event.js';

// `config.agent` (a module URL) runs the student's own agent instead of the lab's Q-learner; it
// is not saved (its state lives in its own module).
export function create(wasm, config) {
  if (config?.agent) return createStudentTask(wasm, 'light-snake', withoutSave(config));
  return createSaved(config, (rest, store, saves) => new LightSnakeTask(wasm, rest, store, saves));
}

const sum = (values) => values.reduce((a, b) => a + b, 0);

class LightSnakeTask {
  constructor(wasm, config, store = null, saves = []) {
    this.wasm = wasm;
    this.defaults = wasm.LightSnakeLab.defaultConfig();
    // After "apply in the peg arena" the table is frozen: every trial runs greedy and learns
    // nothing, whatever the page's "watch greedy" box says, as in the paper's transfer.
    this.frozen = false;
    this.autosave = new Autosave(store, () => ({ value: { task: 'light-snake', frozen: this.frozen, snapshot: this.lab.snapshot() }, totalSteps: null }));
    const { lab, value, error } = this.autosave.restore(saves, 'light-snake', (s) => wasm.LightSnakeLab.restore(s.snapshot));
    [this.restored, this.restoreError] = [lab !== null, error];
    this.lab = lab ?? new wasm.LightSnakeLab(withDefaults(this.defaults, config));
    if (lab) this.frozen = Boolean(value.frozen);
    this.stepsPerDecision = Math.round(this.lab.config().env.decision_seconds / STEP_SECONDS);
    this.sentTrials = 0;
    // The saved trials reach the charts but are not announced again as events.
    this.restoredTrials = lab ? (lab.historySince(0).at(-1)?.trial ?? null) : null;
    this.sentGraphs = null;
    this.mode = 'train';
  }

  info() {
    const lab = this.lab;
    return {
      config: lab.config(),
      defaults: this.defaults,
      layout: this.wasm.LightSnakeLab.layout(),
      shape: Array.from(lab.tableShape()),
      actionLabels: lab.actionLabels(),
      graphNodes: lab.graphNodes(),
      stepsPerDecision: this.stepsPerDecision,
      version: this.wasm.version(),
      restored: this.restored,
      restoreError: this.restoreError,
    };
  }

  advance(request) {
    const mode = this.frozen || request.greedy ? 'greedy' : 'train';
    this.mode = mode;
    // A whole decision per chunk at full speed; otherwise at most one decision's worth of
    // playback, so a big request still returns within the budget.
    const simulate = request.steps === Infinity
      ? () => Math.round(this.lab.advanceDecisions(1, mode).simulated_seconds / STEP_SECONDS)
      : (n) => {
        this.lab.advanceTime(n * STEP_SECONDS, mode);
        return n;
      };
    const run = (n) => {
      const steps = simulate(n);
      // Saved between trials (where a snapshot is exact); the write goes on while it runs.
      if (this.autosave.due() && this.lab.atTrialBoundary()) this.autosave.save();
      return steps;
    };
    return advanceWithin(request, this.stepsPerDecision, run, () => this.frame());
  }

  frame() {
    const lab = this.lab;
    const history = lab.historySince(this.sentTrials);
    this.sentTrials += history.length;
    const frame = {
      pose: lab.pose(),
      qTable: lab.qTable(),
      history,
      arena: lab.arena(),
      reward: lab.rewardPreset(),
      frozen: this.frozen,
      mode: this.mode,
      events: newEvents(history.map(trialEvent), this.restoredTrials),
      saved: this.autosave.status(),
    };
    // The graphs (two 36×36 count matrices) only when a count changed.
    const visits = { empty: lab.visits('empty'), pegs: lab.visits('pegs') };
    const key = `${sum(visits.empty)}/${sum(visits.pegs)}`;
    if (key !== this.sentGraphs) {
      this.sentGraphs = key;
      frame.graphs = {
        nodes: lab.graphNodes(),
        empty: { visits: visits.empty, transitions: lab.transitions('empty') },
        pegs: { visits: visits.pegs, transitions: lab.transitions('pegs') },
        distance: lab.graphDistance(),
      };
    }
    return frame;
  }

  command(name, args) {
    const lab = this.lab;
    switch (name) {
      case 'setReward':
        lab.setReward(args.preset);
        return lab.rewardPreset();
      case 'applyInPegs':
        lab.applyInPegs();
        this.frozen = true;
        return null;
      case 'learnHere':
        lab.setArena('empty');
        this.frozen = false;
        return null;
      case 'clearGraphs':
        lab.clearGraphs();
        return null;
      case 'historyCsv':
        return [{ file: 'light-snake-trials.csv', csv: recordsToCsv(lab.historySince(0)) }];
      case 'exportJson':
        return lab.exportJson();
      case 'exportC':
        return lab.exportC();
      case 'importJson':
        lab.importJson(args.json);
        return null;
      case 'forgetSaved':
        return this.autosave.forget().then(() => null);
      case 'savedStatus':
        return this.autosave.settled();
      default:
        throw new Error(`unknown light-snake command '${name}'`);
    }
  }
}
