// A finished trial's `trial` event (events.js), from its history record: the same event whether
// the lab's Q-learner (worker.js) or a student's agent (student.js) ran the trial.
export function trialEvent(t) {
  return {
    type: 'trial',
    detail: { trial: t.trial, mode: t.mode, arena: t.arena, decisions: t.decisions, reward: t.total_reward, seconds: t.seconds, end: t.end },
  };
}
