// The one task adapter for every lab Rust runs for the page (the wasm `TaskLab`): the worker's
// Task contract (protocol.js) over it. What a lab does, its clock, chunk, frames, events and
// commands, is Rust's; this module only paces requests within the time slice, saves and
// restores, runs a sliced command (the Snake game's leaderboard) in pieces until its time
// budget is spent, and answers the commands every lab has (`historyCsv`, `forgetSaved`,
// `savedStatus`), and keeps a game played by hand beside the lab (`playStart`, `playMove`:
// play-env.js, the package's Env).
//
// With `store` in the config the lab is saved into IndexedDB every few seconds while it trains,
// where Rust says a snapshot can be taken, and soon after a command that changes saved state;
// `restore: true` continues the saved lab instead of starting one.

import { Autosave, createSaved, withoutSave } from './autosave.js';
import { advanceWithin } from './time-slice.js';
import { recordsToCsv } from './csv.js';
import { createStudentTask } from './student.js';
import { HandGame } from './play-env.js';

let created = 0; // labs made by this worker: tells the view a reset took effect (`info.id`)

// `config.agent` (a module URL) runs the student's own agent instead of the lab's learner; it is
// not saved (its state lives in its own module). The one place a student run branches off.
export function create(wasm, config, task) {
  if (config?.agent) return createStudentTask(wasm, task, withoutSave(config));
  return createSaved(config, (rest, store, saves) => new LabTask(wasm, task, rest, store, saves));
}

class LabTask {
  constructor(wasm, task, config, store = null, saves = []) {
    this.wasm = wasm;
    // The saved value is the snapshot with the lab's page state beside it (`savedState`; its
    // `totalSteps`, where the lab counts them, names the save in its status).
    this.autosave = new Autosave(store, () => {
      const state = this.lab.savedState();
      return { value: { task, ...state, snapshot: this.lab.snapshot() }, totalSteps: state.totalSteps ?? null };
    });
    const { lab, error } = this.autosave.restore(saves, task, ({ task: _task, snapshot, ...state }) => wasm.TaskLab.restore(task, snapshot, state));
    [this.restored, this.restoreError] = [lab !== null, error];
    this.lab = lab ?? new wasm.TaskLab(task, config);
    // What does not change while the lab lives (info() itself is rebuilt for every reply).
    const { clock, commands } = this.lab.info();
    this.chunk = clock.chunk;
    this.commands = new Map(commands.map((c) => [c.name, c]));
    this.id = ++created;
  }

  info() {
    return { ...this.lab.info(), id: this.id, version: this.wasm.version(), restored: this.restored, restoreError: this.restoreError };
  }

  // Runs `steps` page steps (Infinity = as fast as it goes) within the time slice, saving
  // between chunks where the lab can be saved. When a save is due the lab runs the same steps
  // but stops where it can be saved (`advanceToSave`); the write goes on while it runs on.
  advance(request) {
    const [greedy, fast] = [!!request.greedy, request.steps === Infinity];
    const run = (n) => {
      const due = this.autosave.due();
      const steps = due ? this.lab.advanceToSave(n, greedy, fast) : this.lab.advance(n, greedy, fast);
      if (due && this.lab.canSnapshot()) this.autosave.save();
      return steps;
    };
    return advanceWithin(request, this.chunk, run, () => this.frame());
  }

  frame() {
    return { ...this.lab.frame(), saved: this.autosave.status() };
  }

  command(name, args) {
    switch (name) {
      case 'historyCsv':
        return this.lab.historyFiles().map(({ file, records }) => ({ file, csv: recordsToCsv(records) }));
      case 'forgetSaved':
        return this.autosave.forget().then(() => null);
      case 'savedStatus':
        return this.autosave.settled();
      // A game played by hand beside the lab (tasks/play.js), in the package's Env.
      case 'playStart':
        return (this.hand ??= new HandGame(this.wasm)).start(args);
      case 'playMove':
        if (!this.hand) throw new Error('playMove: no game: run playStart first');
        return this.hand.move(args);
      default: {
        const spec = this.commands.get(name);
        const result = spec?.sliced ? this.sliced(name, args) : this.lab.command(name, args);
        if (spec?.saves) this.autosave.soon();
        return result;
      }
    }
  }

  // A sliced command does a piece of its work per call and says when it is `done`: it runs
  // again until it is, or until `sliceMs` (default 50) is spent, so the page stays responsive.
  sliced(name, { sliceMs = 50, ...args } = {}) {
    const t0 = performance.now();
    let result;
    do result = this.lab.command(name, args);
    while (!result.done && performance.now() - t0 < sliceMs);
    return result;
  }
}
