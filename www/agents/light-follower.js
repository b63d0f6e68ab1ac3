// A hand-written light follower for the light snake: <snake-lab task="light-snake" agent="agents/light-follower.js">.
// Every 2.5 s the lab asks act(obs, info) for one decision. obs is the robot's state,
// light * 5 + tail: `light` is Table I's bin of where the light is seen (0 far right … 3 ahead
// … 6 far left) and `tail` Table II's tail angle (0 = −50°, 1 = −25°, 2 = 0°, 3 = +25°, 4 = +50°).
// The action moves the tail: 0 by −25°, 1 holds it, 2 by +25°.
// The paper's reward pays for the light a little to the right (bin 1) with the tail at −25°, so:
// light too far right → tail to −50° (curve towards it); in bin 1 → −25° (circle it); further
// ahead or left → tail to 0° (curve away). No learning: there is no learn().
const TAILS = 5;

function tailFor(light) {
  if (light === 0) return 0;
  if (light === 1) return 1;
  return 2;
}

export function act(obs) {
  const light = Math.floor(obs / TAILS);
  const tail = obs % TAILS;
  const wanted = tailFor(light);
  if (tail < wanted) return 2;
  if (tail > wanted) return 0;
  return 1;
}
