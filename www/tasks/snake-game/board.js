// The Snake game's race boards: reading `boards()` (every board back to back, each a header then
// its cells) by the lab's layout, and drawing one board.
import { readRecord } from '../layout.js';
import { canvasTheme } from '../../theme.js';

const DIRS = [[0, -1], [1, 0], [0, 1], [-1, 0]]; // dx, dy per heading

// Each board as `{rows, cols, length, heading, end, steps, hunger, cells}`; `layout` is the
// lab's `layout().board` (the header's fields).
export function readBoards(flat, layout) {
  const out = [];
  let at = 0;
  while (at + layout.length <= flat.length) {
    const h = readRecord(flat, at, layout);
    const cellsAt = at + layout.length;
    out.push({
      rows: h.rows, cols: h.cols, length: h.length, heading: h.heading, end: h.end,
      steps: h.steps_low + h.steps_high * 65536, hunger: h.hunger,
      cells: flat.subarray(cellsAt, cellsAt + h.rows * h.cols),
    });
    at = cellsAt + h.rows * h.cols;
  }
  return out;
}

// Draws `board` on `canvas`, `size` pixels along its longer side.
export function drawBoard(canvas, { rows, cols, cells, heading, end, length }, size) {
  const s = Math.max(4, Math.floor(size / Math.max(rows, cols)));
  if (canvas.width !== cols * s || canvas.height !== rows * s) {
    canvas.width = cols * s;
    canvas.height = rows * s;
  }
  const ctx = canvas.getContext('2d');
  ctx.fillStyle = canvasTheme(ctx.canvas).bg ?? '#f7f8f3';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.strokeStyle = canvasTheme(ctx.canvas).grid ?? 'rgba(0,0,0,0.05)';
  ctx.lineWidth = 1;
  for (let r = 1; r < rows; r++) { ctx.beginPath(); ctx.moveTo(0, r * s + 0.5); ctx.lineTo(cols * s, r * s + 0.5); ctx.stroke(); }
  for (let c = 1; c < cols; c++) { ctx.beginPath(); ctx.moveTo(c * s + 0.5, 0); ctx.lineTo(c * s + 0.5, rows * s); ctx.stroke(); }
  const dead = end >= 2;
  let head = null;
  for (let r = 0; r < rows; r++) {
    for (let c = 0; c < cols; c++) {
      const v = cells[r * cols + c];
      if (v === 0) continue;
      if (v === 1) {
        ctx.fillStyle = '#d9534f';
        ctx.beginPath();
        ctx.arc((c + 0.5) * s, (r + 0.5) * s, s * 0.36, 0, 2 * Math.PI);
        ctx.fill();
      } else if (v === 2) {
        ctx.fillStyle = canvasTheme(ctx.canvas).wall ?? '#5b6068';
        ctx.fillRect(c * s, r * s, s, s);
      } else {
        const i = v - 3;
        const t = length > 1 ? i / (length - 1) : 0;
        // Head dark, tail light; grey once dead.
        ctx.fillStyle = dead ? `hsl(220, 5%, ${40 + 35 * t}%)` : `hsl(${140 - 20 * t}, 55%, ${28 + 40 * t}%)`;
        const pad = i === 0 ? 0.5 : 1.5;
        ctx.fillRect(c * s + pad, r * s + pad, s - 2 * pad, s - 2 * pad);
        if (i === 0) head = [r, c];
      }
    }
  }
  if (head) {
    // Eyes looking along the heading.
    const [dx, dy] = DIRS[heading] ?? [0, -1];
    const cx = (head[1] + 0.5) * s + dx * s * 0.15;
    const cy = (head[0] + 0.5) * s + dy * s * 0.15;
    ctx.fillStyle = '#fff';
    for (const side of [-1, 1]) {
      ctx.beginPath();
      ctx.arc(cx - dy * side * s * 0.2, cy + dx * side * s * 0.2, Math.max(1.5, s * 0.1), 0, 2 * Math.PI);
      ctx.fill();
    }
  }
  if (end === 1) {
    ctx.fillStyle = 'rgba(58, 155, 92, 0.15)';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
  }
}


// Colours of a drawn search (tasks/snake-game/search.js names them in its legend).
export const SEARCH_COLOURS = {
  expanded: 'rgba(66, 133, 244, 0.30)', frontier: '#e0902b', path: '#7b2cbf', cycle: 'rgba(90, 90, 90, 0.45)', reached: '#138a72',
};

// Draws over `board` (already drawn on `canvas` by drawBoard) what its planner's newest decision
// searched, as the frame's `searches` entry `search` gives it (Rust's cells, `row * cols + col`):
// the expanded cells shaded, the frontier outlined, the Hamiltonian cycle as a thin loop, the
// flood-fill check's reach as dots, the path as a line from the head. Returns the cells it drew
// of each kind, which the view writes on the canvas (`data-expanded`, …) for the tests.
export function drawSearch(canvas, { rows, cols, cells }, search) {
  const drawn = { expanded: [], frontier: [], path: [], cycle: [], reached: [] };
  if (!search) return drawn;
  const s = canvas.width / cols;
  const ctx = canvas.getContext('2d');
  const centre = (i) => [((i % cols) + 0.5) * s, (Math.floor(i / cols) + 0.5) * s];
  const onBoard = (i) => Number.isInteger(i) && i >= 0 && i < rows * cols;
  ctx.save();
  ctx.fillStyle = SEARCH_COLOURS.expanded;
  for (const i of search.expanded.filter(onBoard)) {
    ctx.fillRect((i % cols) * s, Math.floor(i / cols) * s, s, s);
    drawn.expanded.push(i);
  }
  ctx.strokeStyle = SEARCH_COLOURS.frontier;
  ctx.lineWidth = Math.max(1, s * 0.08);
  for (const i of search.frontier.filter(onBoard)) {
    ctx.strokeRect((i % cols) * s + 1.5, Math.floor(i / cols) * s + 1.5, s - 3, s - 3);
    drawn.frontier.push(i);
  }
  // `from`: a cell the line starts at without counting as drawn (the head, for the path).
  const line = (cells, colour, width, close, from = -1) => {
    const ok = cells.filter(onBoard);
    if (!ok.length) return ok;
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.beginPath();
    (onBoard(from) ? [from, ...ok] : ok).forEach((i, k) => { const [x, y] = centre(i); if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
    if (close) ctx.closePath();
    ctx.stroke();
    return ok;
  };
  drawn.cycle = line(search.cycle, SEARCH_COLOURS.cycle, 1, true);
  ctx.fillStyle = SEARCH_COLOURS.reached;
  for (const i of (search.check?.reached ?? []).filter(onBoard)) {
    const [x, y] = centre(i);
    ctx.beginPath();
    ctx.arc(x, y, Math.max(1.5, s * 0.12), 0, 2 * Math.PI);
    ctx.fill();
    drawn.reached.push(i);
  }
  // The path from the head (body cell 0 is coded 3 in the board's cells).
  drawn.path = line(search.path, SEARCH_COLOURS.path, Math.max(2, s * 0.16), false, cells.indexOf(3));
  for (const i of drawn.path.slice(-1)) {
    const [x, y] = centre(i);
    ctx.fillStyle = SEARCH_COLOURS.path;
    ctx.beginPath();
    ctx.arc(x, y, Math.max(2, s * 0.18), 0, 2 * Math.PI);
    ctx.fill();
  }
  ctx.restore();
  return drawn;
}
