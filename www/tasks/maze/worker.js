// Worker side of the maze task: wraps the wasm MazeLab and shapes its state into frames.
//
// With `store` in the config the lab (table, history, the maze as edited, the running episode)
// is saved into IndexedDB every few seconds while it trains and after an edit or import;
// `restore: true` continues the saved lab instead of starting one.

import { Autosave, createSaved, newEvents, withoutSave } from '../autosave.js';
import { advanceWithin } from '../budget.js';
import { withDefaults } from '../config.js';
import { recordsToCsv } from '../csv.js';
import { episodeEvents } from './episode-events.js';
import { createStudentTask } from '../student.js';
import { lastRecord, readRecords } from '../layout.js';

// `config.agent` (a module URL) runs the student's own agent instead of the lab's Q-learner.
export function create(wasm, config) {
  // A student's agent is not saved: its state lives in its own module.
  if (config?.agent) return createStudentTask(wasm, 'maze', withoutSave(config));
  return createSaved(config, (rest, store, saves) => new MazeTask(wasm, rest, store, saves));
}

class MazeTask {
  constructor(wasm, config, store = null, saves = []) {
    this.wasm = wasm;
    this.defaults = wasm.MazeLab.defaultConfig();
    this.autosave = new Autosave(store, () => ({ value: { task: 'maze', snapshot: this.lab.snapshot() }, totalSteps: null }));
    const { lab, error } = this.autosave.restore(saves, 'maze', (s) => wasm.MazeLab.restore(s.snapshot));
    [this.restored, this.restoreError] = [lab !== null, error];
    this.lab = lab ?? new wasm.MazeLab(withDefaults(this.defaults, config));
    // The pose's and history's record layouts, from the lab's class (the one source of their fields).
    this.layout = wasm.MazeLab.layout();
    this.sentEpisodes = 0;
    this.lastGreedy = null;
    // The saved episodes reach the charts but are not announced again as events.
    this.restoredEpisodes = lastRecord(lab?.historySince(0) ?? [], this.layout.history)?.episode ?? null;
  }

  info() {
    const lab = this.lab;
    return {
      maze: lab.maze(),
      config: lab.config(),
      defaults: this.defaults,
      layout: this.layout,
      shape: Array.from(lab.tableShape()),
      actionLabels: lab.actionLabels(),
      shortest: lab.shortest(),
      version: this.wasm.version(),
      restored: this.restored,
      restoreError: this.restoreError,
    };
  }

  // Runs `steps` steps (Infinity = as many as fit) within the time budget.
  advance(request) {
    const run = (n) => {
      const result = this.lab.advance(n, !!request.greedy);
      if (result.greedy_episode) this.lastGreedy = result.greedy_episode;
      return result.steps;
    };
    const frame = advanceWithin(request, 256, run, () => this.frame());
    // A tabular lab can be saved at any step.
    if (!request.greedy && this.autosave.due()) this.autosave.save();
    return frame;
  }

  frame() {
    const history = this.lab.historySince(this.sentEpisodes);
    this.sentEpisodes += history.length / this.layout.history.length;
    return {
      pose: this.lab.pose(),
      trail: this.lab.trail(),
      qTable: this.lab.qTable(),
      history,
      lastGreedy: this.lastGreedy,
      events: newEvents(readRecords(history, this.layout.history).flatMap(episodeEvents), this.restoredEpisodes),
      saved: this.autosave.status(),
    };
  }

  command(name, args) {
    const lab = this.lab;
    switch (name) {
      case 'toggleWall':
        lab.toggleWall(args.row, args.col);
        this.autosave.soon();
        return null;
      case 'exportJson':
        return lab.exportJson();
      case 'exportC':
        return lab.exportC();
      case 'importJson':
        lab.importJson(args.json);
        this.autosave.soon();
        return null;
      case 'forgetSaved':
        return this.autosave.forget().then(() => null);
      case 'savedStatus':
        return this.autosave.settled();
      case 'deployPhysics':
        return lab.deployPhysics(args.maxActions ?? 300);
      case 'historyCsv':
        return [{ file: 'maze-episodes.csv', csv: recordsToCsv(readRecords(lab.historySince(0), this.layout.history)) }];
      case 'greedyStepsToGoal':
        return lab.greedyStepsToGoal() ?? null;
      default:
        throw new Error(`unknown maze command '${name}'`);
    }
  }
}
