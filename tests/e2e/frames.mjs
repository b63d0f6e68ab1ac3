// Shared by the co-design browser test and bench/chromium_codesign.mjs (not a test file itself):
// the page's animation-frame intervals over a stretch of time, as a user would feel them; and
// the machine-independent checks the page tests make of the element's clock.
import assert from 'node:assert/strict';

// Starts recording every requestAnimationFrame interval in `page`.
export function recordFrames(page) {
  return page.evaluate(() => {
    window.frameIntervals = [];
    window.stopFrames = false;
    window.framesFrom = performance.now();
    let last = window.framesFrom;
    const tick = (now) => {
      window.frameIntervals.push(now - last);
      last = now;
      if (!window.stopFrames) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
}

// Stops recording; `{frames, median, p95, max, spanMs}` in ms (`spanMs`: the recorded stretch).
export function frameStats(page) {
  return page.evaluate(() => {
    window.stopFrames = true;
    const t = window.frameIntervals.slice(1).sort((a, b) => a - b);
    const at = (q) => Number(t[Math.min(t.length - 1, Math.floor(q * t.length))].toFixed(1));
    return { frames: t.length, median: at(0.5), p95: at(0.95), max: at(1), spanMs: Math.round(performance.now() - window.framesFrom) };
  });
}

// Resolves after the page has drawn `n` more animation frames: a window of time measured by the
// page's own clock, to check that something did not happen within it.
export function animationFrames(page, n) {
  return page.evaluate((count) => new Promise((resolve) => {
    let seen = 0;
    const tick = () => (++seen >= count ? resolve() : requestAnimationFrame(tick));
    requestAnimationFrame(tick);
  }), n);
}

// Lets the lab `sel` (training at a finite speed) draw `n` more frames of its clock's, counting
// the page's animation frames meanwhile: `{steps, at}`, each drawn frame's `stepsDone` and the
// number of animation frames begun before it was drawn. Rejects with what it saw if the frames
// have not come after `timeout` ms.
export function drawsWhileTraining(page, sel, n, { timeout = 30000 } = {}) {
  return page.evaluate(([sel, n, timeout]) => new Promise((resolve, reject) => {
    const view = document.querySelector(sel).view;
    const own = Object.hasOwn(view, 'onFrame') ? view.onFrame : null;
    const onFrame = view.onFrame;
    const seen = { steps: [], at: [] };
    let animationFrames = 0;
    let done = false;
    const finish = (settle, value) => {
      done = true;
      if (own) view.onFrame = own;
      else delete view.onFrame;
      settle(value);
    };
    const tick = () => {
      if (done) return;
      animationFrames += 1;
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
    setTimeout(() => done || finish(reject, new Error(`${n} frames not drawn: ${JSON.stringify(seen)}`)), timeout);
    view.onFrame = (frame) => {
      onFrame.call(view, frame);
      // A command's reply carries a frame too, but no steps of the clock's.
      if (done || frame.stepsDone === undefined) return;
      seen.steps.push(frame.stepsDone);
      seen.at.push(animationFrames);
      if (seen.steps.length >= n) finish(resolve, seen);
    };
  }), [sel, n, timeout]);
}

// What a page that keeps drawing while it trains shows drawsWhileTraining, however fast the
// machine: every drawn frame ran steps, and an animation frame began between any two (at a
// finite speed the clock sends its next request from the first animation frame after a reply
// lands, so the replies are paced by the page's frames, never a burst between two of them).
export function assertDrawsWhileTraining({ steps, at }, what) {
  assert.ok(steps.every((s) => s > 0), `${what}: a drawn frame ran no steps: ${steps.join(', ')}`);
  const unpaced = at.findIndex((n, i) => i > 0 && n <= at[i - 1]);
  assert.equal(unpaced, -1, `${what}: frames drawn with no animation frame between them (animation frames before each: ${at.join(', ')})`);
}
