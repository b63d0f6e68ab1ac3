// The experiment summary's worker: its own wasm instance of the package, so the bootstrap over
// every run's history never runs on the page's thread. It answers {id, request} (runs/panel.js
// `request()`) with {id, summary}: one Rust experiment summary per metric (summarize.js), or
// {id, error}. A package without the summary is an error saying so: the page then draws no band
// rather than one of its own.
import init, * as wasm from '../wasm.js';
import { summarize } from './summarize.js';

const ready = init();

self.onmessage = async ({ data: { id, request } }) => {
  try {
    await ready;
    self.postMessage({ id, summary: summarize(wasm, request) });
  } catch (err) {
    self.postMessage({ id, error: err?.message ?? String(err) });
  }
};
