// Worker side of the maze task: wraps the wasm MazeLab and shapes its state into frames.

import { advanceWithin } from '../budget.js';
import { withDefaults } from '../config.js';
import { createStudentTask } from './student.js';
import { readRecords } from '../layout.js';

// A finished training episode's events (events.js): `episode`, and `goal` if it reached the exit.
export function episodeEvents({ episode, steps, reward, reached_goal: reached, epsilon }) {
  const finished = { type: 'episode', detail: { episode, steps, reward, reachedGoal: reached === 1, epsilon } };
  return reached === 1 ? [finished, { type: 'goal', detail: { episode, steps } }] : [finished];
}

// `config.agent` (a module URL) runs the student's own agent instead of the lab's Q-learner.
export function create(wasm, config) {
  return config?.agent ? createStudentTask(wasm, config) : new MazeTask(wasm, config);
}

class MazeTask {
  constructor(wasm, config) {
    this.wasm = wasm;
    this.defaults = wasm.MazeLab.defaultConfig();
    this.lab = new wasm.MazeLab(withDefaults(this.defaults, config));
    // The pose's and history's record layouts, from the lab's class (the one source of their fields).
    this.layout = wasm.MazeLab.layout();
    this.sentEpisodes = 0;
    this.lastGreedy = null;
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
    };
  }

  // Runs `steps` steps (Infinity = as many as fit) within the time budget.
  advance(request) {
    const run = (n) => {
      const result = this.lab.advance(n, !!request.greedy);
      if (result.greedy_episode) this.lastGreedy = result.greedy_episode;
      return result.steps;
    };
    return advanceWithin(request, 256, run, () => this.frame());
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
      events: readRecords(history, this.layout.history).flatMap(episodeEvents),
    };
  }

  command(name, args) {
    const lab = this.lab;
    switch (name) {
      case 'toggleWall':
        lab.toggleWall(args.row, args.col);
        return null;
      case 'exportJson':
        return lab.exportJson();
      case 'exportC':
        return lab.exportC();
      case 'importJson':
        lab.importJson(args.json);
        return null;
      case 'deployPhysics':
        return lab.deployPhysics(args.maxActions ?? 300);
      case 'greedyStepsToGoal':
        return lab.greedyStepsToGoal() ?? null;
      default:
        throw new Error(`unknown maze command '${name}'`);
    }
  }
}
