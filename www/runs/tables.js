// The experiment panel's tables, drawn from the package's Rust summaries (one per learning
// chart's metric): every run's final value with each setting's aggregate, and a comparison's
// "A vs B", the difference of the settings' final values with its 95 % bootstrap interval and
// the permutation test's p. Every number is the summary's; here they are only laid out.
import { el } from '../tasks/ui.js';

// A number as the tables show it.
export const fixed = (v) => (v == null || Number.isNaN(v) ? '–' : Math.abs(v) >= 100 ? v.toFixed(0) : v.toFixed(2));

// A p as the table shows it: three significant digits, small ones in exponent form.
const pValue = (p) => (p == null || Number.isNaN(p) ? '–' : p < 0.001 ? p.toExponential(1) : p.toPrecision(3));

// A setting's value as the page names it (an enum's name bare, anything else as JSON).
export const valueText = (value) => (typeof value === 'string' ? value : JSON.stringify(value));

// The finals table: a row per run (its setting's letter first with a comparison), then each
// setting's aggregate of the runs' finals (`centre`: 'iqm' or 'mean') with its interval.
// `summaries`: one per metric; `metrics`: their names; `shown`: the run the canvas shows;
// `letters`: each setting's name ('A', 'B'), or null without a comparison.
export function finalsTable(summaries, metrics, { centre, shown, letters }) {
  const settings = summaries[0].settings;
  const head = el('tr', {}, ...(letters ? [el('th', {}, 'setting')] : []), el('th', {}, 'seed'), el('th', {}, 'records'), ...metrics.map((m) => el('th', {}, m)));
  let run = 0;
  const rows = [];
  settings.forEach((setting, s) => {
    setting.runs.forEach((r, i) => {
      rows.push(el('tr', { class: run === shown ? 'current' : '' },
        ...(letters ? [el('td', {}, letters[s])] : []), el('td', {}, String(r.seed)), el('td', {}, String(r.records)),
        ...summaries.map((summary) => el('td', {}, fixed(summary.settings[s].runs[i].final_value)))));
      run++;
    });
  });
  const name = centre === 'iqm' ? 'IQM' : 'mean';
  const interval = (a) => `${fixed(a[centre])} [${fixed(a[`${centre}_interval`].low)}, ${fixed(a[`${centre}_interval`].high)}]`;
  const aggregates = settings.map((_, s) => el('tr', { class: 'aggregate' },
    el('th', { colspan: letters ? '3' : '2' }, letters ? `${letters[s]}: ${name}` : name),
    ...summaries.map((summary) => el('td', {}, interval(summary.settings[s].finals)))));
  return [el('thead', {}, head), el('tbody', {}, ...rows, ...aggregates)];
}

// The "A vs B" table: per metric, A's final values against B's (the summary's first
// comparison: A − B of the runs' means, its 95 % bootstrap interval, the permutation p).
export function comparisonTable(summaries, metrics) {
  // No-break spaces: a narrow lab wraps the table's other cells, not these short phrases.
  const head = el('tr', {}, el('th', {}, 'metric'), el('th', {}, 'A\u00a0−\u00a0B'), el('th', {}, '95\u00a0% interval'), el('th', {}, 'p'), el('th', {}, 'runs'));
  const rows = summaries.map((summary, i) => {
    const { finals } = summary.comparisons[0];
    return el('tr', {},
      el('th', {}, metrics[i]), el('td', {}, fixed(finals.difference)),
      el('td', {}, `[${fixed(finals.interval.low)}, ${fixed(finals.interval.high)}]`),
      el('td', {}, pValue(finals.p)), el('td', {}, `${finals.runs_a}\u00a0vs\u00a0${finals.runs_b}`));
  });
  return [el('thead', {}, head), el('tbody', {}, ...rows)];
}
