// The page's summary request put to the package: one Rust experiment summary per learning
// chart's metric over the runs' recorded histories. Shared by the summary worker
// (summary-worker.js) and the browser test, which checks the band against the package in Node
// through the same call. No statistics here: every number comes from `wasm.summarizeRuns`.

// `wasm`: the package's exports; `request`: the panel's (runs/panel.js `request()`): `lab`, the
// first run's lab `config` less its seed, `seeds`, `metrics`, `curveEvery`, `resamples`,
// `finalRecords`, `seed`, and `runs` (each `{seed, steps, first, fields: {name: values}}`).
export function summarize(wasm, request) {
  if (typeof wasm.summarizeRuns !== 'function') {
    throw new Error('this build of the package has no summarizeRuns (the Rust experiment summary over recorded runs), so no band is drawn');
  }
  const { lab, config, seeds, metrics, curveEvery, resamples, finalRecords, seed, runs } = request;
  return metrics.map((metric) => wasm.summarizeRuns(
    { lab, config, seeds, metric, curve_every: curveEvery, resamples, permutations: resamples, final_records: finalRecords, seed },
    runs,
  ));
}
