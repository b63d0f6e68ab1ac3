// What the crawler's view reads before the worker has started (its speed menu and trace
// length). No side effects, nothing of the worker's, so importing it pulls no worker code
// into the page.

// One step of the page's clock is one action: the default `CrawlerConfig.action_seconds` of
// simulated time, so 2 steps/s is real time. Only the speed menu, built before the lab exists,
// reads it; the lab's own clock is `info.stepSeconds` (`info.clock.stepSeconds`), from Rust.
export const STEP_SECONDS = 0.5;
// Fig. 4 shows the first 100 steps.
export const TRACE_STEPS = 100;
