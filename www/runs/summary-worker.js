// The experiment summary's worker: its own wasm instance of the package, so the bootstrap over
// every run's history never runs on the page's thread. It keeps every run's records (a copy of
// the page's, handed over piece by piece: plan.js `RunRecords.news`) and answers {id, request}
// (runs/panel.js `request()`) with {id, summary}: one Rust experiment summary per metric over
// the runs' histories (summarize.js), or {id, error}. A package without the summary is an error
// saying so: the page then draws no band rather than one of its own.
import init, * as wasm from '../wasm.js';
import { RunRecords } from './plan.js';
import { recordFields, summarize } from './summarize.js';

const ready = init();
let kept = null;
// The lab's record fields in its order, per experiment (a lab is built once to read them).
let fields = null;

self.onmessage = async ({ data: { id, request } }) => {
  try {
    const { records, news, x, seeds, steps, ...rest } = request;
    if (kept?.id !== records) {
      kept = Object.assign(new RunRecords(seeds.length, x), { id: records });
      fields = null;
    }
    kept.append(news);
    await ready;
    fields ??= recordFields(wasm, rest.lab, rest.config, seeds[0]);
    self.postMessage({ id, summary: summarize(wasm, { ...rest, seeds, runs: kept.histories(seeds, steps) }, fields) });
  } catch (err) {
    self.postMessage({ id, error: err?.message ?? String(err) });
  }
};
