// A finished trial's `trial` event (events.js) for a student's agent (student.js), from its
// history record: the same event Rust sends for the lab's Q-learner
// (src/lab/contract/page/light_snake.rs).
export function trialEvent(t) {
  return {
    type: 'trial',
    detail: { trial: t.trial, mode: t.mode, arena: t.arena, decisions: t.decisions, reward: t.total_reward, seconds: t.seconds, end: t.end },
  };
}
