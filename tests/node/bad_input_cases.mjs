// The cases of bad_input.test.mjs, grouped by exported class: each group makes one instance,
// every case makes a bad call on it (or on its class) that must throw an Error naming the
// argument, and `sane` then checks that the SAME instance still works. This module runs inside
// the worker threads of bad_input.test.mjs (cases that hang or trap take their worker with
// them, never the suite); it is not a test file itself.

// Counts, indices and seeds: what a u32 parameter wrapped (-1 → 4,294,967,295: a hang), cut
// (1.5 → 1, 2^32 → 0) or read as 0 (NaN, 'abc', {}, undefined) before the arguments were checked.
const BAD_INTEGERS = [
  ['-1', -1],
  ['-5', -5],
  ['NaN', NaN],
  ["'abc'", 'abc'],
  ['1.5', 1.5],
  ['Infinity', Infinity],
  ['-Infinity', -Infinity],
  ['{}', {}],
  ['undefined', undefined],
  ['2^32', 2 ** 32],
  ['2^53', 2 ** 53],
];
// Strings: what the generated glue copied, trapped on or leaked before Rust saw it.
const NOT_STRINGS = [
  ['42', 42],
  ['{}', {}],
  ['{length: -1}', { length: -1 }],
  ['{length: 2^29}', { length: 2 ** 29 }],
  ['[]', []],
  ['true', true],
  ['null', null],
];
// Velocities and other finite, bounded numbers.
const BAD_SPEEDS = [
  ['NaN', NaN],
  ["'abc'", 'abc'],
  ['Infinity', Infinity],
  ['1e30', 1e30],
  ['3e38', 3e38],
  ['-11', -11],
];
// Arrays of numbers.
const NOT_ARRAYS = [
  ['42', 42],
  ["'abc'", 'abc'],
  ['{}', {}],
  ['{length: 2^29}', { length: 2 ** 29 }],
  ["['a']", ['a']],
  ['[{}]', [{}]],
];

// Anything but a Uint8Array, for a snapshot's bytes.
const NOT_BYTES = [
  ['42', 42],
  ["'abc'", 'abc'],
  ['null', null],
  ['{}', {}],
  ['[1, 2]', [1, 2]],
  ['a Float32Array', new Float32Array(2)],
];

// One case per bad value of argument `arg`: `call(target, value, pkg)` must throw naming `arg`;
// with `expect` ({kind, field}, for all values or per value as `[shown, value, expect]`) the
// Error's `kind` and `field` must be those too.
function each(category, label, arg, values, call, extra = [], expect = undefined) {
  return [...values, ...extra].map(([shown, value, own]) => ({
    name: `${label} with ${arg} = ${shown}`,
    category,
    arg,
    expect: own ?? expect,
    call: (target, pkg) => call(target, value, pkg),
  }));
}

// What the facade's own argument checks throw.
const argument = (name) => ({ kind: 'argument', field: name });

// The category a bad count falls in before the fix: negatives hung, the rest were accepted.
function counts(label, arg, call, bound) {
  const over = bound === undefined ? [] : [[`${bound} + 1`, bound + 1]];
  return each('hangs', label, arg, BAD_INTEGERS.slice(0, 2), call, [], argument(arg)).concat(
    each('silent acceptances', label, arg, BAD_INTEGERS.slice(2), call, over, argument(arg)),
  );
}

// `optional` arguments take null as absent.
function strings(label, arg, call, { maxChars, optional = false, category = 'wrong types' } = {}) {
  const long = maxChars === undefined ? [] : [[`'x' × ${maxChars + 1}`, 'x'.repeat(maxChars + 1)]];
  const values = NOT_STRINGS.filter(([shown]) => !optional || shown !== 'null');
  return each(category, label, arg, values, call, long, argument(arg));
}

const JSON_CHARS = 64 * 1024 * 1024;
const NAME_CHARS = 64;
const JSON_ARG = { maxChars: JSON_CHARS, category: 'traps' };
const NAME_ARG = { maxChars: NAME_CHARS };
const LEARNER_ARG = { optional: true, category: 'traps' };

function assertSane(condition, what) {
  if (!condition) throw new Error(`instance not sane: ${what}`);
}

// A constructor config that must be refused, naming `config` or the field (and, given as
// `[shown, value, {kind, field}]`, with that kind and field).
function configs(label, arg, make, values, category = 'silent acceptances') {
  return values.map(([shown, value, expect]) => ({
    name: `${label} with ${shown}`,
    category,
    arg,
    expect,
    call: (_, pkg) => make(pkg, value),
  }));
}

// Configs that are not plain objects: refused whole, naming `config` (issue 12: JSON text turned
// a Map into {} and read an array's fields by position).
class Settings {
  constructor() {
    this.seed = 1;
  }
}
const NOT_PLAIN = [
  ['a Map', new Map([['seed', 1]])],
  ['an array', [1, 2]],
  ['a class instance', new Settings()],
  ['a Date', new Date(0)],
  ["'seed=1'", 'seed=1'],
  ['true', true],
];
// Each field of `fields` set to NaN and to ±Infinity inside `base`: every one must be refused
// naming its path (JSON text turned them into null, which meant "the default").
function nonFinite(label, make, paths) {
  return paths.flatMap((path) => [NaN, Infinity, -Infinity].map((x) => {
    const config = {};
    const keys = path.split('.');
    let at = config;
    keys.slice(0, -1).forEach((k) => { at = at[k] = {}; });
    at[keys.at(-1)] = x;
    return { name: `${label} with ${path}: ${x}`, category: 'silent acceptances', arg: path, call: (_, pkg) => make(pkg, config) };
  }));
}

const snakeClass = (pkg) => pkg.SnakeGameLab;
const BAD_SEEDS = BAD_INTEGERS.filter(([shown]) => shown !== '2^32');

export const groups = {
  MazeLab: {
    make: (pkg) => new pkg.MazeLab({ seed: 1 }),
    sane: (lab) => {
      assertSane(lab.advance(10, false).steps === 10, 'advance(10)');
      assertSane(lab.pose().length === 8, 'pose()');
      assertSane(lab.tableShape().length === 2, 'tableShape()');
    },
    cases: [
      ...counts('advance', 'steps', (lab, v) => lab.advance(v, false), 1_000_000),
      ...counts('historySince', 'from', (lab, v) => lab.historySince(v)),
      ...counts('recordsSince', 'from', (lab, v) => lab.recordsSince(v)),
      ...counts('toggleWall', 'row', (lab, v) => lab.toggleWall(v, 1)),
      ...counts('toggleWall', 'col', (lab, v) => lab.toggleWall(1, v)),
      ...counts('deployPhysics', 'max_actions', (lab, v) => lab.deployPhysics(v), 100_000),
      ...strings('importJson', 'json', (lab, v) => lab.importJson(v), JSON_ARG),
      ...each('wrong types', 'MazeLab.restore', 'bytes', NOT_BYTES, (_lab, v, pkg) => pkg.MazeLab.restore(v)),
      ...each('wrong types', 'setMaze', 'maze choice', [['42', 42], ["'nope'", 'nope'], ['{}', {}]], (lab, v) => lab.setMaze(v)),
      ...configs('new MazeLab', 'max_steps', (pkg, v) => new pkg.MazeLab(v), [
        ['max_steps: 4294967295', { max_steps: 4294967295 }],
        ['max_steps: 1000001', { max_steps: 1_000_001 }],
        ['max_steps: 0', { max_steps: 0 }],
      ]),
      ...configs('new MazeLab', 'config', (pkg, v) => new pkg.MazeLab(v), [
        ['max_steps: -1', { max_steps: -1 }, { kind: 'config-format', field: 'max_steps' }],
        ["seed: 'abc'", { seed: 'abc' }, { kind: 'config-format', field: 'seed' }],
        ['an unknown field', { nope: 1 }, { kind: 'config-format', field: 'nope' }],
        ['42', 42, { kind: 'config-format', field: null }],
      ]),
      ...configs('new MazeLab', 'config', (pkg, v) => new pkg.MazeLab(v), NOT_PLAIN),
      ...nonFinite('new MazeLab', (pkg, v) => new pkg.MazeLab(v), ['max_steps', 'seed', 'learning.learning_rate', 'learning.discount', 'learning.epsilon.start', 'env.rewards.goal']),
      ...configs('new MazeLab', 'learning.epsilon', (pkg, v) => new pkg.MazeLab(v), [
        ['learning.epsilon: 1', { learning: { epsilon: 1 } }],
        ['learning.epsilon: a Map', { learning: { epsilon: new Map() } }],
      ]),
      ...configs('new MazeLab', 'learning', (pkg, v) => new pkg.MazeLab(v), [
        ['learning: a Map', { learning: new Map([['discount', 0.5]]) }],
        ['learning: a class instance', { learning: new Settings() }],
      ]),
      ...configs('new MazeLab', 'max_steps', (pkg, v) => new pkg.MazeLab(v), [['max_steps: 1.5', { max_steps: 1.5 }]]),
      ...configs('new MazeLab', 'nonsense', (pkg, v) => new pkg.MazeLab(v), [['nonsense: true', { nonsense: true }]]),
    ],
  },

  DeepLab: {
    make: (pkg) => new pkg.DeepLab({ task: 'pendulum', sac: { hidden: [8, 8], learning_starts: 10, batch_size: 8 }, seed: 1 }),
    sane: (lab) => {
      const before = lab.totalSteps();
      assertSane(lab.advance(1, false).steps === 1, 'advance(1)');
      assertSane(lab.totalSteps() === before + 1, 'totalSteps()');
      assertSane(lab.state().length === 3, 'state()');
    },
    cases: [
      ...counts('advance', 'steps', (lab, v) => lab.advance(v, false), 10_000),
      ...counts('trainUpdates', 'n', (lab, v) => lab.trainUpdates(v), 10_000),
      ...counts('advanceToEpisodeEnd', 'steps', (lab, v) => lab.advanceToEpisodeEnd(v), 10_000),
      ...each('wrong types', 'DeepLab.restore', 'bytes', NOT_BYTES, (_lab, v, pkg) => pkg.DeepLab.restore(v)),
      ...counts('evaluate', 'episodes', (lab, v) => lab.evaluate(v, 0), 1_000),
      ...each('silent acceptances', 'evaluate', 'seed', [['-1', -1], ['NaN', NaN], ["'abc'", 'abc'], ['0.5', 0.5], ['2^53', 2 ** 53]], (lab, v) => lab.evaluate(1, v)),
      ...counts('historySince', 'from', (lab, v) => lab.historySince(v)),
      ...counts('recordsSince', 'from', (lab, v) => lab.recordsSince(v)),
      ...counts('distancesSince', 'from', (lab, v) => lab.distancesSince(v)),
      ...each('wrong types', 'policyAction', 'obs', NOT_ARRAYS, (lab, v) => lab.policyAction(v), [['5000 numbers', new Float32Array(5000)]]),
      ...strings('importJson', 'json', (lab, v) => lab.importJson(v), JSON_ARG),
      ...strings('setCrawlerReward', 'name', (lab, v) => lab.setCrawlerReward(v), NAME_ARG),
      ...configs('new DeepLab', 'max_steps', (pkg, v) => new pkg.DeepLab(v), [
        ['max_steps: 4294967295', { max_steps: 4294967295 }],
        ['max_steps: 0', { max_steps: 0 }],
      ]),
      // Sizes whose product wrapped the 32-bit usize or ran out of memory mid-step: refused
      // from the config, against the 1 GiB budget, before anything is allocated.
      ...configs('new DeepLab', 'replay buffer of', (pkg, v) => new pkg.DeepLab(v), [
        ['Pendulum buffer_size: 1431655766', { task: 'pendulum', sac: { buffer_size: 1_431_655_766 } }],
        ['CartPole buffer_size: 1073741824', { task: 'cartpole', dqn: { buffer_size: 1_073_741_824 } }],
        ['buffer_size: 1e9', { task: 'pendulum', sac: { buffer_size: 1e9 } }],
      ], 'traps'),
      ...configs('new DeepLab', 'a batch of', (pkg, v) => new pkg.DeepLab(v), [
        ['batch_size: 1000000', { task: 'pendulum', sac: { buffer_size: 1_000_000, batch_size: 1_000_000 } }],
      ], 'traps'),
      ...configs('new DeepLab', 'hidden layers', (pkg, v) => new pkg.DeepLab(v), [
        ['40 hidden layers of 4096', { task: 'pendulum', sac: { hidden: Array(40).fill(4096) } }],
      ], 'traps'),
      ...each('silent acceptances', 'importJson', 'data.net.layers[0].weight[0]', [['a null weight', null]], (lab, v) => {
        const file = JSON.parse(lab.exportJson());
        file.data.net.layers[0].weight[0] = v;
        lab.importJson(JSON.stringify(file));
      }),
      ...configs('new DeepLab', 'config', (pkg, v) => new pkg.DeepLab(v), NOT_PLAIN),
      ...nonFinite('new DeepLab', (pkg, v) => new pkg.DeepLab(v), ['max_steps', 'seed', 'sac.target_entropy', 'sac.learning_rate', 'sac.gamma']),
      ...configs('new DeepLab', 'dqn', (pkg, v) => new pkg.DeepLab(v), [
        ['dqn beside SAC', { dqn: { learning_rate: -1, hidden: [] } }],
        ['dqn: {} beside SAC', { dqn: {} }],
        ['dqn on the crawler', { task: 'crawler', dqn: { hidden: [8] } }],
      ]),
      ...configs('new DeepLab', 'sac', (pkg, v) => new pkg.DeepLab(v), [
        ['sac beside DQN', { task: 'cartpole', sac: { batch_size: 0 } }],
        ['sac with algo dqn', { task: 'cartpole', algo: 'dqn', sac: {} }],
        ['sac: a Map', { sac: new Map([['batch_size', 8]]) }],
      ]),
      ...configs('new DeepLab', 'crawler', (pkg, v) => new pkg.DeepLab(v), [
        ['crawler on Pendulum', { crawler: { modules: 1000 } }],
        ['crawler on CartPole', { task: 'cartpole', crawler: { reward: 'forward' } }],
      ]),
      ...configs('new DeepLab', 'preset', (pkg, v) => new pkg.DeepLab(v), [
        ['an unknown preset beside sac', { preset: 'fastest', sac: { hidden: [8] } }],
        ['a known preset beside sac', { preset: 'browser', sac: { hidden: [8] } }],
        ['a preset beside dqn', { task: 'cartpole', preset: 'cartpole', dqn: { hidden: [8] } }],
        ['an unknown preset', { preset: 'fastest' }],
        ['a DQN preset for SAC', { preset: 'cleanrl' }],
        ['preset: 42', { preset: 42 }],
      ]),
      ...configs('new DeepLab', 'sac.hidden', (pkg, v) => new pkg.DeepLab(v), [
        ['sac.hidden: [8, NaN]', { sac: { hidden: [8, NaN] } }],
        ["sac.hidden: '64'", { sac: { hidden: '64' } }],
      ]),
      ...configs('new DeepLab', 'task', (pkg, v) => new pkg.DeepLab(v), [["task: 'acrobot'", { task: 'acrobot' }]]),
      ...configs('new DeepLab', 'algo', (pkg, v) => new pkg.DeepLab(v), [["algo: 'ppo'", { algo: 'ppo' }]]),
    ],
  },

  'DeepLab (crawler)': {
    make: (pkg) => new pkg.DeepLab({ task: 'crawler', sac: { hidden: [8, 8], learning_starts: 10, batch_size: 8 }, seed: 1 }),
    sane: (lab) => {
      assertSane(lab.advance(1, false).steps === 1, 'advance(1)');
      assertSane(lab.crawlerPose().length % 3 === 0, 'crawlerPose()');
      assertSane(Number.isFinite(lab.crawlerDistance()), 'crawlerDistance()');
    },
    cases: [
      ...counts('crawlerTrace', 'steps', (lab, v) => lab.crawlerTrace(v), 10_000),
      ...strings('setCrawlerReward', 'name', (lab, v) => lab.setCrawlerReward(v), NAME_ARG),
      ...each('wrong types', 'setCrawlerReward', 'reward', [["'sideways'", 'sideways']], (lab, v) => lab.setCrawlerReward(v)),
      ...nonFinite('new DeepLab (crawler)', (pkg, v) => new pkg.DeepLab({ task: 'crawler', ...v }), ['crawler.max_torque']),
      ...configs('new DeepLab (crawler)', 'crawler.reward', (pkg, v) => new pkg.DeepLab(v), [['crawler.reward: 42', { task: 'crawler', crawler: { reward: 42 } }]]),
      ...configs('new DeepLab (crawler)', 'crawler', (pkg, v) => new pkg.DeepLab(v), [['crawler: a Map', { task: 'crawler', crawler: new Map() }]]),
    ],
  },

  LightSnakeLab: {
    make: (pkg) => new pkg.LightSnakeLab({ seed: 1 }),
    sane: (lab) => {
      lab.advanceTime(0.1, 'train');
      assertSane(lab.pose().length > 15, 'pose()');
      assertSane(lab.tableShape()[0] === 35, 'tableShape()');
    },
    cases: [
      ...counts('advanceDecisions', 'decisions', (lab, v) => lab.advanceDecisions(v, 'train'), 10_000),
      ...strings('advanceDecisions', 'mode', (lab, v) => lab.advanceDecisions(1, v), NAME_ARG),
      ...each('wrong types', 'advanceDecisions', 'mode', [["'sprint'", 'sprint']], (lab, v) => lab.advanceDecisions(1, v)),
      ...each('silent acceptances', 'advanceTime', 'seconds', [['-1', -1], ['NaN', NaN], ["'abc'", 'abc'], ['Infinity', Infinity], ['3601', 3601]], (lab, v) => lab.advanceTime(v, 'train')),
      ...strings('advanceTime', 'mode', (lab, v) => lab.advanceTime(0.1, v)),
      ...counts('trainTrials', 'trials', (lab, v) => lab.trainTrials(v), 1_000),
      ...counts('historySince', 'from', (lab, v) => lab.historySince(v)),
      ...counts('recordsSince', 'from', (lab, v) => lab.recordsSince(v)),
      ...strings('visits', 'arena', (lab, v) => lab.visits(v), NAME_ARG),
      ...strings('transitions', 'arena', (lab, v) => lab.transitions(v)),
      ...strings('setArena', 'arena', (lab, v) => lab.setArena(v)),
      ...strings('setReward', 'preset', (lab, v) => lab.setReward(v), NAME_ARG),
      ...counts('kick', 'link', (lab, v) => lab.kick(v, 0, 0)),
      ...each('silent acceptances', 'kick', 'link', [['99', 99]], (lab, v) => lab.kick(v, 0, 0)),
      ...each('silent acceptances', 'kick', 'dvx', BAD_SPEEDS, (lab, v) => lab.kick(0, v, 0)),
      ...each('silent acceptances', 'kick', 'dvy', BAD_SPEEDS, (lab, v) => lab.kick(0, 0, v)),
      ...strings('importJson', 'json', (lab, v) => lab.importJson(v), JSON_ARG),
      ...each('wrong types', 'LightSnakeLab.restore', 'bytes', NOT_BYTES, (_lab, v, pkg) => pkg.LightSnakeLab.restore(v)),
      ...configs('new LightSnakeLab', 'config', (pkg, v) => new pkg.LightSnakeLab(v), NOT_PLAIN),
      ...nonFinite('new LightSnakeLab', (pkg, v) => new pkg.LightSnakeLab(v), ['trial_seconds', 'learning.discount', 'frame_every']),
      ...configs('new LightSnakeLab', 'learning.epsilon', (pkg, v) => new pkg.LightSnakeLab(v), [['learning.epsilon: 1', { learning: { epsilon: 1 } }]]),
      ...configs('new LightSnakeLab', 'env', (pkg, v) => new pkg.LightSnakeLab(v), [['env: a Map', { env: new Map() }]]),
      ...configs('new LightSnakeLab', 'nope', (pkg, v) => new pkg.LightSnakeLab(v), [['env.nope: 1', { env: { nope: 1 } }]]),
    ],
  },

  TaskLab: {
    make: (pkg) => new pkg.TaskLab('maze', { seed: 1 }),
    sane: (lab) => {
      assertSane(lab.advance(10, false, false) === 10, 'advance(10)');
      assertSane(lab.frame().pose.length === 8, 'frame()');
    },
    cases: [
      ...counts('advance', 'steps', (lab, v) => lab.advance(v, false, false), 1_000_000),
      ...counts('command toggleWall', 'row', (lab, v) => lab.command('toggleWall', { row: v, col: 1 })),
      ...counts('command toggleWall', 'col', (lab, v) => lab.command('toggleWall', { row: 1, col: v })),
      // Absent, `maxActions` takes its default (300).
      ...each('silent acceptances', 'command deployPhysics', 'maxActions', BAD_INTEGERS.filter(([shown]) => shown !== 'undefined'),
        (lab, v) => lab.command('deployPhysics', { maxActions: v }), [['100000 + 1', 100_001]], argument('maxActions')),
      ...strings('command importJson', 'json', (lab, v) => lab.command('importJson', { json: v }), JSON_ARG),
      ...strings('command', 'name', (lab, v) => lab.command(v, {}), NAME_ARG),
      ...each('wrong types', 'command', 'args', [['42', 42], ["'row=1'", 'row=1'], ['[1, 2]', [1, 2]], ['a Map', new Map()]],
        (lab, v) => lab.command('toggleWall', v), [], argument('args')),
      ...each('wrong types', 'command', 'reticulate', [["'reticulate'", 'reticulate']], (lab, v) => lab.command(v, {}), [], argument('name')),
      ...strings('new TaskLab', 'task', (_lab, v, pkg) => new pkg.TaskLab(v, {}), NAME_ARG),
      ...each('wrong types', 'new TaskLab', 'gecko', [["'gecko'", 'gecko']], (_lab, v, pkg) => new pkg.TaskLab(v, {}), [], argument('task')),
      ...each('wrong types', 'TaskLab.restore', 'bytes', NOT_BYTES, (_lab, v, pkg) => pkg.TaskLab.restore('maze', v, {})),
      ...configs('new TaskLab', 'config', (pkg, v) => new pkg.TaskLab('maze', v), NOT_PLAIN),
      ...nonFinite('new TaskLab', (pkg, v) => new pkg.TaskLab('maze', v), ['max_steps', 'seed', 'learning.learning_rate', 'env.rewards.goal']),
      ...configs('new TaskLab', 'config', (pkg, v) => new pkg.TaskLab('maze', v), [
        ['max_steps: -1', { max_steps: -1 }, { kind: 'config-format', field: 'max_steps' }],
        ['an unknown field', { nope: 1 }, { kind: 'config-format', field: 'nope' }],
      ]),
    ],
  },

  SnakeGameLab: {
    make: (pkg) => new (snakeClass(pkg))({ map: { board: { rows: 8, cols: 8 } }, racers: ['tabular-q', 'bfs'] }),
    sane: (lab) => {
      assertSane(lab.train(10).steps === 10, 'train(10)');
      lab.raceStep(5);
      assertSane(lab.racerNames().length === 2, 'racerNames()');
      assertSane(lab.boards().length > 0, 'boards()');
    },
    cases: [
      ...counts('train', 'steps', (lab, v) => lab.train(v), 1_000_000),
      ...strings('train', 'learner', (lab, v) => lab.train(10, v), { ...LEARNER_ARG, maxChars: NAME_CHARS }),
      ...each('wrong types', 'train', 'learner', [["'sarsa'", 'sarsa']], (lab, v) => lab.train(10, v)),
      ...counts('raceStep', 'ticks', (lab, v) => lab.raceStep(v), 1_000_000),
      ...counts('trainToEpisodeEnd', 'steps', (lab, v) => lab.trainToEpisodeEnd(v), 1_000_000),
      ...strings('trainToEpisodeEnd', 'learner', (lab, v) => lab.trainToEpisodeEnd(10, v), { ...LEARNER_ARG, maxChars: NAME_CHARS }),
      ...each('wrong types', 'SnakeGameLab.restore', 'bytes', NOT_BYTES, (_lab, v, pkg) => pkg.SnakeGameLab.restore(v)),
      ...each('silent acceptances', 'raceReset', 'seed', [['NaN', NaN], ['-5', -5], ["'abc'", 'abc'], ['0.5', 0.5], ['2^53', 2 ** 53], ['Infinity', Infinity]], (lab, v) => lab.raceReset(v)),
      ...counts('historySince', 'from', (lab, v) => lab.historySince(v)),
      ...counts('recordsSince', 'from', (lab, v) => lab.recordsSince(v)),
      ...counts('evaluationsSince', 'from', (lab, v) => lab.evaluationsSince(v)),
      ...counts('leaderboardPlay', 'games', (lab, v) => lab.leaderboardPlay(v), 1_000_000),
      ...configs('new SnakeGameLab', 'replay buffer of', (pkg, v) => new (snakeClass(pkg))(v), [
        ['a DQN buffer_size: 1e9', { map: { board: { rows: 8, cols: 8 } }, racers: ['dqn'], dqn: { buffer_size: 1e9 } }],
      ], 'traps'),
      ...strings('episodes', 'learner', (lab, v) => lab.episodes(v), LEARNER_ARG),
      ...strings('epsilon', 'learner', (lab, v) => lab.epsilon(v), LEARNER_ARG),
      ...strings('trainingNote', 'learner', (lab, v) => lab.trainingNote(v), LEARNER_ARG),
      ...strings('evaluate', 'learner', (lab, v) => lab.evaluate(v), LEARNER_ARG),
      ...strings('qValues', 'learner', (lab, v) => lab.qValues(v), LEARNER_ARG),
      ...strings('exportJson', 'learner', (lab, v) => lab.exportJson(v), LEARNER_ARG),
      ...strings('importJson', 'json', (lab, v) => lab.importJson(v), JSON_ARG),
      ...strings('importJson', 'learner', (lab, v) => lab.importJson(lab.exportJson(), v), LEARNER_ARG),
      ...configs('new SnakeGameLab', 'config', (pkg, v) => new (snakeClass(pkg))(v), NOT_PLAIN),
      ...nonFinite('new SnakeGameLab', (pkg, v) => new (snakeClass(pkg))(v), ['map.board.max_steps_per_food', 'map.board.rows', 'map.board.rewards.food', 'eval_every', 'learning.learning_rate']),
      ...configs('new SnakeGameLab', 'dqn', (pkg, v) => new (snakeClass(pkg))(v), [
        ['dqn while dqn does not race', { racers: ['tabular-q'], dqn: { learning_rate: 0.01 } }],
        ['a bad dqn while dqn does not race', { dqn: { batch_size: 0 } }],
        ['dqn_features while dqn does not race', { racers: ['bfs'], dqn_features: 'grid' }],
      ]),
      ...configs('new SnakeGameLab', 'racers[1]', (pkg, v) => new (snakeClass(pkg))(v), [["racers: ['tabular-q', 'sarsa']", { racers: ['tabular-q', 'sarsa'] }]]),
      ...configs('new SnakeGameLab', 'learning.epsilon', (pkg, v) => new (snakeClass(pkg))(v), [['learning.epsilon: 1', { learning: { epsilon: 1 } }]]),
      ...configs('new SnakeGameLab', 'map', (pkg, v) => new (snakeClass(pkg))(v), [['map: a Map', { map: new Map() }], ["map: {hexagon: {}}", { map: { hexagon: {} } }]]),
      ...each('silent acceptances', 'leaderboardStart', 'config', NOT_PLAIN, (lab, v) => lab.leaderboardStart(v)),
      ...each('silent acceptances', 'leaderboardStart', 'games', [['NaN', { games: NaN }], ['Infinity', { games: Infinity }], ['-1', { games: -1 }]], (lab, v) => lab.leaderboardStart(v)),
      ...each('silent acceptances', 'leaderboardStart', 'map.board.rows', [['Infinity', { map: { board: { rows: Infinity, cols: 8 } } }]], (lab, v) => lab.leaderboardStart(v)),
    ],
  },

  'CodesignRun and DesignJob': {
    make: (pkg) => {
      const run = new pkg.CodesignRun({
        seed: 4, initial_designs: 2, designs: 4, episodes: 2, env: { episode_steps: 25 },
        sac: { hidden: [16, 16], batch_size: 16, learning_starts: 10 }, pso: { particles: 8, iterations: 5 },
      });
      const job = new pkg.DesignJob(run.nextJobs()[0]);
      return { run, job };
    },
    sane: ({ run, job }) => {
      assertSane(run.nextJobs().length === 2, 'nextJobs()');
      assertSane(run.progress().designs_total === 6, 'progress()');
      assertSane(typeof job.advance(1).done === 'boolean', 'job.advance(1)');
      assertSane(job.pose().length === 24, 'job.pose()');
    },
    cases: [
      ...counts('CodesignRun.train', 'max', ({ run }, v) => run.train(v), 1_000_000),
      ...each('wrong types', 'CodesignRun.surrogate', 'design', NOT_ARRAYS, ({ run }, v) => run.surrogate(v)),
      ...strings('CodesignRun.resume', 'json', (_, v, pkg) => pkg.CodesignRun.resume(v), JSON_ARG),
      ...strings('CodesignRun.resumeSliced', 'json', (_, v, pkg) => pkg.CodesignRun.resumeSliced(v), { category: 'traps' }),
      ...each('wrong types', 'CodesignRun.submit', 'transitions', [['no transitions', { id: 0, returns: [] }], ['transitions: [1]', { id: 0, returns: [], transitions: [1] }]], ({ run }, v) => run.submit(v)),
      ...each('wrong types', 'CodesignRun.submit', 'id', [['id: -1', { id: -1, returns: [], transitions: new Float32Array(0) }], ['id: NaN', { id: NaN, returns: [], transitions: new Float32Array(0) }]], ({ run }, v) => run.submit(v)),
      ...counts('DesignJob.advance', 'steps', ({ job }, v) => job.advance(v), 10_000),
      ...each('wrong types', 'new DesignJob', 'seed', [['seed: -1', -1], ['seed: 0.5', 0.5], ["seed: 'abc'", 'abc']], ({ run }, v, pkg) => new pkg.DesignJob({ ...run.nextJobs()[0], seed: v })),
      ...each('wrong types', 'new DesignJob', 'kind', [['kind: 42', 42]], ({ run }, v, pkg) => new pkg.DesignJob({ ...run.nextJobs()[0], kind: v })),
      ...each('traps', 'new DesignJob', 'replay buffer of', [['episodes: 6135668', 6_135_668]], ({ run }, v, pkg) => new pkg.DesignJob({ ...run.nextJobs()[0], episodes: v })),
      ...configs('new CodesignRun', 'replay buffer of', (pkg, v) => new pkg.CodesignRun(v), [
        ['a population buffer of 153391690', { sac: { buffer_size: 153_391_690 } }],
      ], 'traps'),
      ...each('silent acceptances', 'CodesignRun.submit', 'another run', [
        ["run: 'another'", 'another'],
        ['no run', undefined],
      ], ({ run }, v) => {
        const spec = run.nextJobs()[0];
        run.submit({ run: v, id: spec.id, seed: spec.seed, returns: [0, 0], transitions: new Float32Array(0) });
      }),
      // Job 0's result handed in as job 1 (same run, same size): only its seed tells.
      ...each('silent acceptances', 'CodesignRun.submit', 'another job', [['job 0\'s result as job 1', null]], ({ run }, _, pkg) => {
        const [first, second] = run.nextJobs();
        const job = new pkg.DesignJob(first);
        while (!job.done()) job.advance(10_000);
        run.submit({ ...job.result(), id: second.id });
      }),
      ...configs('new CodesignRun', 'config', (pkg, v) => new pkg.CodesignRun(v), NOT_PLAIN),
      ...nonFinite('new CodesignRun', (pkg, v) => new pkg.CodesignRun(v), ['trust_region', 'population_updates', 'sac.target_entropy', 'sac.learning_rate', 'env.episode_steps', 'pso.particles']),
      ...configs('new CodesignRun', 'preset', (pkg, v) => new pkg.CodesignRun(v), [
        ['the paper preset beside other fields', { preset: 'paper', designs: -1, nonsense: true }],
        ['the paper preset beside a seed', { preset: 'paper', seed: 3 }],
        ['an unknown preset', { preset: 'fast' }],
        ['preset: 42', { preset: 42 }],
      ]),
      ...configs('new CodesignRun', 'designs', (pkg, v) => new pkg.CodesignRun(v), [['designs: -1', { designs: -1 }], ['designs: 1.5', { designs: 1.5 }]]),
      ...configs('new CodesignRun', 'nonsense', (pkg, v) => new pkg.CodesignRun(v), [['nonsense: true', { nonsense: true }]]),
      ...configs('new CodesignRun', 'proposer', (pkg, v) => new pkg.CodesignRun(v), [["proposer: 'genetic'", { proposer: 'genetic' }]]),
      ...configs('new CodesignRun', 'sac', (pkg, v) => new pkg.CodesignRun(v), [['sac: a Map', { sac: new Map() }], ['sac: 1', { sac: 1 }]]),
    ],
  },
  // The Gymnasium-style environments (issue 14). Seeds go up to 2^53 - 1, so 2^32 is one.
  'Env (maze: Discrete)': {
    make: (pkg) => { const env = new pkg.Env('maze', { max_steps: 50 }); env.reset({ seed: 0 }); return env; },
    sane: (env) => {
      env.reset({ seed: 1 });
      assertSane(Number.isInteger(env.step(2).obs), 'step(2)');
    },
    cases: [
      ...each('wrong types', 'Env.step', 'action', BAD_INTEGERS, (env, v) => env.step(v), [['3 (n)', 3]]),
      ...each('wrong types', 'Env.reset', 'seed', BAD_SEEDS.filter(([shown]) => shown !== 'undefined'), (env, v) => env.reset({ seed: v })),
      ...each('wrong types', 'Env.reset', 'options', [['42', 42], ["'abc'", 'abc'], ['true', true]], (env, v) => env.reset(v)),
      ...strings('new Env', 'name', (_, v, pkg) => new pkg.Env(v), NAME_ARG),
      ...each('wrong types', 'new Env', 'environment', [["'mase'", 'mase']], (_, v, pkg) => new pkg.Env(v)),
      ...configs('new Env', 'config', (pkg, v) => new pkg.Env('maze', v), NOT_PLAIN),
      ...configs('new Env', 'max_step', (pkg, v) => new pkg.Env('maze', v), [['max_step: 3', { max_step: 3 }]]),
      ...configs('new Env', 'max_steps', (pkg, v) => new pkg.Env('maze', v), [['max_steps: 0', { max_steps: 0 }], ['max_steps: -1', { max_steps: -1 }], ['max_steps: 1.5', { max_steps: 1.5 }]]),
      ...nonFinite('new Env (crawler)', (pkg, v) => new pkg.Env('crawler', v), ['max_steps', 'crawler.max_torque']),
    ],
  },

  'Env (pendulum: Box)': {
    make: (pkg) => { const env = new pkg.Env('pendulum'); env.reset({ seed: 0 }); return env; },
    sane: (env) => assertSane(env.step([0.5]).obs.length === 3, 'step([0.5])'),
    cases: [
      ...each('wrong types', 'Env.step', 'action', NOT_ARRAYS, (env, v) => env.step(v), [['[NaN]', [NaN]], ['[Infinity]', [Infinity]], ['[1, 2]', [1, 2]], ['[]', []]]),
    ],
  },

  EnvBatch: {
    make: (pkg) => { const batch = new pkg.EnvBatch('cartpole', {}, 2); batch.reset(0); return batch; },
    sane: (batch) => assertSane(batch.step([1, 0]).rewards.length === 2, 'step([1, 0])'),
    cases: [
      ...counts('new EnvBatch', 'n', (_, v, pkg) => new pkg.EnvBatch('cartpole', {}, v), 4096),
      ...each('silent acceptances', 'new EnvBatch', 'n', [['0', 0]], (_, v, pkg) => new pkg.EnvBatch('cartpole', {}, v)),
      ...each('wrong types', 'EnvBatch.step', 'actions', NOT_ARRAYS, (batch, v) => batch.step(v), [['[1]', [1]], ['[1, 2]', [1, 2]], ['[1, NaN]', [1, NaN]]]),
      ...each('wrong types', 'EnvBatch.reset', 'seed', BAD_SEEDS, (batch, v) => batch.reset(v)),
      ...counts('EnvBatch.render', 'index', (batch, v) => batch.render(v), 1),
    ],
  },

  Experiment: {
    make: (pkg) => new pkg.Experiment({ seeds: [1, 2], metric: 'steps', resamples: 20, permutations: 20 }),
    sane: (experiment) => {
      const before = experiment.steps();
      experiment.advance(10);
      assertSane(experiment.steps() === before + 10, 'advance(10)');
      assertSane(experiment.summary().settings[0].runs.length === 2, 'summary()');
    },
    cases: [
      ...counts('Experiment.advance', 'steps', (experiment, v) => experiment.advance(v), 1_000_000),
      ...each('wrong types', 'Experiment.summarizeRuns', 'runs', [...NOT_ARRAYS.slice(0, 4), ['[42]', [42]], ['null', null]],
        (_, v, pkg) => pkg.Experiment.summarizeRuns({ seeds: [1] }, v)),
      ...configs('new Experiment', 'config', (pkg, v) => new pkg.Experiment(v), NOT_PLAIN),
      ...nonFinite('new Experiment', (pkg, v) => new pkg.Experiment({ seeds: [1], ...v }), ['resamples', 'seed', 'threshold.value']),
    ],
  },
};
