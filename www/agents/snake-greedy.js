// A greedy Snake player, no learning: <snake-lab task="snake-game" agent="agents/snake-greedy.js">.
// obs is the usual 11-bit state as one number: bits 0–2 say whether going straight, left or
// right kills the snake this move; bits 3–6 its heading (up, right, down, left); bits 7–10
// where the food is (left of, right of, above, below the head). The action is 0 straight,
// 1 turn left, 2 turn right. Rule: of the moves that do not kill it, take one that goes towards
// the food, else any safe one. It never looks further than one move, so it can trap itself.
const STEPS = [[-1, 0], [0, 1], [1, 0], [0, -1]]; // (row, column) change of each heading
const bit = (obs, i) => (obs >> i) & 1;

export function act(obs) {
  const heading = [0, 1, 2, 3].find((h) => bit(obs, 3 + h));
  const food = { left: bit(obs, 7), right: bit(obs, 8), up: bit(obs, 9), down: bit(obs, 10) };
  const towardsFood = (action) => {
    const turned = [heading, (heading + 3) % 4, (heading + 1) % 4][action]; // straight, left, right
    const [dRow, dCol] = STEPS[turned];
    return (dRow < 0 && food.up) || (dRow > 0 && food.down) || (dCol < 0 && food.left) || (dCol > 0 && food.right);
  };
  const safe = [0, 1, 2].filter((action) => !bit(obs, action));
  return safe.find(towardsFood) ?? safe[0] ?? 0;
}
