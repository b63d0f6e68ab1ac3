// What both sides of the crawler use: the worker's task modules (worker.js, student.js) and the
// view, which reads them before the worker has started (its clock and menus). No side effects,
// nothing of the worker's, so importing it pulls no worker code into the page.

// One step of the page's clock is one action: STEP_SECONDS of simulated time, so 2 steps/s is
// real time.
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
