// Shared by the task workers: answer an advance request in chunks, stopping early once
// `sliceMs` is spent so the page gets a frame at least that often.

// `run(n)` does at most `n` steps and returns how many it did; `frame()` is the task's frame.
export function advanceWithin({ steps, sliceMs = 25 }, chunk, run, frame) {
  const t0 = performance.now();
  let done = 0;
  while (done < steps) {
    done += run(Math.min(steps - done, chunk));
    if (performance.now() - t0 >= sliceMs) break;
  }
  const result = frame();
  result.stepsDone = done;
  result.elapsedMs = performance.now() - t0;
  return result;
}
