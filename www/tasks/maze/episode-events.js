// A finished training episode's events (events.js): `episode`, and `goal` if it reached the exit;
// the same events whether the lab's Q-learner (worker.js) or a student's agent (student.js) ran it.
export function episodeEvents({ episode, steps, reward, reached_goal: reached, epsilon }) {
  const finished = { type: 'episode', detail: { episode, steps, reward, reachedGoal: reached === 1, epsilon } };
  return reached === 1 ? [finished, { type: 'goal', detail: { episode, steps } }] : [finished];
}
