// What a screen reader hears from a lab. The visible status line may change every frame; a
// separate, visually hidden live region repeats it at most every ANNOUNCE_MS, so the reader is
// not interrupted sixty times a second. Canvases get a text alternative (role="img" and a label
// naming what they show and what the robot is doing), refreshed at the same pace.
import { plotOf } from './chart.js';

export const ANNOUNCE_MS = 5000;

// A polite live region that says the newest text it was given, at most once per `intervalMs`.
export class Announcer {
  constructor(region, intervalMs = ANNOUNCE_MS) {
    this.region = region;
    this.intervalMs = intervalMs;
    this.latest = '';
    this.spoken = '';
    this.lastAt = -Infinity;
    this.timer = null;
  }

  say(text) {
    this.latest = text;
    if (this.timer !== null || text === this.spoken) return;
    const wait = Math.max(0, this.lastAt + this.intervalMs - performance.now());
    this.timer = setTimeout(() => this.flush(), wait);
  }

  flush() {
    this.timer = null;
    this.lastAt = performance.now();
    this.spoken = this.latest;
    this.region.textContent = this.latest;
  }

  stop() {
    clearTimeout(this.timer);
    this.timer = null;
  }
}

// A canvas's text alternative: what it shows (its `data-label`, a chart's title) and what it
// shows now: a chart's newest values, else what the view says (`view.describe(canvas)`), else
// the caption of the figure it sits in (a Snake board, a co-design slot), else the lab's status.
export function describeCanvases(entries, view, status) {
  for (const { canvas, name, chart } of entries) {
    canvas.setAttribute('role', 'img');
    const caption = captionText(canvas.closest('figure')?.querySelector('figcaption'));
    const now = chart ? chartSummary(chart) : view.describe?.(canvas) || caption || status;
    const label = now ? `${name}: ${now}` : name;
    if (canvas.getAttribute('aria-label') !== label) canvas.setAttribute('aria-label', label);
  }
}

// A figure caption's words, its pieces (name, badge, figures) separated by commas.
function captionText(caption) {
  if (!caption) return '';
  return [...caption.querySelectorAll('*'), caption].filter((e) => e.children.length === 0)
    .map((e) => e.textContent.trim()).filter(Boolean).join(', ');
}

// A chart's newest value per series, read from its legend-free uPlot instance's data.
function chartSummary(chart) {
  const plot = plotOf(chart);
  if (!plot) return '';
  const [xs, ...ys] = plot.data;
  const last = xs.length - 1;
  if (last < 0) return 'no data yet';
  const xLabel = plot.series[0].label;
  const values = ys.map((y, i) => {
    const v = y[last];
    return v == null ? null : `${plot.series[i + 1].label} ${Number(v.toPrecision(4))}`;
  }).filter(Boolean);
  return `${xs.length} points, up to ${xLabel} ${xs[last]}${values.length ? `; last ${values.join(', ')}` : ''}`;
}
