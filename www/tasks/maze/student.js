// The maze task with the student's own agent (<snake-lab task="maze" agent="./my-agent.js">):
// the same maze, built from the same effective config as the lab's (a MazeLab supplies the maze,
// shortest route and layouts), stepped through the wasm `Env`, in frames the maze view draws.

import { advanceWithin } from '../budget.js';
import { withDefaults } from '../config.js';
import { readRecords, toRecord } from '../layout.js';
import { loadAgent, ownLearnerOnly, StudentRun } from '../student.js';
import { episodeEvents } from './episode-events.js';

export async function createStudentTask(wasm, { agent: url, ...config }) {
  const defaults = wasm.MazeLab.defaultConfig();
  // Only for what the view shows around the run (maze, shortest route, labels); never stepped.
  const lab = new wasm.MazeLab(withDefaults(defaults, config));
  const effective = lab.config();
  const env = new wasm.Env('maze', { maze: effective.maze, env: effective.env, max_steps: effective.max_steps });
  return new StudentMazeTask(wasm, lab, env, defaults, url, await loadAgent(url));
}

class StudentMazeTask {
  constructor(wasm, lab, env, defaults, url, agent) {
    this.wasm = wasm;
    this.lab = lab;
    this.env = env;
    this.defaults = defaults;
    this.url = url;
    this.agent = agent;
    this.layout = wasm.MazeLab.layout();
    this.config = lab.config();
    this.maze = lab.maze();
    this.shape = [env.observationSpace.n, env.actionSpace.n];
    this.episodes = []; // finished training episodes not yet sent, as history records
    this.trained = 0;
    this.trail = [];
    this.lastGreedy = null;
    this.run = new StudentRun(agent, env, this.config.seed, (e) => this.finished(e));
  }

  info() {
    return {
      maze: this.maze,
      config: { ...this.config, agent: this.url },
      defaults: this.defaults,
      layout: this.layout,
      shape: this.shape,
      actionLabels: this.lab.actionLabels(),
      shortest: this.lab.shortest(),
      agent: this.url,
      version: this.wasm.version(),
    };
  }

  finished({ steps, reward, terminated, truncated, greedy }) {
    if (greedy) {
      this.lastGreedy = { steps, total_reward: reward, terminated, truncated };
      return;
    }
    this.trained++;
    const record = { episode: this.trained, steps, reward, reached_goal: terminated ? 1 : 0, epsilon: this.agent.epsilon() };
    this.episodes.push(...toRecord(record, this.layout.history));
  }

  advance(request) {
    const greedy = !!request.greedy;
    const cols = this.maze.grid[0].length;
    const run = (n) => {
      let done = 0;
      while (done < n) {
        if (this.run.obs === null || this.run.greedy !== greedy) this.trail = [];
        done += this.run.run(1, greedy);
        const [row, col] = this.env.render();
        if (this.run.obs === null) this.trail = [];
        else this.trail.push(row * cols + col);
      }
      return done;
    };
    return advanceWithin(request, 64, run, () => this.frame());
  }

  frame() {
    const [row, col, heading] = this.env.render();
    const f = this.layout.pose.fields;
    const pose = new Float32Array(this.layout.pose.length);
    Object.assign(pose, {
      [f.row]: row, [f.col]: col, [f.heading]: heading, [f.steps]: this.run.steps, [f.reward]: this.run.reward,
      [f.epsilon]: this.agent.epsilon(), [f.watching]: this.run.greedy ? 1 : 0, [f.episodes]: this.trained,
    });
    const [states, actions] = this.shape;
    const values = this.agent.values();
    const qTable = values?.length === states * actions ? Float64Array.from(values) : new Float64Array(states * actions);
    const history = Float64Array.from(this.episodes);
    this.episodes = [];
    const [startRow, startCol] = this.maze.start;
    const trail = Uint16Array.from([startRow * this.maze.grid[0].length + startCol, ...this.trail]);
    const events = readRecords(history, this.layout.history).flatMap(episodeEvents);
    return { pose, trail, qTable, history, lastGreedy: this.lastGreedy, events };
  }

  command(name) {
    throw ownLearnerOnly(name, this.url);
  }
}
