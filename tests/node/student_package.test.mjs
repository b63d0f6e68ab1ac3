// A student's JS agent through the npm package's StudentLab, as the page's workers run it
// (www/tasks/student.js): its Snake evaluations play the Rust learners' evaluation seeds
// (1,000,000 + i, apart from training), the frames keep the shapes the views draw, and a bug
// in the agent is a readable Error of kind "agent" naming the function, never a trap.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as wasm from '../../pkg/node.js';
import { createStudentTask } from '../../www/tasks/student.js';
import { readRecord, readRecords } from '../../www/tasks/layout.js';
import { act as greedyAct } from '../../www/agents/snake-greedy.js';

const agentUrl = (file) => new URL(`../../www/agents/${file}`, import.meta.url).href;
// The Rust learners' evaluation seeds (`snake_learner::EVAL_SEED`).
const EVAL_SEED = 1_000_000;

// Mean, min and max length and mean steps of the greedy player's games on `seeds`, played on
// the package's own Snake `Env` (the seed stream a Rust learner's evaluation uses).
function replay(seeds, map) {
  const env = new wasm.Env('snake', { map });
  const header = env.renderLayout().board;
  const games = seeds.map((seed) => {
    let { obs } = env.reset({ seed });
    for (let steps = 1; ; steps++) {
      const step = env.step(greedyAct(obs));
      if (step.terminated || step.truncated) return { length: readRecord(env.render(), 0, header).length, steps };
      obs = step.obs;
    }
  });
  const lengths = games.map((g) => g.length);
  const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;
  return { length_mean: mean(lengths), length_min: Math.min(...lengths), length_max: Math.max(...lengths), steps_mean: mean(games.map((g) => g.steps)) };
}

test("a JS agent's Snake evaluations play the Rust learners' evaluation seeds", async () => {
  const games = 8;
  const config = { agent: agentUrl('snake-greedy.js'), seed: 7, eval_every: 3, eval_games: games, map: { board: { rows: 8, cols: 8 } } };
  const task = await createStudentTask(wasm, 'snake-game', config);
  const info = task.info();
  const evals = [];
  while (evals.length < 2) {
    const frame = task.advance({ steps: 50, sliceMs: 60000 });
    evals.push(...readRecords(frame.learners['snake-greedy.js'].evals, info.layout.evaluation));
  }
  const seeds = Array.from({ length: games }, (_, i) => EVAL_SEED + i);
  const expected = replay(seeds, config.map);
  // The first before any training, the next after `eval_every` training games: the same
  // games both times, since the greedy player does not learn.
  assert.deepEqual(evals.map((e) => e.episode), [0, 3]);
  for (const e of evals) {
    const { length_mean, length_min, length_max, steps_mean } = e;
    assert.deepEqual({ length_mean, length_min, length_max, steps_mean }, expected);
  }
  // The training seed's stream (what the JS student runner used to evaluate on) plays other games.
  assert.notDeepEqual(replay(seeds.map((s) => s - EVAL_SEED + config.seed), config.map), expected);
});

test("a student maze lab's info and frames keep the shapes the maze view draws", async () => {
  const task = await createStudentTask(wasm, 'maze', { agent: agentUrl('maze-q-learning.js'), seed: 1 });
  const info = task.info();
  assert.deepEqual(Object.keys(info).sort(), ['actionLabels', 'agent', 'config', 'defaults', 'id', 'layout', 'maze', 'shape', 'shortest', 'version']);
  assert.equal(info.config.agent, agentUrl('maze-q-learning.js'));
  const frame = task.advance({ steps: 5000, sliceMs: 60000 });
  assert.equal(frame.stepsDone, 5000);
  assert.ok(frame.pose instanceof Float32Array && frame.pose.length === info.layout.pose.length);
  assert.ok(frame.trail instanceof Uint16Array);
  const [row, col] = info.maze.start;
  assert.equal(frame.trail[0], row * info.maze.grid[0].length + col, 'the trail starts at the start cell');
  assert.ok(frame.qTable instanceof Float64Array && frame.qTable.length === info.shape[0] * info.shape[1]);
  assert.ok(frame.qTable.some((v) => v !== 0), "the agent's values() reach the Q-table view");
  const episodes = readRecords(frame.history, info.layout.history);
  assert.ok(episodes.length > 0);
  assert.deepEqual(episodes.map((e) => e.episode), episodes.map((_, i) => i + 1));
  assert.equal(frame.events.filter((e) => e.type === 'episode').length, episodes.length);
  assert.equal(readRecord(frame.pose, 0, info.layout.pose).episodes, episodes.length);
  assert.equal(task.frame().history.length, 0, 'records are sent once');
});

test("a bug in the agent is an Error of kind 'agent' naming the function, and the lab lives on", () => {
  const refusal = (call) => {
    try {
      call();
    } catch (e) {
      return { kind: e.kind, message: e.message };
    }
    return assert.fail('the call returned');
  };
  const bad = new wasm.StudentLab('maze', {}, { name: 'bad.js', act: () => 7 });
  const refused = refusal(() => bad.advance(1, false));
  assert.equal(refused.kind, 'agent');
  assert.match(refused.message, /your agent's act\(\) returned 7, which is refused: an action must be an integer in \[0, 2\]/);
  const throwing = new wasm.StudentLab('crawler', { budget: 10 }, { name: 't.js', act: () => { throw new Error('boom'); } });
  assert.deepEqual(refusal(() => throwing.advance(1, false)), { kind: 'agent', message: 'boom' });
  assert.equal(throwing.advance(0, false), 0, 'the lab still answers');
  assert.match(refusal(() => new wasm.StudentLab('maze', {}, { name: 'x.js' })).message, /must export a function act/);
  assert.equal(refusal(() => new wasm.StudentLab('pendulum', {}, { act() {} })).kind, 'argument');
  assert.match(refusal(() => bad.command('exportJson', {})).message, /'exportJson' works on the lab's own learner, not on your agent \(bad\.js\)/);
});

test("the light-snake, crawler and Snake-game student frames keep the fields their views read", async () => {
  const keys = (o) => Object.keys(o).sort();
  const light = await createStudentTask(wasm, 'light-snake', { agent: agentUrl('light-follower.js'), trial_seconds: 5 });
  const lightInfo = light.info();
  const lf = light.advance({ steps: 5 * lightInfo.stepsPerDecision, sliceMs: 60000 });
  assert.deepEqual(keys(lf), ['arena', 'elapsedMs', 'events', 'frozen', 'graphs', 'history', 'mode', 'pose', 'qTable', 'reward', 'stepsDone']);
  assert.equal(lf.history.length, 2, 'two 2-decision trials');
  assert.deepEqual(keys(lf.history[0]), ['arena', 'decisions', 'end', 'epsilon', 'mode', 'reward_preset', 'seconds', 'total_reward', 'trial']);
  assert.equal(lf.graphs.empty.visits.reduce((a, b) => a + b, 0), 5, 'one graph count per decision');
  assert.equal(light.frame().graphs, undefined, 'unchanged graphs are not sent again');

  const crawler = await createStudentTask(wasm, 'crawler', { agent: agentUrl('crawler-gait.js'), budget: 12, max_steps: 5 });
  assert.equal(crawler.info().stepSeconds, 0.5);
  const cf = crawler.advance({ steps: 20, sliceMs: 60000 });
  assert.deepEqual(keys(cf), ['action', 'budget', 'distance', 'elapsedMs', 'episodeReturn', 'episodeSteps', 'events', 'history', 'learner', 'mode', 'pose', 'stepsDone', 'totalSteps', 'watching']);
  assert.deepEqual([cf.totalSteps, cf.mode, cf.history.map((e) => e.end_step)], [12, 'greedy', [5, 10]]);
  assert.deepEqual(keys(cf.history[0]), ['distance', 'end_step', 'episode', 'reward', 'steps', 'terminated']);
  assert.equal(crawler.command('trace', { steps: 3 }).steps, 3);

  const snake = await createStudentTask(wasm, 'snake-game', { agent: agentUrl('snake-q-learning.js'), eval_every: 0 });
  const sf = snake.advance({ steps: 300, sliceMs: 60000 });
  // One tick: a snake that starts mid-board is still racing after it (the agent explores with
  // Math.random, so a longer race may have ended, leaving no race state to show values for).
  snake.command('raceStep', { ticks: 1 });
  const race = snake.frame();
  assert.deepEqual(keys(sf), ['boards', 'elapsedMs', 'events', 'learners', 'raceSeed', 'standings', 'stepsDone']);
  assert.deepEqual(keys(sf.learners['snake-q-learning.js']), ['episodes', 'epsilon', 'evals', 'history', 'q']);
  assert.equal(race.learners['snake-q-learning.js'].q.length, snake.info().layout.q_view.length, 'the race state and its values');
});
