// The co-design page's live worlds, top view and to scale: the world window with its grid, the
// goal with rings every 25 cm and the start; and a body at its pose.
import { SEGMENT_COLORS } from './style.js';
import { canvasTheme } from '../../theme.js';

// Draws the world on a W × H canvas; returns the world-to-canvas mapping `{px, py, scale}`.
export function drawWorld(ctx, W, H, goal) {
  // The world window, m: the body starts straight with its head tip at the origin pointing
  // along +x (so it lies over negative x), and the goal is at (2, 2).
  const [x0, x1, y0] = [-1.75, 2.45, -1.0];
  const scale = W / (x1 - x0);
  const px = (x) => (x - x0) * scale;
  const py = (y) => H - (y - y0) * scale;
  ctx.fillStyle = canvasTheme(ctx.canvas).bg ?? '#fbfaf6';
  ctx.fillRect(0, 0, W, H);
  ctx.strokeStyle = canvasTheme(ctx.canvas).grid ?? '#ebe8df';
  ctx.lineWidth = 1;
  for (let g = -1.5; g <= x1; g += 0.5) {
    ctx.beginPath();
    ctx.moveTo(px(g), 0);
    ctx.lineTo(px(g), H);
    ctx.moveTo(0, py(g));
    ctx.lineTo(W, py(g));
    ctx.stroke();
  }
  // The goal, with rings every 25 cm.
  const [gx, gy] = goal;
  ctx.strokeStyle = 'rgba(58, 155, 92, 0.5)';
  for (const r of [0.25, 0.5]) {
    ctx.beginPath();
    ctx.arc(px(gx), py(gy), r * scale, 0, 2 * Math.PI);
    ctx.stroke();
  }
  ctx.fillStyle = '#3a9b5c';
  ctx.beginPath();
  ctx.arc(px(gx), py(gy), 5, 0, 2 * Math.PI);
  ctx.fill();
  ctx.font = '11px system-ui, sans-serif';
  ctx.fillText(`goal (${gx}, ${gy}) m`, px(gx) - 84, py(gy) + 4);
  ctx.strokeStyle = canvasTheme(ctx.canvas).muted ?? '#999';
  ctx.beginPath();
  ctx.moveTo(px(0) - 5, py(0));
  ctx.lineTo(px(0) + 5, py(0));
  ctx.moveTo(px(0), py(0) - 5);
  ctx.lineTo(px(0), py(0) + 5);
  ctx.stroke();
  ctx.fillStyle = canvasTheme(ctx.canvas).muted ?? '#999';
  ctx.fillText('start (0, 0)', px(0) + 6, py(0) + 16);
  scaleBar(ctx, 10, H - 10, scale, 0.5, '50 cm');
  return { px, py, scale };
}

// Segments as capsules at their pose (`layout`: one segment's fields in it), in metres.
export function drawBody(ctx, pose, { lengths, width: metres }, px, py, scale, layout) {
  const width = Math.max(2, metres * scale);
  ctx.lineCap = 'round';
  ctx.lineWidth = width;
  for (let s = 0; s < lengths.length; s++) {
    const at = s * layout.length;
    const [x, y, a] = [pose[at + layout.fields.x], pose[at + layout.fields.y], pose[at + layout.fields.angle]];
    const h = lengths[s] / 2;
    const dx = Math.cos(a) * h;
    const dy = Math.sin(a) * h;
    ctx.strokeStyle = SEGMENT_COLORS[s % SEGMENT_COLORS.length];
    ctx.beginPath();
    ctx.moveTo(px(x - dx), py(y - dy));
    ctx.lineTo(px(x + dx), py(y + dy));
    ctx.stroke();
  }
  ctx.lineCap = 'butt';
}

// A scale bar `metres` long at (x, y), labelled.
function scaleBar(ctx, x, y, scale, metres, label) {
  ctx.strokeStyle = canvasTheme(ctx.canvas).ink ?? '#333';
  ctx.fillStyle = canvasTheme(ctx.canvas).ink ?? '#333';
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(x, y - 4);
  ctx.lineTo(x, y);
  ctx.lineTo(x + metres * scale, y);
  ctx.lineTo(x + metres * scale, y - 4);
  ctx.stroke();
  ctx.font = '11px system-ui, sans-serif';
  ctx.fillText(label, x + 4, y - 6);
}
