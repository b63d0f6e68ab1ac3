// The co-design lab's "paper schedule results": the committed repetitions of the paper's
// schedule (5 + 55 designs × 300 episodes, examples/codesign_paper_schedule.rs), as the paper's
// Fig. 2, loaded from the figures file Rust wrote (examples/codesign_figures.rs) — every number
// shown here, intervals and p values included, is Rust's; nothing is retrained or recomputed.
import { ScatterChart } from '../../chart.js';
import { el } from '../ui.js';
import { TOP, fmt } from './style.js';
import { drawTopDesigns } from './top-designs.js';

export const RESULTS_URL = new URL('./paper-schedule-results.json', import.meta.url);

const interval = (ci) => `[${fmt(ci.low)}, ${fmt(ci.high)}]`;

// A `<details>` section that loads and draws the results the first time it is opened;
// `layout()` gives the run's layout (the design box) for the drawing of the top designs.
export function paperResults(layout) {
  const body = el('div', { class: 'cd-paper' }, el('p', { class: 'hint' }, 'loading the committed results…'));
  const details = el('details', { class: 'settings-box cd-paper-results' },
    el('summary', {}, 'Paper schedule results ', el('small', {}, 'the paper’s full schedule, run natively; no retraining')),
    body);
  let loaded = false;
  details.addEventListener('toggle', async () => {
    if (!details.open || loaded) return;
    loaded = true;
    try {
      const response = await fetch(RESULTS_URL);
      if (!response.ok) throw new Error(`${response.status} ${response.statusText}`);
      render(body, await response.json(), layout());
    } catch (err) {
      body.replaceChildren(el('p', { class: 'hint' }, `The committed results could not be loaded (${err.message}).`));
    }
  });
  return details;
}

function comparisonRow(label, c, minutes) {
  return el('tr', {},
    el('th', { scope: 'row' }, label),
    el('td', {}, `${fmt(c.optimised_mean)} ± ${fmt(c.optimised_sd)} (${c.n_optimised})`),
    el('td', {}, `${fmt(c.random_mean)} ± ${fmt(c.random_sd)} (${c.n_random})`),
    el('td', {}, `${fmt(c.difference)} ${interval(c.difference_ci95)}`),
    el('td', {}, fmt(c.permutation_p, 3)),
    el('td', {}, minutes));
}

function render(body, figures, layout) {
  const reps = figures.repetitions;
  const caption = el('p', { class: 'hint' }, `(a) max return of the surrogate-optimised vs the random designs after the 5 initial ones, mean ± sd (n), `
      + 'the difference with its 95 % stratified bootstrap interval, and a permutation test’s p (labels shuffled within each repetition)');
  const table = el('table', { class: 'cd-paper-table' },
    el('thead', {}, el('tr', {}, ...['repetition', 'optimised', 'random', 'difference [95 % CI]', 'p', 'minutes'].map((h) => el('th', { scope: 'col' }, h)))),
    el('tbody', {},
      ...reps.map((r) => comparisonRow(`seed ${r.seed}`, r.comparison, fmt(r.minutes, 0))),
      comparisonRow(`pooled (${reps.length})`, figures.pooled, '')));
  const figB = el('figure', { class: 'cd-fig' });
  const topCanvas = el('canvas', { class: 'cd-top', width: '330', height: '300', 'data-label': 'the top 10 designs of the committed paper-schedule runs' });
  const inv = figures.investigation;
  const proposals = inv.proposals.map((p) => `${p.kind} designs (n = ${p.n}) lay on average ${fmt(p.nearest_trained_mm)} mm from the nearest design trained before them, with ${fmt(100 * p.on_bounds, 0)} % of their lengths on the box’s bounds`);
  body.replaceChildren(
    el('p', {}, `${reps.length} repetition${reps.length === 1 ? '' : 's'} of the paper’s schedule with this page’s (64, 64) SAC; the paper ran five. `
      + 'The summaries, figures and the command that made them are in the repository under docs/results/codesign-paper-schedule/.'),
    caption,
    el('div', { class: 'cd-paper-scroll', tabindex: '0', role: 'region', 'aria-label': 'Fig. 2a in numbers' }, table),
    el('div', { class: 'cd-figs' }, figB,
      el('figure', { class: 'cd-fig' }, el('div', { class: 'cd-fig-title' }, `(c) the best ${TOP} designs over all repetitions, lengths in mm`), topCanvas)),
    el('p', {}, `${proposals.join('; ')}. Pearson ρ between the surrogate’s value of a design when it was proposed and the return it then reached, per repetition: `
      + `${inv.surrogate_vs_return_rho.map((r) => fmt(r, 2)).join(', ')}.`));
  const chart = new ScatterChart(figB, {
    title: `(b) top ${TOP}: total length vs variation`,
    xLabel: 'total length (mm)',
    yLabel: 'std of lengths (mm)',
    series: [{ label: 'design', color: '#6a3d9a' }],
    width: 300,
  });
  const top = [...figures.top10].sort((a, b) => a.total_length_m - b.total_length_m);
  chart.setData(top.map((t) => t.total_length_m * 1000), [top.map((t) => t.spread_mm)]);
  figB.append(el('figcaption', { class: 'cd-paper-rho' }, `Pearson ρ = ${fmt(figures.rho_top10, 3)} (permutation p ${fmt(figures.rho_top10_p, 3)}; the paper: −0.977)`));
  // The layout (the design box) comes with the worker's first info, before the lab can be opened.
  if (layout) drawTopDesigns(topCanvas, figures.top10.map((t) => ({ ...t, total_length: t.total_length_m })), layout);
}
