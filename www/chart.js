// A live line chart over uPlot: episodes (or trials, `xLabel`) on x, one or more series on y, appended as they come.
// Past `maxPoints` it merges neighbouring points into their mean, so a run of a million
// episodes draws as fast as one of a thousand.
import uPlot from './vendor/uPlot.esm.js';
import { canvasTheme } from './theme.js';

const COLORS = ['#2f6fdf', '#d9534f', '#3a9b5c', '#a05fd0', '#e0902b', '#3bb3c4'];
// The first colours as RGB, for a band chart's groups (a centre, its band at low alpha).
const GROUP_RGB = [[47, 111, 223], [217, 83, 79], [58, 155, 92], [160, 95, 208]];

// Each chart's uPlot instance by its root element, for the canvases' text alternatives (a11y.js).
const PLOTS = new WeakMap();

export function plotOf(root) {
  return PLOTS.get(root);
}

// Axes in the lab's text colour (theme.js), read at each draw, so a dark theme keeps them
// readable and a scheme change redraws them in the new one.
function themedAxes(container, axes) {
  const color = () => canvasTheme(container).fg ?? '#1d2127';
  return axes.map((axis) => ({ stroke: color, grid: { stroke: 'rgba(128, 128, 128, 0.25)' }, ticks: { stroke: 'rgba(128, 128, 128, 0.4)' }, ...axis }));
}

// Builds the uPlot chart at its preferred size, then keeps it at most as wide as its container
// (a phone's narrow column), following the container as it resizes.
function fittedPlot(options, data, container) {
  const plot = new uPlot({ ...options, axes: themedAxes(container, options.axes) }, data, container);
  PLOTS.set(plot.root, plot);
  plot.root.setAttribute('part', 'chart');
  const fit = () => {
    const room = container.clientWidth;
    const width = room > 0 ? Math.min(options.width, Math.floor(room)) : options.width;
    if (width !== plot.width) plot.setSize({ width, height: options.height });
  };
  const observer = new ResizeObserver(fit);
  observer.observe(container);
  // A chart replaced by another (an experiment's band chart) stops following its container.
  const destroy = plot.destroy.bind(plot);
  plot.destroy = () => {
    observer.disconnect();
    destroy();
  };
  return plot;
}

// What every chart here shares: numbers (not times) on x, a legend only for several series.
function baseOptions({ title, width, height, series, axes }) {
  return { title, width, height, legend: { show: series.length > 2, live: false }, scales: { x: { time: false } }, axes, series };
}

export class LiveChart {
  // `sparse`: indices of series that have a value only now and then (drawn as dots joined
  // across the gaps, e.g. periodic evaluations).
  constructor(container, { title, series, xLabel = 'episode', width = 380, height = 170, maxPoints = 2000, sparse = [] }) {
    this.maxPoints = maxPoints;
    this.binSize = 1;
    this.pending = null; // the bin being filled: sums and a count
    this.count = 0;
    this.data = [[], ...series.map(() => [])];
    this.plot = fittedPlot(
      baseOptions({
        title,
        width,
        height,
        // Whole episodes only on the x axis, also while there are just a few.
        axes: [{ label: xLabel, size: 36, incrs: [1, 2, 5, 10, 20, 50, 100, 200, 500, 1e3, 2e3, 5e3, 1e4, 2e4, 5e4, 1e5, 2e5, 5e5, 1e6] }, { size: 60 }],
        series: [{ label: xLabel }, ...series.map((label, i) => (sparse.includes(i)
          ? { label, stroke: COLORS[i % COLORS.length], width: 2, spanGaps: true, points: { show: true, size: 5 } }
          : { label, stroke: COLORS[i % COLORS.length], width: 1.5, points: { show: false } }))],
      }),
      this.data,
      container,
    );
  }

  // `rows` are [x, y1, y2, ...]; a null y is a gap in that series (a bin's mean skips it).
  append(rows) {
    if (rows.length === 0) return;
    for (const row of rows) {
      this.count++;
      if (!this.pending) this.pending = { sums: row.map(() => 0), counts: row.map(() => 0), n: 0 };
      row.forEach((v, i) => {
        if (v == null) return;
        this.pending.sums[i] += v;
        this.pending.counts[i]++;
      });
      this.pending.n++;
      if (this.pending.n === this.binSize) {
        const { sums, counts } = this.pending;
        sums.forEach((s, i) => this.data[i].push(counts[i] ? s / counts[i] : null));
        this.pending = null;
        if (this.data[0].length >= this.maxPoints) this.halve();
      }
    }
    this.plot.setData(this.data);
  }

  halve() {
    const mean = (a, b) => (a == null ? b : b == null ? a : (a + b) / 2);
    this.data = this.data.map((column) => {
      const merged = [];
      for (let i = 0; i + 1 < column.length; i += 2) merged.push(mean(column[i], column[i + 1]));
      return merged;
    });
    this.binSize *= 2;
  }

  clear() {
    this.data = this.data.map(() => []);
    this.binSize = 1;
    this.pending = null;
    this.count = 0;
    this.plot.setData(this.data);
  }

  // Episodes received (not points drawn).
  get length() {
    return this.count;
  }
}

// A scatter chart over uPlot for whole result sets (not a stream): `setData(x, ys)` replaces
// everything. Series are drawn as dots; `{ line: true }` draws one as a line without dots
// (a fitted trend). x must be ascending; a null y leaves that x out of the series.
export class ScatterChart {
  constructor(container, { title, xLabel, yLabel, series, width = 380, height = 220 }) {
    this.plot = fittedPlot(
      baseOptions({
        title,
        width,
        height,
        axes: [{ label: xLabel, size: 40 }, { label: yLabel, size: 64 }],
        series: [{ label: xLabel }, ...series.map(({ label, color, line }) => (line
          ? { label, stroke: color, width: 1.5, dash: [6, 4], points: { show: false } }
          : { label, stroke: color, fill: color, width: 0, paths: () => null, points: { show: true, size: 7, fill: color } }))],
      }),
      [[], ...series.map(() => [])],
      container,
    );
  }

  setData(x, ys) {
    this.plot.setData([x, ...ys]);
  }
}

// An experiment's chart (www/runs/): at each x the centre of each group of runs (one, or a
// comparison's two settings: their mean or IQM) with its 95 % band, both as the package's
// summary gives them, each group in its own colour with a legend naming it when there are
// several, and optionally each run's own value as a thin line (in its group's colour; the shown
// run's thicker). Built for a number of runs; `setData` replaces everything.
export class BandChart {
  // `seeds`: each run's seed; `groups`: each group's label (one null group: no legend);
  // `groupOf`: each run's group (all 0 by default); `shown`: the run drawn thicker.
  constructor(container, { title, xLabel = 'episode', seeds, groups = [null], groupOf = null, shown = 0, width = 380, height = 170 }) {
    this.seeds = seeds;
    this.groups = groups;
    const compared = groups.length > 1;
    const rgba = (g, alpha) => `rgba(${GROUP_RGB[g % GROUP_RGB.length].join(', ')}, ${alpha})`;
    const seedLine = (seed, i) => {
      const g = groupOf?.[i] ?? 0;
      const stroke = compared
        ? rgba(g, i === shown ? 0.95 : 0.4)
        : (i === shown ? 'rgba(217, 83, 79, 0.9)' : 'rgba(128, 128, 128, 0.45)');
      return { label: `${compared ? `${groups[g]} ` : ''}seed ${seed}`, stroke, width: i === shown ? 1.5 : 0.75, points: { show: false }, show: false };
    };
    const groupSeries = (label, g) => [
      { label: label ?? 'centre', stroke: rgba(g, 1), width: 2, points: { show: false } },
      { label: '95 % low', stroke: rgba(g, 0.22), width: 0.5, points: { show: false } },
      { label: '95 % high', stroke: rgba(g, 0.22), width: 0.5, points: { show: false } },
    ];
    this.plot = fittedPlot(
      {
        ...baseOptions({
          title,
          width,
          height,
          axes: [{ label: xLabel, size: 36 }, { size: 60 }],
          series: [{ label: xLabel }, ...groups.flatMap(groupSeries), ...seeds.map(seedLine)],
        }),
        legend: { show: false },
        bands: groups.map((_, g) => ({ series: [3 + 3 * g, 2 + 3 * g], fill: rgba(g, compared ? 0.18 : 0.22) })),
      },
      [[], ...groups.flatMap(() => [[], [], []]), ...seeds.map(() => [])],
      container,
    );
    this.plot.root.classList.add('band-chart');
    if (compared) {
      this.legend = document.createElement('div');
      this.legend.className = 'band-legend';
      for (const [g, label] of groups.entries()) {
        const item = document.createElement('span');
        const swatch = document.createElement('span');
        swatch.className = 'swatch';
        swatch.style.background = rgba(g, 1);
        item.append(swatch, label);
        this.legend.append(item);
      }
      this.plot.root.append(this.legend);
    }
  }

  // `x`, each group's centre and its interval (`groups[g]`: `{centre, low, high}` at each x),
  // and each run's values at the same x (`lines`, one array per run, null where the run has
  // none); `label` names the centre (`mean` or `IQM`).
  setData({ x, groups, lines, label }) {
    groups.forEach((_, g) => {
      this.plot.series[1 + 3 * g].label = this.groups.length > 1 ? `${this.groups[g]} ${label}` : label;
    });
    this.data = { x, groups, lines, label };
    this.plot.setData([x, ...groups.flatMap((g) => [g.centre, g.low, g.high]), ...lines]);
  }

  showSeedLines(show) {
    this.seeds.forEach((_, i) => this.plot.setSeries(1 + 3 * this.groups.length + i, { show }));
  }

  destroy() {
    this.plot.destroy();
  }
}
