// The light snake with the student's own agent (<snake-lab task="light-snake" agent="./my-agent.js">):
// the same snake and arena, from the same effective config as the lab's (a LightSnakeLab, never
// stepped, resolves it and names the table's rows and the pose's fields), stepped one 2.5 s
// decision at a time through the wasm `Env`, in frames the light-snake view draws. The Env runs
// whole decisions, so the top view shows the snake at decision instants.

import { advanceWithin } from '../budget.js';
import { withDefaults } from '../config.js';
import { readRecord } from '../layout.js';
import { loadAgent, ownLearnerOnly, StudentRun } from '../student.js';
import { STEP_SECONDS } from './settings.js';
import { trialEvent } from './trial-event.js';

export async function createStudentTask(wasm, { agent: url, ...config }) {
  const defaults = wasm.LightSnakeLab.defaultConfig();
  const lab = new wasm.LightSnakeLab(withDefaults(defaults, config));
  const effective = lab.config();
  const env = new wasm.Env('light-snake', { env: effective.env, max_steps: Math.round(effective.trial_seconds / effective.env.decision_seconds) });
  return new StudentLightSnakeTask(wasm, lab, env, defaults, url, await loadAgent(url));
}

class StudentLightSnakeTask {
  constructor(wasm, lab, env, defaults, url, agent) {
    this.wasm = wasm;
    this.env = env;
    this.url = url;
    this.agent = agent;
    this.config = lab.config();
    this.layout = wasm.LightSnakeLab.layout();
    this.static = {
      defaults,
      shape: Array.from(lab.tableShape()),
      actionLabels: lab.actionLabels(),
      graphNodes: lab.graphNodes(),
    };
    // One decision is this many steps of the page's clock; `credit` holds the clock's steps not
    // yet worth a whole decision.
    this.stepsPerDecision = Math.round(this.config.env.decision_seconds / STEP_SECONDS);
    this.credit = 0;
    this.trials = [];
    this.trialCount = 0;
    this.mode = 'train';
    this.run = new StudentRun(agent, env, this.config.seed, (e) => this.finished(e));
    this.clearGraphs();
  }

  // The state graphs' counts, as the lab's: per decision, its from-node's visit and the
  // (from, to) transition; the agent runs in one arena, so the other's graph stays empty.
  clearGraphs() {
    const n = this.static.graphNodes;
    const empty = () => ({ visits: new Array(n).fill(0), transitions: new Array(n * n).fill(0) });
    this.graphs = { empty: empty(), pegs: empty() };
    this.graphsChanged = true;
  }

  // The graph node the snake is in: its state, or the out-of-view node.
  node() {
    const { state } = readRecord(this.env.render(), 0, this.layout.header);
    return state < 0 ? this.layout.out_of_view : state;
  }

  decide(greedy) {
    if (this.run.obs === null || this.run.greedy !== greedy) this.run.startEpisode(greedy);
    const from = this.node();
    this.run.run(1, greedy);
    const graph = this.graphs[this.config.env.arena];
    graph.visits[from]++;
    graph.transitions[from * this.static.graphNodes + this.node()]++;
    this.graphsChanged = true;
  }

  info() {
    return {
      ...this.static,
      config: { ...this.config, agent: this.url },
      layout: this.layout,
      stepsPerDecision: this.stepsPerDecision,
      agent: this.url,
      version: this.wasm.version(),
    };
  }

  // The trial record the lab's history holds (`TrialRecord`), from the pose the trial ended in.
  finished({ steps, reward, terminated, greedy }) {
    const header = readRecord(this.env.render(), 0, this.layout.header);
    const end = !terminated ? 'time-limit' : header.state < 0 ? 'out-of-view' : reward > 0 && this.config.env.reward === 'approach-the-light' ? 'reached-light' : 'penalty';
    this.trialCount++;
    this.trials.push({
      trial: this.trialCount, mode: greedy ? 'greedy' : 'train', arena: this.config.env.arena, reward_preset: this.config.env.reward,
      decisions: steps, total_reward: reward, seconds: header.time, end, epsilon: this.agent.epsilon(),
    });
  }

  advance(request) {
    const greedy = !!request.greedy;
    this.mode = greedy ? 'greedy' : 'train';
    const run = (n) => {
      this.credit += n;
      while (this.credit >= this.stepsPerDecision) {
        this.credit -= this.stepsPerDecision;
        this.decide(greedy);
      }
      return n;
    };
    return advanceWithin(request, this.stepsPerDecision, run, () => this.frame());
  }

  frame() {
    const [states, actions] = this.static.shape;
    const values = this.agent.values();
    const history = this.trials;
    this.trials = [];
    const frame = {
      pose: this.env.render(),
      qTable: values?.length === states * actions ? Float64Array.from(values) : new Float64Array(states * actions),
      history,
      arena: this.config.env.arena,
      reward: this.config.env.reward,
      frozen: false,
      mode: this.mode,
      events: history.map(trialEvent),
    };
    if (this.graphsChanged) {
      this.graphsChanged = false;
      // No distance: it needs decisions in both arenas, and the view says so.
      frame.graphs = { nodes: this.static.graphNodes, ...structuredClone(this.graphs), distance: NaN };
    }
    return frame;
  }

  command(name) {
    if (name !== 'clearGraphs') throw ownLearnerOnly(name, this.url);
    this.clearGraphs();
    return null;
  }
}
