// Tabular Q-learning for the Snake game: <snake-lab task="snake-game" agent="agents/snake-q-learning.js">.
// obs is the 11-bit state (danger, heading, food direction) as one number, 0..2047; the action
// is 0 straight, 1 turn left, 2 turn right. One row of three values per state.
const STATES = 2048, ACTIONS = 3;
const alpha = 0.1, gamma = 0.95;
const q = new Float64Array(STATES * ACTIONS);
export let epsilon = 1.0;

function greedy(s) {
  let best = 0;
  for (let a = 1; a < ACTIONS; a++) if (q[s * ACTIONS + a] > q[s * ACTIONS + best]) best = a;
  return best;
}

export function act(obs, info) {
  if (!info.greedy && Math.random() < epsilon) return Math.floor(Math.random() * ACTIONS);
  return greedy(obs);
}

export function learn({ obs, action, reward, nextObs, terminated }) {
  const target = terminated ? reward : reward + gamma * q[nextObs * ACTIONS + greedy(nextObs)];
  q[obs * ACTIONS + action] += alpha * (target - q[obs * ACTIONS + action]);
}

// Called as each game starts; greedy games (the race board, evaluations) do not count.
export function reset({ greedy: watching }) {
  if (!watching) epsilon = Math.max(0.01, epsilon * 0.995);
}

// The table, for the lab's Q-value view.
export function values() {
  return q;
}
