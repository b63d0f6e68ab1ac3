// The generic `TaskLab` through the npm package: built from a task name and config, it gives the
// same frames (field names and typed arrays) and the same run as the task's own class, runs
// named commands and saves and restores; bad arguments throw an Error naming the argument, with
// its `kind` and `field`, and the instance works on.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { DeepLab, LightSnakeLab, MazeLab, SnakeGameLab, TaskLab } from '../../pkg/node.js';
import { STEP_SECONDS as CRAWLER_STEP_SECONDS } from '../../www/tasks/crawler/settings.js';
import { STEP_SECONDS } from '../../www/tasks/light-snake/settings.js';

const CONFIG = { seed: 5, max_steps: 200, env: { encoding: 'position' } };

test('a maze TaskLab runs as a MazeLab of the same config, frame by frame', () => {
  const task = new TaskLab('maze', CONFIG);
  const own = new MazeLab({ ...MazeLab.defaultConfig(), ...CONFIG });
  assert.deepEqual(TaskLab.tasks(), ['maze', 'light-snake', 'crawler', 'snake-game']);
  const info = task.info();
  assert.equal(info.task, 'maze');
  assert.deepEqual(info.clock, { stepSeconds: null, learnerSteps: 1, chunk: 256 });
  assert.deepEqual(info.layout, MazeLab.layout());
  assert.deepEqual(info.maze, own.maze());
  assert.deepEqual(info.actionLabels, own.actionLabels());
  assert.equal(task.advance(3000, false, false), 3000);
  own.advance(3000, false);
  const frame = task.frame();
  assert.ok(frame.pose instanceof Float32Array && frame.trail instanceof Uint16Array);
  assert.ok(frame.qTable instanceof Float64Array && frame.history instanceof Float64Array);
  assert.deepEqual(frame.pose, own.pose());
  assert.deepEqual(frame.trail, Uint16Array.from(own.trail()));
  assert.deepEqual(frame.history, Float64Array.from(own.historySince(0)));
  assert.equal(frame.events.filter((e) => e.type === 'episode').length, frame.history.length / 5);
  assert.deepEqual(task.frame().history, new Float64Array(0), 'each episode is sent once');
  assert.deepEqual(task.snapshot(), own.snapshot(), 'the same lab, byte for byte');
  const [file, ...others] = task.historyFiles();
  assert.deepEqual([file.file, others], ['maze-episodes.csv', []]);
  assert.equal(file.records.length, frame.history.length / 5);
  assert.equal(file.records[0].episode, 1);
  const columns = Object.entries(MazeLab.layout().history.fields).sort((a, b) => a[1] - b[1]).map(([name]) => name);
  assert.deepEqual(Object.keys(file.records[0]), columns, 'the CSV columns in the layout order');
});

test('commands run by name with their metadata; a snapshot restores', () => {
  const task = new TaskLab('maze', {});
  const commands = Object.fromEntries(task.info().commands.map((c) => [c.name, c.saves]));
  assert.equal(commands.toggleWall, true);
  assert.equal(commands.exportC, false);
  const json = task.command('exportJson', {});
  assert.equal(typeof json, 'string');
  assert.equal(task.command('importJson', { json }), null);
  assert.match(task.command('exportC'), /act\(/);
  assert.equal(task.command('greedyStepsToGoal', {}), null);
  task.advance(500, false, false);
  const restored = TaskLab.restore('maze', task.snapshot(), {});
  assert.deepEqual(restored.snapshot(), task.snapshot());
  assert.deepEqual(restored.frame().events, [], 'the saved episodes are not announced again');
});

test('a light-snake TaskLab plays back in the clock unit the view paces by', () => {
  const task = new TaskLab('light-snake', { seed: 2, trial_seconds: 10 });
  const own = new LightSnakeLab({ ...LightSnakeLab.defaultConfig(), seed: 2, trial_seconds: 10 });
  const info = task.info();
  // The view's clock (settings.js, needed before the worker starts) is Rust's page step.
  assert.deepEqual(info.clock, { stepSeconds: STEP_SECONDS, learnerSteps: 1 / 500, chunk: 500 });
  assert.equal(info.stepsPerDecision, 500);
  assert.deepEqual(info.layout, LightSnakeLab.layout());
  assert.equal(task.advance(700, false, false), 700);
  own.advanceTime(700 * STEP_SECONDS, 'train');
  assert.equal(task.advance(1, false, true), 500, 'as fast as it goes: a whole decision');
  own.advanceDecisions(1, 'train');
  const frame = task.frame();
  assert.deepEqual(frame.pose, own.pose());
  assert.deepEqual(frame.qTable, own.qTable());
  assert.ok(frame.graphs.empty.visits instanceof Float64Array);
  assert.deepEqual(frame.graphs.empty.visits, Float64Array.from(own.visits('empty')));
  assert.equal(frame.mode, 'train');
  assert.equal(task.frame().graphs, undefined, 'the graphs only when a count changed');
  assert.equal(task.command('setReward', { preset: 'approach-the-light' }), 'approach-the-light');
  assert.throws(() => task.command('setReward', { preset: 3 }), (e) => e.kind === 'argument' && e.field === 'preset');
});

test('a crawler TaskLab trains as a DeepLab to its budget, with the frames the crawler view reads', () => {
  const config = { seed: 4, max_steps: 20, sac: { hidden: [16, 16], batch_size: 16, learning_starts: 32 } };
  const task = new TaskLab('crawler', { ...config, budget: 100 });
  const own = new DeepLab({ ...config, task: 'crawler' });
  const info = task.info();
  // The speed menu (settings.js, needed before the worker starts) is the default action's time.
  assert.deepEqual(info.clock, { stepSeconds: CRAWLER_STEP_SECONDS, learnerSteps: 1, chunk: 4 });
  assert.equal(info.stepSeconds, CRAWLER_STEP_SECONDS);
  assert.deepEqual(info.layout, DeepLab.layout());
  assert.deepEqual(info.config, own.config());
  assert.deepEqual(info.learners.map((l) => l.value), ['browser', 'crossq', 'paper']);
  assert.equal(info.learnerName, 'SAC');
  assert.deepEqual([info.budget, info.modules, info.joints, info.maxSteps], [100, 6, 5, 20]);
  assert.equal(task.advance(30, false, false), 30);
  assert.equal(task.advanceToSave(30, false, false), 10, 'a due save stops at the episode end');
  assert.ok(task.canSnapshot());
  assert.equal(task.advance(500, false, false), 60, 'never past the budget');
  own.advance(100, false);
  const frame = task.frame();
  assert.ok(frame.pose instanceof Float32Array && frame.action instanceof Float32Array);
  assert.deepEqual(frame.pose, own.crawlerPose());
  assert.deepEqual(frame.action, own.crawlerAction());
  assert.deepEqual([frame.totalSteps, frame.budget, frame.mode, frame.watching], [100, 100, 'train', false]);
  assert.deepEqual(frame.learner, own.stats());
  assert.deepEqual(frame.history.map((e) => e.reward), Array.from(own.historySince(0)).filter((_, i) => i % 5 === 2));
  assert.deepEqual(frame.history.map((e) => e.distance), Array.from(own.distancesSince(0)));
  assert.deepEqual(frame.events.map((e) => e.type), ['episode', 'episode', 'episode', 'episode', 'episode', 'budgetdone']);
  assert.deepEqual(task.snapshot(), own.snapshot(), 'the same lab, byte for byte');
  assert.deepEqual(task.savedState(), { budget: 100, totalSteps: 100 });
  const onnx = task.command('exportOnnx', {});
  assert.ok(onnx instanceof Uint8Array && onnx.length > 1000);
  assert.match(task.command('exportC', { choice: { own_tanh: true } }), /tanh/);
  assert.throws(() => task.command('exportC', { choice: 'int8' }), (e) => e.kind === 'argument' && e.field === 'choice');
  assert.throws(() => task.command('setBudget', { budget: -5 }), (e) => e.kind === 'argument' && e.field === 'budget');
  assert.equal(task.command('setBudget', { budget: 120 }), 120);
  const restored = TaskLab.restore('crawler', task.snapshot(), task.savedState());
  assert.deepEqual(restored.frame().events, [], 'saved episodes are not news');
  assert.equal(restored.info().budget, 120);
});

test('a Snake game TaskLab trains its learners as a SnakeGameLab, and plays the leaderboard in pieces', () => {
  const config = { seed: 3, map: { board: { rows: 6, cols: 6 } }, racers: ['tabular-q', 'dqn', 'hamiltonian'], dqn: { hidden: [8], batch_size: 8, learning_starts: 16 } };
  const task = new TaskLab('snake-game', config);
  const info = task.info();
  // The page lays a config over the lab's defaults (as its form always did); the same lab from
  // the config that gives.
  const own = new SnakeGameLab(info.config);
  assert.deepEqual(info.clock, { stepSeconds: null, learnerSteps: 1, chunk: 16 });
  assert.deepEqual([info.racers, info.learners], [['tabular-q', 'dqn', 'hamiltonian'], ['tabular-q', 'dqn']]);
  assert.deepEqual(info.layout, SnakeGameLab.layout());
  assert.equal(info.config.dqn.batch_size, 8);
  assert.deepEqual(info.defaults.racers, new SnakeGameLab({}).racerNames(), "the default racers are Rust's");
  assert.deepEqual(info.agents.map((a) => a.name).slice(0, 2), ['tabular-q', 'dqn']);
  assert.deepEqual(info.dqnFeatures.map((f) => f.name), SnakeGameLab.dqnFeatures());
  assert.equal(info.ends.length, 7);
  assert.equal(task.advance(300, false, false), 300);
  own.train(300, 'tabular-q');
  own.train(300, 'dqn');
  const frame = task.frame();
  assert.ok(frame.boards instanceof Uint16Array);
  assert.deepEqual(frame.boards, Uint16Array.from(own.boards()));
  assert.deepEqual(frame.learners['tabular-q'].history, Float64Array.from(own.historySince(0, 'tabular-q')));
  assert.deepEqual(frame.learners.dqn.history, Float64Array.from(own.historySince(0, 'dqn')));
  const episodes = frame.events.filter((e) => e.type === 'episode' && e.detail.learner === 'dqn');
  assert.equal(episodes.length, frame.learners.dqn.history.length / SnakeGameLab.layout().history.length);
  assert.deepEqual(task.frame().learners.dqn.history, new Float64Array(0), 'each episode is sent once');
  // Saved where the worker saves: each learner at its running episode's end.
  task.advanceToSave(10000, false, false);
  own.trainToEpisodeEnd(10000, 'tabular-q');
  own.trainToEpisodeEnd(10000, 'dqn');
  assert.ok(task.canSnapshot());
  assert.deepEqual(task.snapshot(), own.snapshot(), 'the same lab, byte for byte');
  assert.deepEqual(task.historyFiles().map((f) => f.file),
    ['snake-tabular-q-episodes.csv', 'snake-tabular-q-evaluations.csv', 'snake-dqn-episodes.csv', 'snake-dqn-evaluations.csv']);
  const sliced = info.commands.filter((c) => c.sliced).map((c) => c.name);
  assert.deepEqual(sliced, ['leaderboardPlay'], 'the one command run in pieces');
  assert.equal(task.command('leaderboardStart', { config: { games: 3, map: { board: { rows: 6, cols: 6 } } } }).done, false);
  let view;
  do view = task.command('leaderboardPlay', {});
  while (!view.done);
  own.leaderboardStart({ games: 3, map: { board: { rows: 6, cols: 6 } } });
  while (!own.leaderboardPlay(1));
  assert.equal(view.markdown, own.leaderboardMarkdown(), 'the same leaderboard');
  assert.throws(() => task.command('exportJson', { learner: 'sarsa' }), /sarsa/);
  const restored = TaskLab.restore('snake-game', task.snapshot(), {});
  assert.deepEqual(restored.frame().events, [], 'saved episodes are not news');
});

// [call, the argument the message names, kind, field]
const BAD = [
  [() => new TaskLab('gecko', {}), 'task', 'argument', 'task'],
  [() => new TaskLab(7, {}), 'task', 'argument', 'task'],
  [() => new TaskLab('maze', { max_steps: -1 }), 'max_steps', 'config-format', 'max_steps'],
  [() => new TaskLab('maze', new Map()), 'config', 'config-format', null],
  [(t) => t.advance(-1, false, false), 'steps', 'argument', 'steps'],
  [(t) => t.advance(NaN, false, false), 'steps', 'argument', 'steps'],
  [(t) => t.command('reticulate', {}), 'reticulate', 'argument', 'name'],
  [(t) => t.command(42, {}), 'name', 'argument', 'name'],
  [(t) => t.command('toggleWall', { row: -1, col: 0 }), 'row', 'argument', 'row'],
  [(t) => t.command('toggleWall', { row: 1.5, col: 0 }), 'row', 'argument', 'row'],
  [(t) => t.command('toggleWall', { row: 1 }), 'col', 'argument', 'col'],
  [(t) => t.command('toggleWall', [1, 2]), 'args', 'argument', 'args'],
  [(t) => t.command('importJson', { json: 12 }), 'json', 'argument', 'json'],
  [(t) => t.command('importJson', { json: '{}' }), 'policy', 'policy-file', null],
  [(t) => t.command('deployPhysics', { maxActions: 1e9 }), 'maxActions', 'argument', 'maxActions'],
  [() => TaskLab.restore('maze', new Uint8Array([1, 2, 3]), {}), 'snapshot', 'snapshot', null],
  [() => TaskLab.restore('maze', 'bytes', {}), 'bytes', 'argument', 'bytes'],
];

test('bad arguments throw naming the argument, with kind and field; the lab works on', () => {
  const task = new TaskLab('maze', { seed: 1 });
  for (const [call, named, kind, field] of BAD) {
    assert.throws(() => call(task), (e) => {
      assert.ok(e instanceof Error, String(e));
      assert.ok(e.message.includes(named), `${e.message} names ${named}`);
      assert.equal(e.kind, kind, e.message);
      assert.equal(e.field, field, e.message);
      return true;
    }, String(call));
    assert.equal(task.advance(10, false, false), 10, `the lab works on after ${call}`);
  }
});
