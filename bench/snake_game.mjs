// The bench_snake_game workloads through the wasm package under node: game steps/s, planner
// decisions/s, tabular and DQN training steps/s, and the time until the greedy tabular agent's mean
// length reaches 20 on 10×10 (evaluations included).
// node bench/snake_game.mjs   (after scripts/build-pkg.sh)
import { SnakeGameLab } from '../pkg/node.js';

const lab = (side, racer, seed, evalEvery) =>
  new SnakeGameLab({ map: { board: { rows: side, cols: side } }, racers: [racer], seed, eval_every: evalEvery, eval_games: 100 });

const median = (v) => v.sort((a, b) => a - b)[v.length >> 1];
const emit = (bench, value) => console.log(JSON.stringify({ bench, target: 'wasm-node', value: Number(value.toFixed(2)) }));

// Race ticks per second for one racer, in calls of 20,000 ticks (a page frame is far fewer; the
// facade's per-call cost is measured separately by the maze benchmark).
function raceRate(side, racer, ticks) {
  const rates = [];
  for (let round = 0; round < 6; round++) {
    const l = lab(side, racer, round, 0);
    const t0 = performance.now();
    for (let done = 0; done < ticks; done += 20000) l.raceStep(20000);
    if (round > 0) rates.push(ticks / ((performance.now() - t0) / 1000));
    l.free();
  }
  return median(rates);
}

// V8 needs a few seconds before its code is at full speed.
const warmEnd = performance.now() + 3000;
while (performance.now() < warmEnd) {
  const l = lab(8, 'flood-fill', 0, 0);
  l.raceStep(20000);
  l.train(20000);
  l.free();
}

emit('snake game steps/s (10x10, random actions)', raceRate(10, 'random', 2_000_000));
for (const planner of ['hamiltonian', 'flood-fill', 'bfs', 'a-star', 'dfs', 'wall-follower']) {
  emit(`snake ${planner} decisions/s (8x8)`, raceRate(8, planner, planner === 'flood-fill' ? 100_000 : 400_000));
}

const rates = [];
for (let seed = 0; seed < 5; seed++) {
  const l = lab(10, 'tabular-q', seed, 0);
  const t0 = performance.now();
  for (let done = 0; done < 2_000_000; done += 20000) l.train(20000);
  rates.push(2_000_000 / ((performance.now() - t0) / 1000));
  l.free();
}
emit('snake tabular-q training steps/s (10x10)', median(rates));

for (const features of SnakeGameLab.dqnFeatures()) {
  const dqnRates = [];
  for (let seed = 0; seed < 3; seed++) {
    const l = new SnakeGameLab({ map: { board: { rows: 8, cols: 8 } }, racers: ['dqn'], seed, eval_every: 0, dqn_features: features });
    l.train(1000, 'dqn');
    const t0 = performance.now();
    for (let done = 0; done < 10000; done += 1000) l.train(1000, 'dqn');
    dqnRates.push(10000 / ((performance.now() - t0) / 1000));
    l.free();
  }
  emit(`snake dqn (${features}) training steps/s (8x8)`, median(dqnRates));
}

const ms = [];
const episodes = [];
for (let seed = 0; seed < 5; seed++) {
  const l = lab(10, 'tabular-q', seed, 100);
  const t0 = performance.now();
  // Evaluation rows: [episode, steps_trained, mean length, std, min, max, mean steps].
  const reached = () => {
    const rows = l.evaluationsSince(0);
    for (let i = 0; i < rows.length; i += 7) if (rows[i + 2] >= 20) return rows[i];
    return undefined;
  };
  while (reached() === undefined && l.episodes() < 20000) l.train(10000);
  ms.push(performance.now() - t0);
  episodes.push(reached() ?? NaN);
  l.free();
}
emit('snake tabular-q ms to mean length 20 (10x10)', median(ms));
emit('snake tabular-q episodes to mean length 20 (10x10)', median(episodes));
