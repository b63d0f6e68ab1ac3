// The light snake's clock unit for the view, which paces its clock by it before the worker has
// started, and for the student runner (student.js); the lab's own run takes the same unit from
// Rust (`TaskLab.info().clock.stepSeconds`; tests/node/task_lab_package.test.mjs checks that they
// agree). No side effects, nothing of the worker's, so importing it pulls no worker code into
// the page.

// One step of the page's clock is STEP_SECONDS of simulated time, so 200 steps/s is real time
// whatever the physics dt.
export const STEP_SECONDS = 1 / 200;
