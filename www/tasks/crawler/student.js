// The crawler task with the student's own agent (<snake-lab task="crawler" agent="./gait.js">):
// the same crawler, from the same effective config, budget and clock as the lab's (the page's
// crawler lab, never stepped, resolves them), stepped through the wasm `Env`, in frames the
// crawler view draws.

import { advanceWithin } from '../budget.js';
import { loadAgent, ownLearnerOnly, StudentRun } from '../student.js';
import { checkBudget } from './settings.js';

export async function createStudentTask(wasm, { agent: url, ...config }) {
  const probe = new wasm.TaskLab('crawler', config);
  const labInfo = probe.info();
  probe.free();
  const effective = labInfo.config;
  const envConfig = { crawler: effective.crawler, max_steps: effective.max_steps ?? undefined };
  const agent = await loadAgent(url);
  return new StudentCrawlerTask(wasm, labInfo, envConfig, url, agent);
}

class StudentCrawlerTask {
  constructor(wasm, labInfo, envConfig, url, agent) {
    this.wasm = wasm;
    this.labInfo = labInfo;
    this.config = labInfo.config;
    this.envConfig = envConfig;
    this.budget = labInfo.budget;
    this.url = url;
    this.agent = agent;
    this.env = new wasm.Env('crawler', envConfig);
    // The lab's layouts name the pose's fields, as for the lab's own learner.
    this.module = labInfo.layout.crawler_module;
    this.history = [];
    this.trained = 0;
    this.totalSteps = 0;
    this.mode = 'train';
    this.action = new Float32Array(labInfo.joints);
    this.run = new StudentRun(agent, this.env, this.config.seed, (e) => this.finished(e));
    this.startX = null;
  }

  // The lab's info (layout, modules, joints, clock, …) for the student's agent.
  info() {
    const { layout, modules, joints, stepSeconds, maxSteps } = this.labInfo;
    return {
      config: { ...this.config, agent: this.url },
      layout,
      budget: this.budget,
      modules,
      joints,
      stepSeconds,
      maxSteps,
      agent: this.url,
      version: this.wasm.version(),
    };
  }

  // Mean module x (the modules weigh the same, so it is the centre of mass's x).
  centreX(pose = this.env.render()) {
    const { fields, length } = this.module;
    let sum = 0;
    for (let i = fields.x; i < pose.length; i += length) sum += pose[i];
    return sum / (pose.length / length);
  }

  distance() {
    return this.startX === null ? 0 : this.centreX() - this.startX;
  }

  finished({ steps, reward, terminated, greedy }) {
    if (!greedy) {
      this.trained++;
      this.history.push({ episode: this.trained, steps, reward, terminated: terminated ? 1 : 0, end_step: this.totalSteps, distance: this.distance() });
    }
  }

  advance(request) {
    const greedy = !!request.greedy || this.totalSteps >= this.budget;
    this.mode = greedy ? 'greedy' : 'train';
    const run = (n) => {
      const room = greedy ? n : Math.min(n, this.budget - this.totalSteps);
      for (let i = 0; i < room; i++) {
        if (this.run.obs === null || this.run.greedy !== greedy) {
          this.run.startEpisode(greedy);
          this.startX = this.centreX();
        }
        this.run.run(1, greedy);
        if (!greedy) this.totalSteps++;
      }
      return Math.max(room, 0);
    };
    return advanceWithin(request, 4, run, () => this.frame());
  }

  frame() {
    const history = this.history;
    this.history = [];
    const last = this.run.lastAction;
    return {
      pose: this.env.render(),
      action: Float32Array.from(last ?? this.action), // a copy: the frame's arrays are transferred
      distance: this.distance(),
      episodeSteps: this.run.steps,
      episodeReturn: this.run.reward,
      watching: this.mode === 'greedy',
      totalSteps: this.totalSteps,
      budget: this.budget,
      mode: this.mode,
      history,
      events: history.map(({ episode, steps, reward, distance }) => ({ type: 'episode', detail: { episode, steps, reward, distance } })),
      learner: null, // no lab learner: the view names the agent instead
    };
  }

  // The greedy agent's first `steps` steps from the start pose (Fig. 4), on an env of its own.
  trace(steps) {
    const env = new this.wasm.Env('crawler', { ...this.envConfig, max_steps: steps });
    let { obs } = env.reset({ seed: this.config.seed });
    const out = { steps: 0, rewards: [], actions: [], angles: [], path: [], poses: [], distance: 0, total_reward: 0 };
    const { fields, length } = this.module;
    const tail = (pose) => [pose[pose.length - length + fields.x], pose[pose.length - length + fields.y]];
    const x0 = this.centreX(env.render());
    out.path.push(...tail(env.render()));
    for (let k = 0; k < steps; k++) {
      const action = this.agent.call('act', obs, { step: k, greedy: true });
      const step = env.step(action);
      out.steps++;
      out.rewards.push(step.reward);
      out.total_reward += step.reward;
      out.actions.push(...Array.from(action));
      out.angles.push(...Array.from(step.obs).slice(0, this.action.length));
      out.path.push(...tail(env.render()));
      obs = step.obs;
      if (step.terminated || step.truncated) break;
    }
    out.distance = this.centreX(env.render()) - x0;
    return out;
  }

  command(name, args) {
    switch (name) {
      case 'trace':
        return this.trace(args.steps ?? 100);
      case 'setBudget':
        this.budget = checkBudget(args.budget);
        return this.budget;
      default:
        throw ownLearnerOnly(name, this.url);
    }
  }
}
