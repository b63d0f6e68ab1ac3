// The pure parts of a lab's experiment (several seeds of one config, optionally each on two
// values of one setting, www/runs/): how many runs, which seeds, which worker holds which run,
// how an attribute or a link carries them, how the runs' CSV files become one, and the records
// every run has sent, by field. No statistics here: the band, the finals, the comparison and
// their intervals come from the package's Rust summary (summary.js), and each run's config from
// the package's Rust plan (`Experiment.runConfigs`).
import { cell } from '../tasks/csv.js';

/** Runs one experiment may hold, at most (the Rust experiment's `MAX_RUNS`). */
export const MAX_RUNS = 64;

// The experiment a config carries (a shared link's or the embed code's `experiment` entry):
// `{seeds, sweep?: {path, values: [A, B]}}`; the task's own config without it goes to every run.
// The sweep comes back as a comparison (`compare`, see parseCompare) of its two values.
export function splitExperiment(config) {
  const { experiment, ...task } = config ?? {};
  if (experiment === undefined) return { task, seeds: null, compare: null };
  const seeds = experiment?.seeds;
  if (!Array.isArray(seeds) || seeds.length < 1 || seeds.length > MAX_RUNS
    || !seeds.every((s) => Number.isSafeInteger(s) && s >= 0) || new Set(seeds).size !== seeds.length) {
    throw new Error(`experiment.seeds must be 1 to ${MAX_RUNS} distinct whole numbers >= 0, got ${JSON.stringify(seeds)}`);
  }
  const { sweep } = experiment;
  if (sweep === undefined) return { task, seeds, compare: null };
  if (typeof sweep?.path !== 'string' || sweep.path === '' || !Array.isArray(sweep.values) || sweep.values.length !== 2) {
    throw new Error(`experiment.sweep must be {path, values} with a setting's path and its two values (A, B), got ${JSON.stringify(sweep)}`);
  }
  if (seeds.length * 2 > MAX_RUNS) throw new Error(`experiment.seeds: ${seeds.length} seeds × 2 settings are over the ${MAX_RUNS} runs an experiment may hold`);
  return { task, seeds, compare: { path: sweep.path, a: sweep.values[0], b: sweep.values[1] } };
}

// The `compare` attribute or control: `path:value` (`learning.learning_rate:0.5`), B's value as
// JSON (a number, `true`, `"text"`) or else as the text itself (an enum's name: `env.moves:four`);
// A is the lab's own value of the setting. Blank: no comparison (null). Whether the path names a
// setting and the value is one it takes is the Rust plan's to say, when the runs are built.
export function parseCompare(text) {
  const spec = String(text ?? '').trim();
  if (spec === '') return null;
  const colon = spec.indexOf(':');
  const path = colon < 0 ? '' : spec.slice(0, colon).trim();
  const value = colon < 0 ? '' : spec.slice(colon + 1).trim();
  if (path === '' || value === '' || path.split('.').some((key) => key === '')) {
    throw new Error(`compare must be a setting's path and B's value, as 'learning.learning_rate:0.5', got '${text}'`);
  }
  return { path, a: undefined, b: parseValue(value) };
}

// A value typed for a setting: JSON where it reads as JSON, else the text (an enum's name).
export function parseValue(text) {
  try {
    return JSON.parse(text);
  } catch {
    return text;
  }
}

// The settings a comparison may sweep, from the lab's effective config (its info's `config`,
// Rust's): every number, true/false or name (an enum's variant) at any depth, by path, with its
// value; not the seed, which the runs' seeds set.
export function comparableSettings(config, prefix = '') {
  const out = [];
  for (const [key, value] of Object.entries(config ?? {})) {
    const path = prefix === '' ? key : `${prefix}.${key}`;
    if (path === 'seed') continue;
    if (['number', 'boolean', 'string'].includes(typeof value)) out.push({ path, value, kind: typeof value });
    else if (value && typeof value === 'object' && !Array.isArray(value)) out.push(...comparableSettings(value, path));
  }
  return out;
}

// The value at `path` in `config` (undefined where it has none).
export function valueAt(config, path) {
  return path.split('.').reduce((at, key) => (at && typeof at === 'object' ? at[key] : undefined), config);
}

// The number of runs a `runs` attribute or control asks for: a whole number 1 ..= MAX_RUNS; an
// Error naming `runs` otherwise.
export function parseRuns(value) {
  const text = String(value ?? '').trim();
  const runs = text === '' ? 1 : Number(text);
  if (!Number.isInteger(runs) || runs < 1 || runs > MAX_RUNS) throw new Error(`runs must be a whole number from 1 to ${MAX_RUNS}, got '${value}'`);
  return runs;
}

// The seeds of `runs` runs from the first run's seed: consecutive, so the link of a lab with
// seed 3 and 4 runs names seeds 3, 4, 5, 6.
export function runSeeds(first, runs) {
  return Array.from({ length: runs }, (_, i) => first + i);
}

// Which worker holds each run: at most `cores` workers (navigator.hardwareConcurrency), runs dealt
// out in turn (run i to worker i mod workers), so the workers hold as even a share as can be.
export function assignRuns(runs, cores) {
  const workers = Math.max(1, Math.min(runs, Math.floor(cores) || 1));
  return { workers, workerOf: Array.from({ length: runs }, (_, run) => run % workers) };
}

// The store key of a run's autosave: run 0 keeps the lab's own (the one-run lab's save), the
// others get their own beside it. A comparison's B runs (`sweep`: its path and B's value) save
// under keys that name it, so a page compared with another value never continues these.
export function runStore(store, run, sweep = null) {
  if (store == null || run === 0) return store;
  return sweep ? `${store}/${sweep.path}=${JSON.stringify(sweep.value)}/run${run}` : `${store}/run${run}`;
}

// The runs' `historyCsv` answers (one `[{file, csv}]` per run, in run order) as one list of
// files: each file's rows of every run, with `run` and `seed` columns first; with a comparison
// (`settings`: each run's setting index and value, as the Rust plan gives them), `run`,
// `setting` (the index: 0 is A), `value` (as JSON) and `seed`, as the Rust experiment's CSV.
export function mergeRunCsv(answers, seeds, settings = null) {
  const files = new Map();
  const first = settings ? 'run,setting,value,seed' : 'run,seed';
  const columns = (run) => (settings
    ? `${run},${settings[run].setting},${cell(JSON.stringify(settings[run].value))},${seeds[run]}`
    : `${run},${seeds[run]}`);
  answers.forEach((answer, run) => {
    for (const { file, csv } of answer) {
      const [header, ...rows] = csv.split('\n').filter((line) => line !== '');
      const merged = files.get(file) ?? { header: `${first},${header}`, rows: [] };
      for (const row of rows) merged.rows.push(`${columns(run)},${row}`);
      files.set(file, merged);
    }
  });
  return [...files].map(([file, { header, rows }]) => ({ file, csv: `${[header, ...rows].join('\n')}\n` }));
}

// Each run's records as the view names them from its frames (`records(frame, info)`: objects
// keyed by the Rust lab's record fields, with the record number under `x`), kept by field in
// arrival order, as the summary reads a run's history. The page keeps one (for the seed lines
// and the test) and hands the summary worker, which keeps another, only what is new since its
// last request (`news()`, `append`), so a long experiment is not copied to it again and again.
export class RunRecords {
  constructor(runs, x) {
    this.x = x;
    this.runs = Array.from({ length: runs }, () => ({ first: null, count: 0, fields: {}, sent: 0 }));
  }

  add(run, records) {
    if (records.length === 0) return;
    const kept = this.runs[run];
    kept.first ??= records[0][this.x];
    kept.count += records.length;
    // Records of one frame have the same fields: a column at a time.
    for (const field of Object.keys(records[0])) {
      if (field === this.x) continue;
      const column = (kept.fields[field] ??= []);
      for (const record of records) column.push(record[field]);
    }
  }

  // Every run's records not yet handed on, as `{first, count, fields}` (first: the first
  // record's number), marked handed on.
  news() {
    return this.runs.map((kept) => {
      const from = kept.sent;
      kept.sent = kept.count;
      const fields = Object.fromEntries(Object.entries(kept.fields).map(([name, values]) => [name, values.slice(from)]));
      return { first: kept.first ?? 1, from, count: kept.count - from, fields };
    });
  }

  // Appends what another RunRecords' `news()` gave, in order.
  append(news) {
    news.forEach(({ first, from, count, fields }, run) => {
      const kept = this.runs[run];
      if (from !== kept.count) throw new Error(`run ${run}: records from ${from} after ${kept.count}`);
      kept.first ??= first;
      kept.count += count;
      for (const [name, values] of Object.entries(fields)) {
        const column = (kept.fields[name] ??= []);
        for (const v of values) column.push(v);
      }
    });
  }

  // Hands everything on again with the next `news()` (the copy was lost: its worker stopped).
  resend() {
    for (const kept of this.runs) kept.sent = 0;
  }

  // Every run's history: its setting's index, seed and steps (of `settings`, `seeds`,
  // `steps`, one per run; no settings: all 0), the number of its first record (from 1) and each
  // field's values in order.
  histories(seeds, steps, settings = null) {
    return this.runs.map(({ first, fields }, run) => ({ setting: settings?.[run] ?? 0, seed: seeds[run], steps: steps[run], first: first ?? 1, fields }));
  }

  // Run `run`'s `field` at each record number of `x` (null where it has none).
  at(run, field, x) {
    const { first, fields } = this.runs[run];
    return x.map((n) => fields[field]?.[n - first] ?? null);
  }

  // The fewest records any run has sent.
  get shortest() {
    return Math.min(...this.runs.map((r) => r.count));
  }
}

// A summary curve's record numbers are every `every`-th; this keeps a chart at about `points`
// points however long the runs train.
export function curveEvery(records, points = 120) {
  return Math.max(1, Math.ceil(records / points));
}
