// Tabular Q-learning for the maze, in plain JS: <snake-lab task="maze" agent="agents/maze-q-learning.js">.
// The lab calls act(obs, info) each step, learn(transition) after it and reset({greedy}) at
// each episode's start; obs is the robot's state (0..7: its three wall sensors), the action
// 0 turn left, 1 turn right, 2 forward.
// Three sensors alone look the same in many places, and a greedy policy on them can go round in
// a loop for ever; adding the robot's previous action to its state tells most of them apart.
// Exploration draws from a seeded generator (mulberry32) rather than Math.random, so that the
// same run of the lab trains the same table every time.
const SENSED = 8, ACTIONS = 3, STATES = SENSED * ACTIONS;
let seed = 1;
function random() {
  seed = (seed + 0x6d2b79f5) >>> 0;
  let t = Math.imul(seed ^ (seed >>> 15), seed | 1);
  t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
}
const alpha = 0.1, gamma = 0.95;
const q = new Float64Array(STATES * ACTIONS);
export let epsilon = 1.0;
let previous = 2; // the action before this one (forward at the start)
let state = 0; // the state the last action was taken in

function greedy(s) {
  let best = 0;
  for (let a = 1; a < ACTIONS; a++) if (q[s * ACTIONS + a] > q[s * ACTIONS + best]) best = a;
  return best;
}

export function act(obs, info) {
  state = obs * ACTIONS + previous;
  const explore = !info.greedy && random() < epsilon;
  previous = explore ? Math.floor(random() * ACTIONS) : greedy(state);
  return previous;
}

export function learn({ action, reward, nextObs, terminated }) {
  const next = nextObs * ACTIONS + action;
  const target = terminated ? reward : reward + gamma * q[next * ACTIONS + greedy(next)];
  q[state * ACTIONS + action] += alpha * (target - q[state * ACTIONS + action]);
}

// Called as each episode starts; greedy ones (watching the policy) do not count.
export function reset({ greedy }) {
  previous = 2;
  if (!greedy) epsilon = Math.max(0.01, epsilon * 0.95); // explore less with every episode
}

// The lab's Q-table view shows one row per sensor state: the best value over previous actions.
export function values() {
  const view = new Float64Array(SENSED * ACTIONS);
  for (let o = 0; o < SENSED; o++) {
    for (let a = 0; a < ACTIONS; a++) {
      view[o * ACTIONS + a] = Math.max(...[0, 1, 2].map((p) => q[(o * ACTIONS + p) * ACTIONS + a]));
    }
  }
  return view;
}
