// Shared by the co-design browser test and bench/chromium_codesign.mjs (not a test file itself):
// the page's animation-frame intervals over a stretch of time, as a user would feel them.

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
