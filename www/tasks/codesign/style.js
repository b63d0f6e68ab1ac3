// The co-design page's shared palette and number format.

// Segment colours as in the paper's Fig. 2c: head purple … tail red.
export const SEGMENT_COLORS = ['#6a3d9a', '#2b4fb8', '#55a9e0', '#36a150', '#e6c229', '#f08a24', '#ef7fbf', '#d7261e'];
// Design kinds: [kind, label, colour].
export const KINDS = [
  ['optimised', 'optimised (surrogate)', '#2f6fdf'],
  ['random', 'random', '#e08a1e'],
  ['initial', 'initial random', '#8a8f98'],
  ['cmaes', 'CMA-ES', '#3a9b5c'],
];
export const KIND_COLOR = Object.fromEntries(KINDS.map(([k, , c]) => [k, c]));
// How many best designs the run's summary ranks (its `top`).
export const TOP = 10;

export const fmt = (v, d = 1) => (Number.isFinite(v) ? `${v < 0 ? '−' : ''}${Math.abs(v).toFixed(d)}` : '–');
