// The pure parts of a lab's experiment (several seeds of one config, www/runs/): how many runs,
// which seeds, which worker holds which run, how a link carries them, how the runs' CSV files
// become one, and the records every run has sent, by field. No statistics here: the band, the
// finals and their intervals come from the package's Rust summary (summary.js).

/** Runs one experiment may hold, at most (the Rust experiment's `MAX_RUNS`). */
export const MAX_RUNS = 64;

// The experiment a config carries (a shared link's or the embed code's `experiment` entry):
// `{seeds}`; the task's own config without it goes to every run.
export function splitExperiment(config) {
  const { experiment, ...task } = config ?? {};
  if (experiment === undefined) return { task, seeds: null };
  const seeds = experiment?.seeds;
  if (!Array.isArray(seeds) || seeds.length < 1 || seeds.length > MAX_RUNS
    || !seeds.every((s) => Number.isSafeInteger(s) && s >= 0) || new Set(seeds).size !== seeds.length) {
    throw new Error(`experiment.seeds must be 1 to ${MAX_RUNS} distinct whole numbers >= 0, got ${JSON.stringify(seeds)}`);
  }
  return { task, seeds };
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
// others get their own beside it.
export function runStore(store, run) {
  return store == null || run === 0 ? store : `${store}/run${run}`;
}

// The runs' `historyCsv` answers (one `[{file, csv}]` per run, in run order) as one list of
// files: each file's rows of every run, with `run` and `seed` columns first.
export function mergeRunCsv(answers, seeds) {
  const files = new Map();
  answers.forEach((answer, run) => {
    for (const { file, csv } of answer) {
      const [header, ...rows] = csv.split('\n').filter((line) => line !== '');
      const merged = files.get(file) ?? { header: `run,seed,${header}`, rows: [] };
      for (const row of rows) merged.rows.push(`${run},${seeds[run]},${row}`);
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

  // Every run's history: its seed and steps (of `seeds`, `steps`), the number of its first
  // record (from 1) and each field's values in order.
  histories(seeds, steps) {
    return this.runs.map(({ first, fields }, run) => ({ seed: seeds[run], steps: steps[run], first: first ?? 1, fields }));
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
