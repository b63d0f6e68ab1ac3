// Tabular Q-learning for the maze, in plain JS: <snake-lab task="maze" agent="agents/maze-q-learning.js">.
// The lab calls act(obs, info) each step, learn(transition) after it and reset({greedy}) at
// each episode's start; obs is the robot's state (0..7: its three wall sensors), the action
// 0 turn left, 1 turn right, 2 forward.
const STATES = 8, ACTIONS = 3;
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

// Called as each episode starts; greedy ones (watching the policy) do not count.
export function reset({ greedy }) {
  if (!greedy) epsilon = Math.max(0.01, epsilon * 0.95); // explore less with every episode
}

// The table, for the lab's Q-table view.
export function values() {
  return q;
}
