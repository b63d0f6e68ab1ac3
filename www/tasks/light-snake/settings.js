// What both sides of the light snake use: the worker's task modules (worker.js, student.js) and
// the view, which paces its clock by it before the worker has started. No side effects, nothing
// of the worker's, so importing it pulls no worker code into the page.

// One step of the page's clock is STEP_SECONDS of simulated time, so 200 steps/s is real time
// whatever the physics dt.
export const STEP_SECONDS = 1 / 200;
