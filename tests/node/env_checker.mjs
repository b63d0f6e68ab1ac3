// A JS version of Gymnasium's environment checker (gymnasium.utils.env_checker.check_env) for
// the package's `Env`: spaces well formed, reset and step return what the spaces and the
// contract say, the same seed gives the same trajectory and another seed another one, reset
// without a seed works, and an
// ended episode (or one never started) refuses `step` until `reset`. `checkEnv` throws an Error
// naming the env and the check that failed.

/** A small seeded generator (mulberry32) for the checker's actions. */
export function seededRandom(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** Whether `x` belongs to `space`: an integer in 0..n, or a Float32Array inside the box. */
export function contains(space, x) {
  if (space.type === 'Discrete') return Number.isInteger(x) && x >= 0 && x < space.n;
  if (!(x instanceof Float32Array) || x.length !== space.shape[0]) return false;
  return x.every((v, i) => v >= space.low[i] && v <= space.high[i]);
}

/** A random member of `space`, from `random` (a () → [0, 1) function). */
export function sample(space, random) {
  if (space.type === 'Discrete') return Math.floor(random() * space.n);
  return Float32Array.from(space.low, (lo, i) => {
    const hi = space.high[i];
    const [a, b] = [Number.isFinite(lo) ? lo : -1, Number.isFinite(hi) ? hi : 1];
    return a + (b - a) * random();
  });
}

function checkSpace(what, space) {
  if (space.type === 'Discrete') {
    if (!Number.isInteger(space.n) || space.n < 1) throw new Error(`${what}: Discrete n must be a positive integer, got ${space.n}`);
    if (space.dtype !== 'int64') throw new Error(`${what}: Discrete dtype must be 'int64', got ${space.dtype}`);
    return;
  }
  if (space.type !== 'Box') throw new Error(`${what}: type must be 'Discrete' or 'Box', got ${space.type}`);
  const [d] = space.shape;
  if (space.shape.length !== 1 || !Number.isInteger(d) || d < 1) throw new Error(`${what}: Box shape must be [d], got ${JSON.stringify(space.shape)}`);
  for (const bound of ['low', 'high']) {
    if (!(space[bound] instanceof Float32Array) || space[bound].length !== d) throw new Error(`${what}: ${bound} must be a Float32Array of ${d}`);
  }
  if (space.dtype !== 'float32') throw new Error(`${what}: Box dtype must be 'float32', got ${space.dtype}`);
  space.low.forEach((lo, i) => {
    if (!(lo <= space.high[i])) throw new Error(`${what}: low[${i}] ${lo} > high[${i}] ${space.high[i]}`);
  });
}

function checkInfo(what, info) {
  if (typeof info !== 'object' || info === null || Array.isArray(info)) throw new Error(`${what}: info must be an object`);
  if (!Number.isInteger(info.elapsed) || info.elapsed < 0) throw new Error(`${what}: info.elapsed must be a step count`);
}

function checkStep(what, env, step) {
  for (const key of ['obs', 'reward', 'terminated', 'truncated', 'info']) {
    if (!(key in step)) throw new Error(`${what}: step result lacks '${key}'`);
  }
  if (!contains(env.observationSpace, step.obs)) throw new Error(`${what}: step obs ${step.obs} is outside the observation space`);
  if (typeof step.reward !== 'number' || !Number.isFinite(step.reward)) throw new Error(`${what}: reward must be a finite number, got ${step.reward}`);
  for (const flag of ['terminated', 'truncated']) {
    if (typeof step[flag] !== 'boolean') throw new Error(`${what}: ${flag} must be a boolean, got ${step[flag]}`);
  }
  checkInfo(what, step.info);
}

/** Equal bit for bit: numbers by Object.is, arrays element-wise. */
function same(a, b) {
  if (ArrayBuffer.isView(a) && ArrayBuffer.isView(b)) return a.length === b.length && a.every((v, i) => Object.is(v, b[i]));
  return Object.is(a, b);
}

/** Runs `steps` seeded random steps from `reset({seed})`, resetting (unseeded) after an end. */
export function rollout(env, seed, steps) {
  const random = seededRandom(seed);
  const records = [env.reset({ seed }).obs];
  for (let t = 0; t < steps; t++) {
    const step = env.step(sample(env.actionSpace, random));
    records.push(step.obs, step.reward, step.terminated, step.truncated);
    if (step.terminated || step.truncated) records.push(env.reset().obs);
  }
  return records;
}

function expectThrow(what, fn, pattern) {
  try {
    fn();
  } catch (err) {
    if (pattern && !pattern.test(String(err?.message))) throw new Error(`${what}: threw '${err?.message}', expected ${pattern}`);
    return;
  }
  throw new Error(`${what}: did not throw`);
}

/**
 * Checks `make()`'s env (a fresh one per check) against Gymnasium's contract; throws on the
 * first failure. `steps` random steps per trajectory.
 */
export function checkEnv(make, { seed = 0, steps = 50 } = {}) {
  const env = make();
  const what = `env '${env.name}'`;
  checkSpace(`${what} observationSpace`, env.observationSpace);
  checkSpace(`${what} actionSpace`, env.actionSpace);
  expectThrow(`${what} step before reset`, () => env.step(sample(env.actionSpace, Math.random)), /reset/);

  const first = env.reset({ seed });
  checkInfo(`${what} reset`, first.info);
  if (first.info.elapsed !== 0) throw new Error(`${what}: reset info.elapsed must be 0`);
  if (!contains(env.observationSpace, first.obs)) throw new Error(`${what}: reset obs ${first.obs} is outside the observation space`);
  const unseeded = env.reset();
  if (!contains(env.observationSpace, unseeded.obs)) throw new Error(`${what}: reset() without a seed gave obs outside the space`);
  const frame = env.render();
  if (!(frame instanceof Float32Array) || frame.length === 0) throw new Error(`${what}: render() must return a non-empty Float32Array`);
  for (const [key, layout] of Object.entries(env.renderLayout())) {
    if (!Number.isInteger(layout.length) || typeof layout.fields !== 'object') throw new Error(`${what}: renderLayout().${key} is not a record layout`);
  }

  // Every step well formed; an ended episode refuses step until reset.
  env.reset({ seed });
  const random = seededRandom(seed + 1);
  let ended = 0;
  for (let t = 0; t < steps; t++) {
    const step = env.step(sample(env.actionSpace, random));
    checkStep(`${what} step ${t}`, env, step);
    if (step.terminated || step.truncated) {
      ended++;
      expectThrow(`${what} step after the episode ended`, () => env.step(sample(env.actionSpace, random)), /reset/);
      env.reset();
    }
  }

  // Actions outside the action space are refused with an error naming the argument.
  const space = env.actionSpace;
  env.reset({ seed });
  const bad = space.type === 'Discrete' ? [space.n, -1, 0.5, NaN, 'a'] : [new Float32Array(space.shape[0] + 1), [NaN, ...new Array(space.shape[0] - 1).fill(0)], 3];
  for (const action of bad) expectThrow(`${what} step(${String(action)})`, () => env.step(action), /action/);

  // Same seed, same trajectory; another seed, another one (a seedless robot differs by its actions).
  const a = rollout(make(), seed, steps);
  const b = rollout(make(), seed, steps);
  if (a.length !== b.length || !a.every((x, i) => same(x, b[i]))) throw new Error(`${what}: the same seed gave two different trajectories`);
  const c = rollout(make(), seed + 1, steps);
  if (a.length === c.length && a.every((x, i) => same(x, c[i]))) throw new Error(`${what}: another seed gave the same trajectory`);
  return { ended };
}
