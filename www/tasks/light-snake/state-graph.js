// The state-transition graphs of the empty and the peg arena side by side (the paper's
// Figs. 11–12): nodes are visited states (area ∝ visits), arrows transitions with their counts,
// both on one layout so a state sits at the same place; and the arenas' total variation distance.
import { circle, setupCanvas, signed } from './canvas.js';
import { canvasTheme } from '../../theme.js';

// A node's size: decisions taken from it, or for a state where trials end, arrivals.
function nodeWeights(graph, nodes) {
  const incoming = new Array(nodes).fill(0);
  for (let a = 0; a < nodes; a++) for (let b = 0; b < nodes; b++) incoming[b] += graph.transitions[a * nodes + b];
  return graph.visits.map((v, i) => Math.max(v, incoming[i]));
}

export class StateGraphs {
  constructor(canvases, captions, distanceEl) {
    this.ctx = canvases.map((c) => setupCanvas(c, 490, 330));
    this.captions = captions;
    this.distanceEl = distanceEl;
  }

  // Redraws both graphs from `view` (its graphs, frame, states) at most ten times a second; the
  // newest of them when the redraw comes.
  draw(view) {
    this.view = view;
    const now = performance.now();
    // At full speed the counts change every frame; ten redraws a second are plenty.
    if (this.graphTimer) return;
    const wait = Math.max(0, 100 - (now - (this.graphDrawn ?? 0)));
    this.graphTimer = setTimeout(() => {
      this.graphTimer = null;
      this.graphDrawn = performance.now();
      const { graphs: g, frame, states } = this.view;
      const state = states.stateOf(frame.pose);
      const current = state < 0 ? states.outOfView : state;
      const weights = { empty: nodeWeights(g.empty, g.nodes), pegs: nodeWeights(g.pegs, g.nodes) };
      // One layout for both graphs, so the same state sits at the same place: only the light
      // bins either arena has been in get a column, which spreads the visited states out.
      const seen = (node) => weights.empty[node] > 0 || weights.pegs[node] > 0;
      const bins = states.lightBins.map((_, bin) => bin);
      let columns = bins.filter((bin) => states.tailDeg.some((_, t) => seen(bin * states.tails + t)));
      if (columns.length === 0) columns = bins;
      const layout = { columns, outOfView: seen(states.outOfView) };
      ['empty', 'pegs'].forEach((arena, i) => {
        const here = arena === frame.arena;
        this.drawGraph(this.ctx[i], g[arena], weights[arena], g.nodes, layout, here ? current : -1);
        const doing = frame.frozen ? 'the learned table, unchanged' : 'learning';
        this.captions[i].textContent = `${arena === 'empty' ? 'empty arena' : 'peg arena'}${here ? ` — running now (${doing})` : ''}`;
      });
      const total = (arena) => g[arena].visits.reduce((a, b) => a + b, 0);
      const [ne, np] = [total('empty'), total('pegs')];
      this.distanceEl.textContent = ne && np
        ? `Total variation distance between the two arenas' state-visit distributions: ${g.distance.toFixed(3)} (0 = the same, 1 = no state in common) — ${ne} decisions in the empty arena, ${np} among pegs.`
        : `Total variation distance: needs decisions in both arenas (${ne} in the empty arena, ${np} among pegs so far) — learn, then press "Apply in the peg arena".`;
    }, wait);
  }

  drawGraph(ctx, graph, weight, nodes, layout, current) {
    const { states, frame } = this.view;
    const tails = states.tails;
    const W = 490;
    const H = 330;
    const left = 62;
    const right = layout.outOfView ? 76 : 12; // the out-of-view node's column
    const top = 16;
    const bottom = 40;
    const cw = (W - left - right) / layout.columns.length;
    const ch = (H - top - bottom) / tails;
    const midY = top + (H - top - bottom) / 2;
    const column = new Map(layout.columns.map((bin, i) => [bin, i]));
    const pos = (node) => (node === states.outOfView
      ? [W - right / 2, midY]
      : [left + (column.get(Math.floor(node / tails)) + 0.5) * cw, top + (tails - 1 - (node % tails) + 0.5) * ch]);
    ctx.fillStyle = canvasTheme(ctx.canvas).bg ?? '#fff';
    ctx.fillRect(0, 0, W, H);
    // Axes: light bin across (Table I), tail angle up (Table II).
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillStyle = canvasTheme(ctx.canvas).muted ?? '#777';
    ctx.textAlign = 'center';
    layout.columns.forEach((bin, i) => {
      const [lo, hi] = states.lightBins[bin];
      ctx.fillText(`${bin}`, left + (i + 0.5) * cw, H - bottom + 13);
      ctx.fillText(`${bin === 0 ? '[' : '('}${lo}, ${hi}]`, left + (i + 0.5) * cw, H - bottom + 25);
    });
    ctx.fillText('light bin and x (0 far right · 3 ahead · 6 far left)', left + (layout.columns.length * cw) / 2, H - 3);
    if (layout.outOfView) {
      ctx.fillText('out of', W - right / 2, midY - 26);
      ctx.fillText('view', W - right / 2, midY - 14);
      ctx.strokeStyle = canvasTheme(ctx.canvas).grid ?? '#e1e4e8';
      ctx.setLineDash([3, 3]);
      ctx.beginPath();
      ctx.moveTo(W - right, top);
      ctx.lineTo(W - right, H - bottom);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.textAlign = 'right';
    states.tailDeg.forEach((d, i) => ctx.fillText(`${signed(d)}°`, left - 8, top + (tails - 1 - i + 0.5) * ch + 4));
    ctx.save();
    ctx.translate(14, midY);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillText('tail angle', 0, 0);
    ctx.restore();
    for (const bin of layout.columns) {
      for (let t = 0; t < tails; t++) circle(ctx, ...pos(bin * tails + t), 2, { stroke: '#e6e8eb', width: 1 });
    }

    const { transitions } = graph;
    const edges = [];
    for (let a = 0; a < nodes; a++) {
      for (let b = 0; b < nodes; b++) {
        const c = transitions[a * nodes + b];
        if (c > 0) edges.push([a, b, c]);
      }
    }
    const maxWeight = Math.max(1, ...weight);
    const radius = (node) => 4 + 11 * Math.sqrt(weight[node] / maxWeight);
    if (edges.length === 0) {
      ctx.fillStyle = canvasTheme(ctx.canvas).muted ?? '#999';
      ctx.textAlign = 'center';
      ctx.font = '13px system-ui, sans-serif';
      ctx.fillText('no decisions in this arena yet', left + (layout.columns.length * cw) / 2, midY);
      ctx.textAlign = 'left';
      return;
    }
    const maxCount = Math.max(...edges.map((e) => e[2]));
    // Label the heaviest edges only, so the counts stay readable.
    const labelled = new Set(edges.slice().sort((x, y) => y[2] - x[2]).slice(0, 24));
    const labels = [];
    // The explained update's transition (tasks/explain.js), in the running arena's graph.
    const lit = current >= 0 ? this.view.explain?.transition : null;
    for (const edge of edges) {
      const [a, b, c] = edge;
      const t = Math.sqrt(c / maxCount);
      ctx.strokeStyle = `rgba(47, 111, 223, ${0.25 + 0.65 * t})`;
      ctx.fillStyle = ctx.strokeStyle;
      ctx.lineWidth = 0.8 + 3.5 * t;
      if (lit && a === lit[0] && b === lit[1]) {
        ctx.strokeStyle = ctx.fillStyle = '#e0902b';
        ctx.lineWidth = 5;
      }
      const [ax, ay] = pos(a);
      if (a === b) {
        const r = radius(a);
        const lr = 7;
        circle(ctx, ax + r * 0.7, ay - r * 0.7, lr, { stroke: ctx.strokeStyle });
        if (labelled.has(edge)) labels.push([String(c), ax + r * 0.7 + lr + 2, ay - r * 0.7 - lr]);
        continue;
      }
      const [bx, by] = pos(b);
      const dx = bx - ax;
      const dy = by - ay;
      const len = Math.hypot(dx, dy);
      // Bend to the right of the direction of travel, so a→b and b→a do not overlap.
      const bend = Math.max(10, 0.18 * len);
      const mx = (ax + bx) / 2 + (dy / len) * bend;
      const my = (ay + by) / 2 - (dx / len) * bend;
      const rb = radius(b) + 2;
      // End on the target node's rim along the curve's final tangent.
      const tx = bx - mx;
      const ty = by - my;
      const tl = Math.hypot(tx, ty);
      const ex = bx - (tx / tl) * rb;
      const ey = by - (ty / tl) * rb;
      ctx.beginPath();
      ctx.moveTo(ax, ay);
      ctx.quadraticCurveTo(mx, my, ex, ey);
      ctx.stroke();
      const ang = Math.atan2(ty, tx);
      const ah = 4 + ctx.lineWidth;
      ctx.beginPath();
      ctx.moveTo(ex, ey);
      ctx.lineTo(ex - ah * Math.cos(ang - 0.4), ey - ah * Math.sin(ang - 0.4));
      ctx.lineTo(ex - ah * Math.cos(ang + 0.4), ey - ah * Math.sin(ang + 0.4));
      ctx.closePath();
      ctx.fill();
      if (labelled.has(edge)) labels.push([String(c), 0.25 * ax + 0.5 * mx + 0.25 * ex, 0.25 * ay + 0.5 * my + 0.25 * ey]);
    }
    for (let s = 0; s < nodes; s++) {
      if (weight[s] === 0) continue;
      const [px, py] = pos(s);
      const kind = states.kind(frame.reward, s);
      circle(ctx, px, py, radius(s), {
        fill: kind === 'reward' ? '#3a9b5c' : kind === 'penalty' ? '#d9534f' : '#2f6fdf',
        stroke: s === current ? '#f0ad4e' : '#fff',
        width: s === current ? 3 : 1.5,
      });
    }
    ctx.font = '11px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.lineWidth = 3;
    ctx.strokeStyle = 'rgba(255, 255, 255, 0.9)';
    for (const [text, lx, ly] of labels) {
      ctx.strokeText(text, lx, ly + 3);
      ctx.fillStyle = canvasTheme(ctx.canvas).ink ?? '#1d2127';
      ctx.fillText(text, lx, ly + 3);
    }
    ctx.textAlign = 'left';
  }
}
