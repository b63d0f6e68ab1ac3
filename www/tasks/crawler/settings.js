// What both sides of the crawler use: the student's task module and the view, which reads them
// before the worker has started (its speed menu and preset menu). No side effects, nothing of the
// worker's, so importing it pulls no worker code into the page.

// One step of the page's clock is one action: the default `CrawlerConfig.action_seconds` of
// simulated time, so 2 steps/s is real time. Only the speed menu, built before the lab exists,
// reads it; the lab's own clock is `info.stepSeconds` (`info.clock.stepSeconds`), from Rust.
export const STEP_SECONDS = 0.5;
// The preset menu's values and the Rust presets they stand for.
export const PRESETS = { browser: 'crawler', paper: 'paper' };
// Fig. 4 shows the first 100 steps.
export const TRACE_STEPS = 100;

// The training budget (in steps) from a config, a saved lab or the budget control.
export function checkBudget(value) {
  const budget = Number(value);
  if (!Number.isFinite(budget) || budget < 0) throw new Error(`budget must be a number of steps >= 0, got '${value}'`);
  return budget;
}
