// The experiment summary's worker: its own wasm instance of the package, so the bootstrap over
// every run's history never runs on the page's thread. It keeps every run's records (a copy of
// the page's, handed over piece by piece: plan.js `RunRecords.news`) and answers {id, request}
// (runs/panel.js `request()`) with {id, result}: one Rust experiment summary per metric over
// the runs' histories (summarize.js), or {id, error}. A package without the summary is an error
// saying so: the page then draws no band rather than one of its own. It also answers
// {id, plan} (a comparison's `{lab, config, seeds, sweep}`) with {id, result}: each run's
// config as the Rust plan builds it (summarize.js `runConfigs`).
import init, * as wasm from '../wasm.js';
import { RunRecords } from './plan.js';
import { recordFields, runConfigs, summarize } from './summarize.js';

const ready = init();
let kept = null;
// The lab's record fields in its order, per experiment (a lab is built once to read them).
let fields = null;

self.onmessage = async ({ data: { id, request, plan } }) => {
  try {
    if (plan) {
      await ready;
      self.postMessage({ id, result: runConfigs(wasm, plan) });
      return;
    }
    const { records, news, x, runSeeds, runSettings, steps, ...rest } = request;
    if (kept?.id !== records) {
      kept = Object.assign(new RunRecords(runSeeds.length, x), { id: records });
      fields = null;
    }
    kept.append(news);
    await ready;
    fields ??= recordFields(wasm, rest.lab, rest.config, rest.seeds[0]);
    self.postMessage({ id, result: summarize(wasm, { ...rest, runs: kept.histories(runSeeds, steps, runSettings) }, fields) });
  } catch (err) {
    self.postMessage({ id, error: err?.message ?? String(err) });
  }
};
