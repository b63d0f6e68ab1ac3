// The co-design page's figure (c): the best designs' segment lengths as stacked bars.
import { KIND_COLOR, SEGMENT_COLORS, TOP, fmt } from './style.js';
import { canvasTheme } from '../../theme.js';

// (c) the top designs as stacked segment bars, best to the left, head at the top; `layout` is
// the run's `layout()` (the design box), absent before the first run.
export function drawTopDesigns(c, top, layout) {
  const ctx = c.getContext('2d');
  ctx.fillStyle = canvasTheme(ctx.canvas).bg ?? '#fff';
  ctx.fillRect(0, 0, c.width, c.height);
  ctx.fillStyle = canvasTheme(ctx.canvas).muted ?? '#555';
  ctx.font = '12px system-ui, sans-serif';
  if (top.length === 0) {
    ctx.fillText('the best designs appear here as they finish', 20, 30);
    return;
  }
  const left = 40;
  const base = c.height - 34;
  // Scaled to the tallest bar (to a whole 200 mm), at most the box's longest body.
  const maxTotal = Math.min(layout.segments * layout.max_variable_length * 1000, 200 * Math.ceil(Math.max(...top.map((d) => d.total_length * 1000)) / 200));
  const sy = (base - 10) / maxTotal;
  const colW = (c.width - left - 10) / TOP;
  // A length axis (mm) on the left.
  ctx.strokeStyle = canvasTheme(ctx.canvas).grid ?? '#ccc';
  ctx.font = '10px system-ui, sans-serif';
  for (let mm = 0; mm <= maxTotal; mm += 200) {
    const y = base - mm * sy;
    ctx.beginPath();
    ctx.moveTo(left - 4, y);
    ctx.lineTo(c.width - 8, y);
    ctx.stroke();
    ctx.fillText(String(mm), 6, y + 3);
  }
  top.forEach((d, k) => {
    const x = left + k * colW + 4;
    const w = colW - 8;
    let y = base - d.lengths_mm.reduce((a, b) => a + b, 0) * sy;
    d.lengths_mm.forEach((mm, s) => {
      const h = mm * sy;
      ctx.fillStyle = SEGMENT_COLORS[s];
      ctx.fillRect(x, y, w, Math.max(0.5, h - 0.5));
      if (h >= 11) {
        ctx.fillStyle = s === 0 || s === 1 ? '#fff' : '#111';
        ctx.fillText(mm.toFixed(0), x + 3, y + h / 2 + 3);
      }
      y += h;
    });
    ctx.font = '9px system-ui, sans-serif';
    ctx.fillStyle = canvasTheme(ctx.canvas).ink ?? '#333';
    ctx.fillText(`#${d.index + 1}`, x + 1, base + 12);
    ctx.fillStyle = KIND_COLOR[d.kind] ?? '#333';
    ctx.fillText(fmt(d.max_return, 0), x + 1, base + 25);
    ctx.font = '10px system-ui, sans-serif';
  });
}
