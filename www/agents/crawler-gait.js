// A hand-written controller for the crawler: <snake-lab task="crawler" agent="agents/crawler-gait.js">.
// obs holds the five joint angles (rad); the action is five joint rates in [-1, 1] rad/s. A
// travelling wave: each joint bends towards a target a little ahead of its front neighbour's,
// so the chain rolls forward (+x) like a caterpillar, about 10 m in 100 steps. No learning:
// there is no learn().
const JOINTS = 5;
const PERIOD = 8; // steps (0.5 s each) per wave
const PHASE = 1.2; // radians between neighbouring joints
const AMPLITUDE = 1.2; // rad

export function act(obs, info) {
  const t = (2 * Math.PI * info.step) / PERIOD;
  const rates = new Float32Array(JOINTS);
  for (let j = 0; j < JOINTS; j++) {
    const target = AMPLITUDE * Math.sin(t + PHASE * j);
    rates[j] = Math.max(-1, Math.min(1, 2 * (target - obs[j])));
  }
  return rates;
}
