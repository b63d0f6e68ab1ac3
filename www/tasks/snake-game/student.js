// The Snake game with the student's own agent (<snake-lab task="snake-game" agent="./my-agent.js">):
// the same board or endless map, from the same effective config as the lab's (a SnakeGameLab,
// never stepped, resolves it and names the records' fields), played through the wasm `Env` in
// frames the Snake-game view draws. As with the lab's learners, the element's clock trains the
// agent (with `learn`) and the race board plays it greedily at the race's own speed; every
// `eval_every` training games (and once before the first) it plays `eval_games` greedy games on
// the same seeds, so its evaluations compare with its untrained self.

import { advanceWithin } from '../budget.js';
import { withDefaults } from '../config.js';
import { readRecord, readRecords, toRecord } from '../layout.js';
import { agentName, loadAgent, ownLearnerOnly, StudentRun } from '../student.js';

export async function createStudentTask(wasm, { agent: url, ...config }, id) {
  // The lab's racers never play here (the agent does), so one that fits any map stands in.
  const lab = new wasm.SnakeGameLab(withDefaults(wasm.SnakeGameLab.defaultConfig(), { ...config, racers: ['random'] }));
  const effective = lab.config();
  const makeEnv = () => new wasm.Env('snake', { map: effective.map });
  return new StudentSnakeTask(wasm, lab, makeEnv, url, await loadAgent(url), id);
}

// Mean, spread and range of `values`, as the lab's `Spread`.
function spread(values) {
  const mean = values.reduce((a, b) => a + b, 0) / values.length;
  const std = Math.sqrt(values.reduce((a, v) => a + (v - mean) ** 2, 0) / values.length);
  return { mean, std, min: Math.min(...values), max: Math.max(...values) };
}

class StudentSnakeTask {
  constructor(wasm, lab, makeEnv, url, agent, id) {
    this.wasm = wasm;
    this.id = id;
    this.url = url;
    this.agent = agent;
    this.name = agentName(url);
    const { racers: _racers, ...config } = lab.config();
    this.config = config;
    this.actionLabels = lab.actionLabels();
    this.layout = wasm.SnakeGameLab.layout();
    this.makeEnv = makeEnv;
    this.trainEnv = makeEnv();
    this.training = new StudentRun(agent, this.trainEnv, this.config.seed, (e) => this.trained(e));
    this.episodes = 0;
    this.stepsTrained = 0;
    this.history = []; // records not yet sent
    this.evals = [];
    this.evaluation = null; // the greedy evaluation in progress
    this.evaluated = -1; // the training game count of the last evaluation started
    this.raceEnv = makeEnv();
    this.raceGames = [];
    this.newRound(this.config.seed);
  }

  info() {
    return {
      id: this.id,
      config: { ...this.config, agent: this.url },
      layout: this.layout,
      racers: [this.name],
      learners: [this.name],
      actionLabels: this.actionLabels,
      dqnFeatures: this.wasm.SnakeGameLab.dqnFeatures(),
      agent: this.url,
      version: this.wasm.version(),
    };
  }

  // The board `env` shows now, by the lab's board layout.
  board(env) {
    return readRecord(env.render(), 0, this.layout.board);
  }

  trained({ steps, reward }) {
    this.episodes++;
    const { length, end } = this.board(this.trainEnv);
    this.history.push(...toRecord({ episode: this.episodes, length, steps, reward, epsilon: this.agent.epsilon(), end }, this.layout.history));
  }

  // Starts a greedy evaluation when one is due: before the first training game and every
  // `eval_every` games after it, always on the same seeds.
  evaluationDue() {
    const every = this.config.eval_every;
    if (this.evaluation || this.evaluated === this.episodes) return false;
    return this.episodes === 0 || (every > 0 && this.episodes % every === 0);
  }

  startEvaluation() {
    this.evaluated = this.episodes;
    const games = [];
    const env = this.makeEnv();
    const run = new StudentRun(this.agent, env, this.config.seed, ({ steps }) => games.push({ length: this.board(env).length, steps }));
    this.evaluation = { run, games };
  }

  // Plays up to `n` steps of the running evaluation; records it once its games are played.
  evaluate(n) {
    const { run, games } = this.evaluation;
    run.run(n, true);
    if (games.length < this.config.eval_games) return;
    const length = spread(games.map((g) => g.length));
    const steps = spread(games.map((g) => g.steps));
    this.evals.push(...toRecord({
      episode: this.episodes, steps_trained: this.stepsTrained, length_mean: length.mean, length_std: length.std,
      length_min: length.min, length_max: length.max, steps_mean: steps.mean,
    }, this.layout.evaluation));
    this.evaluation = null;
  }

  // `steps` training steps (Infinity = as many as fit in the budget); a due evaluation first.
  advance(request) {
    const run = (n) => {
      if (this.evaluationDue()) this.startEvaluation();
      if (this.evaluation) {
        this.evaluate(64);
        return 0;
      }
      this.training.run(1, false);
      this.stepsTrained++;
      return 1;
    };
    return advanceWithin(request, 1, run, () => this.frame());
  }

  frame() {
    const history = Float64Array.from(this.history);
    const evals = Float64Array.from(this.evals);
    this.history = [];
    this.evals = [];
    const events = readRecords(history, this.layout.history).map(({ episode, length, steps, reward, epsilon }) =>
      ({ type: 'episode', detail: { learner: this.name, episode, length, steps, reward, epsilon } }));
    return {
      boards: this.raceEnv.render(),
      raceSeed: this.raceSeed,
      standings: this.standings(),
      learners: { [this.name]: { history, evals, episodes: this.episodes, epsilon: this.agent.epsilon(), q: this.qView() } },
      events,
    };
  }

  // The agent's values (a `values()` export of 2048 × 3) in the race board's state, as the
  // lab's `qValues()`; empty when it has none.
  qView() {
    const values = this.agent.values();
    const state = this.race.obs;
    if (values?.length !== 2048 * 3 || state === null) return new Float64Array(0);
    const q = [0, 1, 2].map((a) => values[state * 3 + a]);
    const greedy = q.indexOf(Math.max(...q));
    return Float64Array.from(toRecord({ state, q_straight: q[0], q_left: q[1], q_right: q[2], greedy }, this.layout.q_view));
  }

  // A race round on `seed`: the agent plays greedily, without learning.
  newRound(seed) {
    this.raceSeed = seed;
    this.race = new StudentRun(this.agent, this.raceEnv, seed, (e) => this.roundOver(e));
    this.roundDone = false;
  }

  roundOver({ steps }) {
    const { length, end } = this.board(this.raceEnv);
    this.raceGames.push({ length, steps, end });
    this.roundDone = true;
  }

  standings() {
    const games = this.raceGames;
    if (!games.length) return [];
    return [{ name: this.name, games: games.length, length: spread(games.map((g) => g.length)), steps: spread(games.map((g) => g.steps)), won: games.filter((g) => g.end === 1).length }];
  }

  command(name, args) {
    switch (name) {
      case 'raceStep':
        for (let t = 0; t < (args.ticks ?? 1); t++) {
          // A finished round's board stays up for one tick, then the next round (seed + 1) starts.
          if (this.roundDone) this.newRound(this.raceSeed + 1);
          else this.race.run(1, true);
        }
        return null;
      case 'raceReset':
        this.newRound(args.seed ?? this.raceSeed);
        return null;
      default:
        throw ownLearnerOnly(name, this.url);
    }
  }
}
