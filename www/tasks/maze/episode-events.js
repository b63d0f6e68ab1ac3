// A finished training episode's events (events.js) for a student's agent (student.js): `episode`,
// and `goal` if it reached the exit; the same events Rust sends for the lab's Q-learner
// (src/lab/contract/page/maze.rs).
export function episodeEvents({ episode, steps, reward, reached_goal: reached, epsilon }) {
  const finished = { type: 'episode', detail: { episode, steps, reward, reachedGoal: reached === 1, epsilon } };
  return reached === 1 ? [finished, { type: 'goal', detail: { episode, steps } }] : [finished];
}
