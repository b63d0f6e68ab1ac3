// The experiment summary's worker: its own wasm instance of the package, so the bootstrap over
// every run's history never runs on the page's thread. It answers
//   {id, request: {lab, metric, x, runs: [{seed, first, values}], curveEvery, resamples, seed, finalRecords}}
// with {id, summary} (what the package's Rust experiment summary returns) or {id, error}.
//
// THE SEAM: the statistics are the package's, never this page's. `summarizeRuns` is the pure
// wasm function over recorded per-run histories (issue 25, item 3); a package without it is
// answered with an error saying so, and the page draws no band rather than one of its own.
import init, * as wasm from '../wasm.js';

const ready = init();

self.onmessage = async ({ data: { id, request } }) => {
  try {
    await ready;
    if (typeof wasm.summarizeRuns !== 'function') throw new Error('this build of the package has no summarizeRuns (the Rust experiment summary over recorded runs), so no band is drawn');
    self.postMessage({ id, summary: wasm.summarizeRuns(request) });
  } catch (err) {
    self.postMessage({ id, error: err?.message ?? String(err) });
  }
};
