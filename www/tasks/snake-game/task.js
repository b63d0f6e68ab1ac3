// Worker side of the Snake game: wraps the wasm SnakeGameLab. The page's clock trains the learners
// (`advance`); the race and the leaderboard are driven by the view through commands, each
// answered within a time budget so training, racing and the page stay responsive together.
//
// With `store` in the config the lab (each learner's table or networks, replay, generators,
// history and evaluations; the race's seed and results) is saved into IndexedDB every few
// seconds, when every learner is between training episodes, where a snapshot is exact;
// `restore: true` continues the saved lab instead of starting one (its race round starts over).

import { Autosave, createSaved, newEvents, withoutSave } from '../autosave.js';
import { advanceWithin } from '../budget.js';
import { withDefaults } from '../config.js';
import { recordsToCsv } from '../csv.js';
import { lastRecord, readRecords } from '../layout.js';
import { createStudentTask } from '../student.js';

const LEARNERS = ['tabular-q', 'dqn'];
let created = 0; // labs made by this worker: tells the view a reset took effect

// `config.agent` (a module URL) runs the student's own agent instead of the lab's learners.
export function create(wasm, config) {
  // A student's agent is not saved: its state lives in its own module.
  if (config?.agent) return createStudentTask(wasm, 'snake-game', withoutSave(config));
  return createSaved(config, (rest, store, saves) => new SnakeGameTask(wasm, rest, store, saves));
}

class SnakeGameTask {
  constructor(wasm, config, store = null, saves = []) {
    this.wasm = wasm;
    this.autosave = new Autosave(store, () => ({ value: { task: 'snake-game', snapshot: this.lab.snapshot() }, totalSteps: null }));
    const { lab, error } = this.autosave.restore(saves, 'snake-game', (s) => wasm.SnakeGameLab.restore(s.snapshot));
    [this.restored, this.restoreError] = [lab !== null, error];
    // The page sends what its form and attributes set; every other field keeps Rust's default.
    this.lab = lab ?? new wasm.SnakeGameLab(withDefaults(wasm.SnakeGameLab.defaultConfig(), config));
    this.id = ++created;
    // The flat arrays' record layouts, from the lab's class (the one source of their fields).
    this.layout = this.lab.constructor.layout();
    const names = this.lab.racerNames();
    // The tabular learner always exists (it owns the exported table); DQN only when it races.
    this.learners = LEARNERS.filter((l) => l === 'tabular-q' || names.includes(l));
    this.sent = Object.fromEntries(this.learners.map((l) => [l, { history: 0, evals: 0 }]));
    // A restored lab's charts get its whole history, but its events are for episodes after the
    // restore only (see events.js).
    this.eventsAfter = Object.fromEntries(this.learners.map((l) => [l, this.lab.episodes(l)]));
  }

  info() {
    return {
      id: this.id,
      config: this.lab.config(),
      layout: this.layout,
      racers: this.lab.racerNames(),
      learners: this.learners,
      actionLabels: this.lab.actionLabels(),
      // What the settings' DQN menu offers: the names `dqn_features` accepts, from Rust.
      dqnFeatures: this.wasm.SnakeGameLab.dqnFeatures(),
      version: this.wasm.version(),
      restored: this.restored,
      restoreError: this.restoreError,
    };
  }

  // `steps` training steps of every learner (Infinity = as many as fit in the budget).
  advance(request) {
    const run = (n) => {
      if (!this.autosave.due()) {
        for (const learner of this.learners) this.lab.train(n, learner);
        return n;
      }
      // A save is due: each learner trains on to the end of its running episode (at most the
      // same steps), and the lab is saved once every learner is between episodes. Each learner's
      // run depends only on its own steps, so this changes no result.
      const trained = this.learners.map((learner) => this.lab.trainToEpisodeEnd(n, learner).steps);
      // The write goes on while the lab trains; its status reaches the view with the next frames.
      if (this.lab.atEpisodeBoundary()) this.autosave.save();
      return Math.max(...trained);
    };
    // DQN does a gradient step per environment step: smaller chunks keep it within the budget.
    const chunk = this.learners.includes('dqn') ? 16 : 512;
    return advanceWithin(request, chunk, run, () => this.frame());
  }

  frame() {
    const lab = this.lab;
    const learners = {};
    const events = [];
    for (const l of this.learners) {
      const sent = this.sent[l];
      const history = lab.historySince(sent.history, l);
      const evals = lab.evaluationsSince(sent.evals, l);
      // The history keeps only the newest 100,000 episodes: count from the last one sent, whose
      // number (episodes count from 1) is the 0-based index of the next.
      if (history.length) sent.history = lastRecord(history, this.layout.history).episode;
      sent.evals += evals.length / this.layout.evaluation.length;
      const episodes = readRecords(history, this.layout.history).map(({ episode, length, steps, reward, epsilon }) =>
        ({ type: 'episode', detail: { learner: l, episode, length, steps, reward, epsilon } }));
      events.push(...newEvents(episodes, this.eventsAfter[l]));
      // `note`: how long it has trained and on what, as the leaderboard's note says it.
      learners[l] = { history, evals, episodes: lab.episodes(l), epsilon: lab.epsilon(l), q: lab.qValues(l), note: lab.budgetNote(l) };
    }
    return {
      boards: lab.boards(),
      raceSeed: lab.raceSeed(),
      standings: lab.raceStandings(),
      learners,
      events,
      saved: this.autosave.status(),
    };
  }

  command(name, args) {
    const lab = this.lab;
    switch (name) {
      case 'raceStep':
        return lab.raceStep(args.ticks ?? 1);
      case 'raceReset':
        lab.raceReset(args.seed ?? undefined);
        return null;
      case 'leaderboardStart':
        lab.leaderboardStart(args.config ?? {});
        return this.leaderboardView(false);
      case 'leaderboardPlay': {
        // One game per entrant at a time until the budget is spent, then report progress.
        const t0 = performance.now();
        let done = false;
        while (!done && performance.now() - t0 < (args.budgetMs ?? 50)) done = lab.leaderboardPlay(1);
        return this.leaderboardView(done);
      }
      case 'historyCsv':
        return this.historyCsv();
      case 'exportJson':
        return lab.exportJson(args.learner ?? 'tabular-q');
      case 'exportC':
        return lab.exportC(args.learner ?? 'tabular-q', args.choice);
      case 'exportOnnx':
        return lab.exportOnnx(args.learner ?? 'dqn');
      case 'importJson':
        lab.importJson(args.json, args.learner ?? 'tabular-q');
        return null;
      case 'forgetSaved':
        return this.autosave.forget().then(() => null);
      case 'savedStatus':
        return this.autosave.settled();
      default:
        throw new Error(`unknown snake-game command '${name}'`);
    }
  }

  // Each learner's kept episodes (the newest 100,000) and its greedy evaluations.
  historyCsv() {
    return this.learners.flatMap((l) => [
      { file: `snake-${l}-episodes.csv`, csv: recordsToCsv(readRecords(this.lab.historySince(0, l), this.layout.history)) },
      { file: `snake-${l}-evaluations.csv`, csv: recordsToCsv(readRecords(this.lab.evaluationsSince(0, l), this.layout.evaluation)) },
    ]);
  }

  leaderboardView(done) {
    const board = this.lab.leaderboard();
    return { done, ...board, markdown: done ? this.lab.leaderboardMarkdown() : '' };
  }
}
