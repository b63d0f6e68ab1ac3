// The page's summary request put to the package: one Rust experiment summary per learning
// chart's metric over the runs' recorded histories (`Experiment.summarizeRuns`). Shared by the
// summary worker (summary-worker.js) and the browser test, which checks the band against the
// package in Node through the same call. No statistics here: every number comes from Rust.

// The lab facade of each experiment lab kind, for the order of its record fields.
const FACADES = { maze: 'MazeLab', 'light-snake': 'LightSnakeLab', deep: 'DeepLab', 'snake-game': 'SnakeGameLab' };

// The Rust lab's record fields, in its order: those of a lab built from `config` on `seed`
// (never stepped), so the order is the lab's own, not the page's.
export function recordFields(wasm, lab, config, seed) {
  const Facade = wasm[FACADES[lab]];
  if (!Facade) throw new Error(`no experiment lab '${lab}' (one of ${Object.keys(FACADES).join(', ')})`);
  const built = new Facade({ ...config, seed });
  try {
    return built.recordsSince(0).fields;
  } finally {
    built.free();
  }
}

// One run's columns (`{field: values}`, `count` records) as the lab's flat records, `fields`
// in order.
function flatRecords(columns, fields, count) {
  const values = new Float64Array(count * fields.length);
  fields.forEach((field, j) => {
    const column = columns[field];
    if (!column) throw new Error(`the page's records have no '${field}', a field of the lab's records`);
    for (let i = 0; i < count; i++) values[i * fields.length + j] = column[i];
  });
  return values;
}

// `wasm`: the package's exports; `request`: the panel's (runs/panel.js `request()`): `lab`, the
// first run's lab `config` less its seed, `seeds` (the experiment's, each once), `sweep` (a
// comparison's `{path, values}`, or none), `metrics`, `curveEvery`, `resamples`,
// `finalRecords`, `seed`, and `runs` (each `{setting, seed, steps, first, fields: {name:
// values}}`); `fields`: the lab's record fields (recordFields, which it calls without them).
export function summarize(wasm, request, fields = null) {
  if (typeof wasm.Experiment?.summarizeRuns !== 'function') {
    throw new Error('this build of the package has no Experiment.summarizeRuns (the Rust experiment summary over recorded runs), so no band is drawn');
  }
  const { lab, config, seeds, sweep, metrics, curveEvery, resamples, finalRecords, seed, runs } = request;
  const order = fields ?? recordFields(wasm, lab, config, seeds[0]);
  const recorded = runs.map(({ setting = 0, seed: runSeed, steps, first, fields: columns }) => {
    const count = Math.min(...order.map((f) => columns[f]?.length ?? 0));
    return { setting, seed: runSeed, steps, first, fields: order, values: flatRecords(columns, order, count) };
  });
  return metrics.map((metric) => wasm.Experiment.summarizeRuns(
    { lab, config, seeds, ...(sweep ? { sweep } : {}), metric, curve_every: curveEvery, resamples, permutations: resamples, final_records: finalRecords, seed },
    recorded,
  ));
}

// Each run of a comparison as the package's Rust plan builds it (`Experiment.runConfigs`):
// `{setting, value, seed, config}`, setting by setting, seeds in order. `plan`: `lab`, the lab
// `config` less its seed, `seeds` and `sweep` (`{path, values}`).
export function runConfigs(wasm, { lab, config, seeds, sweep }) {
  if (typeof wasm.Experiment?.runConfigs !== 'function') {
    throw new Error('this build of the package has no Experiment.runConfigs (the Rust plan of a sweep\'s runs), so no comparison is run');
  }
  return wasm.Experiment.runConfigs({ lab, config, seeds, sweep });
}
