// Page side of the light-seeking passive snake (after the light-seeking snake-robot paper): the top view (links, both wires with
// their tension, the light, pegs), the sensor and state, the 35×3 Q-table, the learning curve,
// the state-transition graphs of the empty and the peg arena side by side (the paper's
// Figs. 11–12) with their total variation distance, the reward switch, the one-click transfer to
// the peg arena, settings and export/import. It only draws what the worker sends.
//
// Pace: the speed menu counts simulated time against wall time ("real time" = one simulated
// second per second; the `speed` attribute is that factor, or `max`). "As fast as it goes" runs
// whole 2.5 s decisions without recording poses, so the top view then jumps from decision to
// decision. Step moves on by one decision (2.5 s). At finite speeds the simulation runs up to
// one decision ahead of the shown moment, so the Q-table and graphs lead the picture by ≤ 2.5 s.
import { LiveChart } from '../../chart.js';
import { STEP_SECONDS } from './worker.js';
import { download, el, heat, onFileDrop } from '../ui.js';

const REAL_TIME = 1 / STEP_SECONDS; // clock steps per second
const HEADER = 15;
const LINK = 6;
const PEG = 4;
// Table I (light direction x) and Table II (tail angle) of the paper; the Rust side owns the
// binning, these are its labels.
const LIGHT_BINS = [[0, 1.19], [1.19, 1.45], [1.45, 2.05], [2.05, 2.95], [2.95, 3.55], [3.55, 3.8], [3.8, 5]];
const TAIL_DEG = [-50, -25, 0, 25, 50];
const TAILS = TAIL_DEG.length;
const OUT_OF_VIEW = LIGHT_BINS.length * TAILS;
const REWARDS = { circle: 'circle-the-light', approach: 'approach-the-light' };

// Slack (0 N) grey and thin, through orange, to the motor's limit red and thick: apart from the
// blue body it is drawn on.
function tensionStyle(tension, max) {
  const t = Math.max(0, Math.min(1, tension / max));
  const stops = [[185, 190, 198], [240, 140, 20], [200, 30, 30]];
  const [a, b] = t < 0.5 ? [stops[0], stops[1]] : [stops[1], stops[2]];
  const u = t < 0.5 ? t * 2 : t * 2 - 1;
  const mix = (i) => Math.round(a[i] + (b[i] - a[i]) * u);
  return { color: `rgb(${mix(0)}, ${mix(1)}, ${mix(2)})`, width: 1 + 3.5 * t };
}

// A circle, filled and/or outlined with the given styles (the others are left as they are).
function circle(ctx, x, y, r, { fill, stroke, width, dash } = {}) {
  ctx.beginPath();
  ctx.arc(x, y, r, 0, 2 * Math.PI);
  if (fill) {
    ctx.fillStyle = fill;
    ctx.fill();
  }
  if (stroke) {
    ctx.strokeStyle = stroke;
    if (width) ctx.lineWidth = width;
    if (dash) ctx.setLineDash(dash);
    ctx.stroke();
    if (dash) ctx.setLineDash([]);
  }
}

const deg = (rad) => (rad * 180) / Math.PI;
const signed = (v, digits = 0) => `${v > 0 ? '+' : v < 0 ? '−' : ''}${Math.abs(v).toFixed(digits)}`;

// What the current preset pays in each state: 'reward', 'penalty' (the trial ends) or ''; as
// `LightSnakeEnv::reward` on the Rust side pays it.
function stateKind(preset, state) {
  if (state === OUT_OF_VIEW) return 'penalty';
  const light = Math.floor(state / TAILS);
  const tail = state % TAILS;
  if (preset === 'approach-the-light') return light === 3 ? 'reward' : '';
  if (light >= 3) return 'penalty';
  return light === 1 && tail === 1 ? 'reward' : '';
}

// A node's size: decisions taken from it, or for a state where trials end, arrivals.
function nodeWeights(graph, nodes) {
  const incoming = new Array(nodes).fill(0);
  for (let a = 0; a < nodes; a++) for (let b = 0; b < nodes; b++) incoming[b] += graph.transitions[a * nodes + b];
  return graph.visits.map((v, i) => Math.max(v, incoming[i]));
}

function stateName(state) {
  if (state < 0 || state === OUT_OF_VIEW) return 'light out of view';
  const light = Math.floor(state / TAILS);
  return `state ${state} = light bin ${light} × tail ${signed(TAIL_DEG[state % TAILS])}°`;
}

function setupCanvas(canvas, width, height) {
  const dpr = Math.max(1, Math.min(3, globalThis.devicePixelRatio || 1));
  canvas.width = Math.round(width * dpr);
  canvas.height = Math.round(height * dpr);
  canvas.style.width = `${width}px`;
  canvas.style.aspectRatio = `${width} / ${height}`;
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return ctx;
}

export class View {
  static title = 'Light-seeking passive snake — six links, two wires, Q-learning, after the paper on a light-seeking snake robot with abstracted state-action spaces';

  static clock = {
    speeds: [
      ['slow motion (¼×)', REAL_TIME / 4], ['real time', REAL_TIME], ['3× real time', 3 * REAL_TIME],
      ['10× real time', 10 * REAL_TIME], ['30× real time', 30 * REAL_TIME], ['100× real time', 100 * REAL_TIME],
      ['as fast as it goes', Infinity],
    ],
    speedScale: REAL_TIME,
    defaultSpeed: 10,
    stepSize: Math.round(2.5 * REAL_TIME),
    rate: (stepsPerSecond) => `${(stepsPerSecond / REAL_TIME).toFixed(stepsPerSecond < 10 * REAL_TIME ? 1 : 0)}× real time`,
  };

  constructor(root, lab) {
    this.lab = lab;
    this.info = null;
    this.frame = null;
    this.graphs = null;
    this.trials = 0;
    this.lastTrial = null;
    this.extent = 1.25;
    this.trail = [];
    this.pegOrigins = null;
    this.lastTime = -1;

    const field = (label, name, value, extra = {}) =>
      el('label', {}, label, el('input', { name, value: String(value), size: '6', ...extra }));
    this.form = el('form', { class: 'settings', onsubmit: (e) => { e.preventDefault(); lab.reset(); } },
      el('fieldset', {}, el('legend', {}, 'Learning'),
        field('seed', 'seed', 0, { type: 'number', min: '0' }),
        field('α (learning rate)', 'learning_rate', 0.2),
        field('γ (discount)', 'discount', 0.5),
        field('ε (exploration)', 'epsilon', 0.1),
        field('trial length, s', 'trial_seconds', 50),
        el('label', {}, 'trials run in ', el('select', { name: 'arena' },
          new Option('the empty arena (paper: learning)', 'empty'), new Option('the peg arena', 'pegs'))),
        el('div', { class: 'presets' }, 'presets: ',
          el('button', { type: 'button', onclick: () => this.preset() }, 'paper (α 0.2, γ 0.5, ε 0.1, 50 s trials)'))),
      el('button', { type: 'submit', class: 'primary' }, 'Apply (restarts learning)'));

    this.rewardInputs = Object.entries({ circle: 'circle the light (paper)', approach: 'approach the light' }).map(([key, label]) => {
      const input = el('input', { type: 'radio', name: 'reward', value: REWARDS[key] });
      input.addEventListener('change', () => this.switchReward(input.value));
      return el('label', {}, input, ` ${label}`);
    });
    this.rewardInputs[0].firstChild.checked = true;

    this.canvas = el('canvas', { class: 'arena', 'aria-label': 'top view of the snake, the light and the pegs' });
    this.ctx = setupCanvas(this.canvas, 400, 490);
    this.stats = el('div', { class: 'stats' });
    this.applyButton = el('button', { type: 'button', class: 'primary', onclick: () => this.applyInPegs() }, 'Apply in the peg arena');
    this.learnButton = el('button', { type: 'button', onclick: () => this.learnHere() }, 'Back to learning (empty arena)');
    this.tableEl = el('table', { class: 'qtable compact' });
    this.fileInput = el('input', { type: 'file', accept: '.json,application/json', hidden: '' });
    this.fileInput.onchange = () => this.fileInput.files[0] && this.importFile(this.fileInput.files[0]);
    this.graphCanvases = ['empty', 'pegs'].map(() => el('canvas', { class: 'graph' }));
    this.graphCtx = this.graphCanvases.map((c) => setupCanvas(c, 490, 330));
    this.graphCaptions = this.graphCanvases.map(() => el('figcaption'));
    this.distanceEl = el('p', { class: 'distance' });
    const charts = el('div', { class: 'charts' });

    root.append(
      el('div', { class: 'columns' },
        el('div', { class: 'col arena-col' }, this.canvas, this.stats,
          el('div', { class: 'row reward-switch' }, 'reward: ', ...this.rewardInputs),
          el('div', { class: 'row' }, this.applyButton, this.learnButton),
          el('div', { class: 'row' },
            el('button', { type: 'button', onclick: () => this.exportJson() }, 'Export JSON'),
            el('button', { type: 'button', onclick: () => this.fileInput.click() }, 'Import JSON…'),
            this.fileInput)),
        el('div', { class: 'col charts-col' }, charts),
        el('div', { class: 'col table-col' },
          el('h3', {}, 'Q-table ', el('small', {}, '★ greedy · red high, blue low')),
          el('p', { class: 'legend' }, el('span', { class: 'swatch reward' }), 'rewarded state ',
            el('span', { class: 'swatch penalty' }), 'penalty, trial ends'),
          this.tableEl)),
      el('h3', {}, 'State-transition graphs ',
        el('small', {}, 'nodes: visited states (area ∝ visits) · arrows: transitions, labelled with counts (paper Figs. 11–12)')),
      el('div', { class: 'graphs' },
        ...this.graphCanvases.map((c, i) => el('figure', {}, c, this.graphCaptions[i]))),
      this.distanceEl,
      el('p', { class: 'hint' }, 'Each graph counts every decision in its arena since the last "Clear graphs", learning included. '
        + 'For the paper\'s comparison of acquired behaviours: clear the graphs, tick "watch greedy policy" for a few trials, '
        + 'then press "Apply in the peg arena".'),
      el('div', { class: 'row' }, el('button', { type: 'button', onclick: () => lab.command('clearGraphs').catch(() => {}) }, 'Clear graphs')),
      el('details', { class: 'settings-box' }, el('summary', {}, 'Settings'), this.form));
    this.rewardChart = new LiveChart(charts, {
      title: 'Reward per trial (learning curve)', xLabel: 'trial', width: 330, height: 200,
      series: ['learning', 'greedy, empty', 'greedy, pegs'],
    });
    this.lengthChart = new LiveChart(charts, { title: 'Trial length, simulated s', xLabel: 'trial', width: 330, height: 170, series: ['seconds'] });
    onFileDrop(root, (file) => this.importFile(file));
  }

  preset() {
    const f = this.form.elements;
    f.learning_rate.value = '0.2';
    f.discount.value = '0.5';
    f.epsilon.value = '0.1';
    f.trial_seconds.value = '50';
  }

  reward() {
    return this.rewardInputs.map((l) => l.firstChild).find((i) => i.checked).value;
  }

  setRewardInput(preset) {
    for (const label of this.rewardInputs) label.firstChild.checked = label.firstChild.value === preset;
  }

  configFromAttributes(host) {
    const f = this.form.elements;
    const attrs = { seed: 'seed', alpha: 'learning_rate', gamma: 'discount', epsilon: 'epsilon', 'trial-seconds': 'trial_seconds', arena: 'arena' };
    for (const [attr, name] of Object.entries(attrs)) {
      if (host.hasAttribute(attr)) f[name].value = host.getAttribute(attr);
    }
    if (host.hasAttribute('reward')) {
      const wanted = host.getAttribute('reward');
      this.setRewardInput(REWARDS[wanted] ?? wanted);
      if (this.reward() !== (REWARDS[wanted] ?? wanted)) throw new Error(`unknown reward '${wanted}' (known: circle, approach)`);
    }
    return this.config();
  }

  // The form as a LightSnakeLabConfig; non-numbers are passed through so Rust names the bad field.
  config() {
    const f = this.form.elements;
    const num = (name) => (f[name].value.trim() === '' ? NaN : Number(f[name].value));
    return {
      seed: num('seed'),
      trial_seconds: num('trial_seconds'),
      env: { reward: this.reward(), arena: f.arena.value },
      learning: {
        learning_rate: num('learning_rate'),
        discount: num('discount'),
        epsilon: { start: num('epsilon'), decay: 1, min: 0 },
      },
    };
  }

  beforeReset() {
    this.rewardChart.clear();
    this.lengthChart.clear();
    this.trials = 0;
    this.lastTrial = null;
  }

  onInfo(info) {
    this.info = info;
    if (!this.tableRows) this.buildTable();
  }

  buildTable() {
    const head = el('tr', {}, el('th', { title: "Table I: the light direction x's bin" }, 'light'), el('th', { title: 'Table II: the tail angle' }, 'tail'),
      ...this.info.actionLabels.map((l) => el('th', {}, l.replace(' deg', '°').replace('tail ', '').replace('-', '−'))));
    const body = el('tbody');
    this.tableRows = [];
    for (let s = 0; s < OUT_OF_VIEW; s++) {
      const light = Math.floor(s / TAILS);
      const tail = s % TAILS;
      const tr = body.insertRow();
      if (tail === 0) {
        const [lo, hi] = LIGHT_BINS[light];
        const side = light < 3 ? 'right' : light === 3 ? 'ahead' : 'left';
        const th = el('th', { rowspan: String(TAILS), class: 'light', scope: 'rowgroup' },
          el('b', {}, String(light)), ` ${side}`, el('br'), el('small', {}, `x ${light === 0 ? '[' : '('}${lo}, ${hi}]`));
        tr.append(th);
      }
      tr.append(el('th', { class: 'label', scope: 'row' }, `${signed(TAIL_DEG[tail])}°`));
      const cells = [];
      for (let a = 0; a < 3; a++) cells.push(tr.insertCell());
      if (tail === 0) tr.classList.add('group');
      this.tableRows.push({ tr, cells, lightCell: tail === 0 ? tr.cells[0] : null });
    }
    this.tableEl.replaceChildren(el('thead', {}, head), body);
    this.tableKey = null;
  }

  // Frames can come faster than the display (at full speed the next request goes out as soon
  // as a frame is handled): keep the newest and draw it at the next animation frame, so
  // handling a frame stays short and the worker is not kept waiting on the drawing.
  onFrame(frame) {
    this.frame = frame;
    if (frame.history.length) this.addTrials(frame.history);
    if (frame.graphs) {
      this.graphs = frame.graphs;
      this.graphsChanged = true;
    }
    if (!this.info || this.drawPending) return;
    this.drawPending = true;
    requestAnimationFrame(() => {
      this.drawPending = false;
      this.draw();
    });
  }

  draw() {
    const frame = this.frame;
    this.setRewardInput(frame.reward);
    this.applyButton.disabled = frame.frozen;
    this.learnButton.disabled = !frame.frozen && frame.arena === 'empty';
    this.drawArena();
    this.updateTable();
    this.updateStats();
    if (this.graphsChanged) {
      this.graphsChanged = false;
      this.drawGraphs();
    }
  }

  addTrials(records) {
    const rewards = [];
    const lengths = [];
    for (const r of records) {
      const series = r.mode === 'train' ? 0 : r.arena === 'empty' ? 1 : 2;
      const row = [r.trial, null, null, null];
      row[1 + series] = r.total_reward;
      rewards.push(row);
      lengths.push([r.trial, r.seconds]);
    }
    this.rewardChart.append(rewards);
    this.lengthChart.append(lengths);
    this.trials = records[records.length - 1].trial;
    this.lastTrial = records[records.length - 1];
  }

  // --- the top view -------------------------------------------------------------------------

  drawArena() {
    const ctx = this.ctx;
    const p = this.frame.pose;
    const [n, pegCount, time, lightX, lightY, x] = p;
    const links = [];
    for (let i = 0; i < n; i++) {
      const o = HEADER + i * LINK;
      links.push({ x: p[o], y: p[o + 1], angle: p[o + 2], length: p[o + 3], width: p[o + 4], wedge: p[o + 5] === 1 });
    }
    const pegs = [];
    for (let i = 0; i < pegCount; i++) {
      const o = HEADER + n * LINK + i * PEG;
      pegs.push({ x: p[o], y: p[o + 1], r: p[o + 2], movable: p[o + 3] === 1 });
    }
    // A new trial: the clock went back or the pegs were scattered anew (a fixed peg moved; the
    // first trial's pegs are scattered again when it starts). The trail starts over.
    const origins = this.pegOrigins;
    const rescattered = !origins || origins.length !== pegs.length
      || pegs.some((g, i) => !g.movable && (g.x !== origins[i][0] || g.y !== origins[i][1]));
    if (time < this.lastTime || rescattered) {
      this.pegOrigins = pegs.map((g) => [g.x, g.y]);
      this.trail = [];
    }
    this.lastTime = time;
    const head = links[0];
    const tip = [head.x + (head.length / 2) * Math.cos(head.angle), head.y + (head.length / 2) * Math.sin(head.angle)];
    this.trail.push(tip);
    if (this.trail.length > 1500) this.trail.shift();

    // Zoom out at once when the body leaves the view, back in slowly.
    let far = 0;
    for (const l of links) far = Math.max(far, Math.abs(l.x - lightX) + l.length, Math.abs(l.y - lightY) + l.length);
    const wanted = Math.min(3.2, Math.max(pegs.length ? 1.2 : 0.75, far + 0.2));
    this.extent = wanted > this.extent ? wanted : this.extent + (wanted - this.extent) * 0.05;

    const W = 400;
    const H = 400;
    const scale = W / 2 / this.extent;
    const toPx = (wx, wy) => [W / 2 + (wx - lightX) * scale, H / 2 - (wy - lightY) * scale];
    ctx.save();
    ctx.fillStyle = '#fbfbf8';
    ctx.fillRect(0, 0, W, 490);
    ctx.beginPath();
    ctx.rect(0, 0, W, H);
    ctx.clip();
    this.drawGround(ctx, toPx, scale, W, H);
    this.drawLight(ctx, toPx, scale, lightX, lightY);
    this.drawPegs(ctx, toPx, scale, pegs);
    this.drawTrail(ctx, toPx);
    this.drawBody(ctx, toPx, scale, links);
    this.drawWires(ctx, toPx, scale, links, p);
    this.drawPulley(ctx, toPx, scale, links, p);
    if (!Number.isNaN(x)) {
      ctx.strokeStyle = 'rgba(214, 160, 0, 0.55)';
      ctx.setLineDash([4, 4]);
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(...toPx(...tip));
      ctx.lineTo(...toPx(lightX, lightY));
      ctx.stroke();
      ctx.setLineDash([]);
    }
    this.drawHud(ctx, W, H, time);
    ctx.restore();
    this.drawInstruments(ctx, W, H, p);
  }

  drawGround(ctx, toPx, scale, W, H) {
    ctx.strokeStyle = '#ecedf0';
    ctx.lineWidth = 1;
    const grid = 0.25;
    const [ox, oy] = toPx(0, 0);
    for (let gx = ox % (grid * scale); gx < W; gx += grid * scale) {
      ctx.beginPath(); ctx.moveTo(gx, 0); ctx.lineTo(gx, H); ctx.stroke();
    }
    for (let gy = oy % (grid * scale); gy < H; gy += grid * scale) {
      ctx.beginPath(); ctx.moveTo(0, gy); ctx.lineTo(W, gy); ctx.stroke();
    }
    // The paper's auxiliary circle (Fig. 7), which the robot cannot see: 0.5 m, where trials start.
    circle(ctx, ox, oy, 0.5 * scale, { stroke: '#c9ccd3', dash: [5, 5] });
    // Scale bar.
    ctx.fillStyle = '#666';
    ctx.fillRect(12, H - 14, 0.25 * scale, 3);
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillText('0.25 m', 12, H - 19);
  }

  drawLight(ctx, toPx, scale, lx, ly) {
    const [cx, cy] = toPx(lx, ly);
    const glow = ctx.createRadialGradient(cx, cy, 0, cx, cy, 0.4 * scale);
    glow.addColorStop(0, 'rgba(255, 214, 10, 0.55)');
    glow.addColorStop(1, 'rgba(255, 214, 10, 0)');
    circle(ctx, cx, cy, 0.4 * scale, { fill: glow });
    if (this.frame.reward === 'approach-the-light') {
      circle(ctx, cx, cy, this.info.config.env.reach_radius * scale, { stroke: 'rgba(58, 155, 92, 0.8)', width: 1, dash: [3, 3] });
    }
    circle(ctx, cx, cy, Math.max(4, 0.03 * scale), { fill: '#ffd60a', stroke: '#9a7b00', width: 1.5 });
  }

  drawPegs(ctx, toPx, scale, pegs) {
    pegs.forEach((g, i) => {
      const [px, py] = toPx(g.x, g.y);
      const r = Math.max(2, g.r * scale);
      if (g.movable) {
        // Where a pushed peg started, and the way it went.
        const [ox, oy] = toPx(...this.pegOrigins[i]);
        if (Math.hypot(px - ox, py - oy) > 1.5) {
          circle(ctx, ox, oy, r, { stroke: 'rgba(200, 120, 20, 0.5)', width: 1, dash: [2, 2] });
          ctx.beginPath();
          ctx.moveTo(ox, oy);
          ctx.lineTo(px, py);
          ctx.stroke();
        }
        circle(ctx, px, py, r, { fill: '#f0b44c', stroke: '#a8650f', width: 1.5 });
        circle(ctx, px, py, r * 0.3, { fill: '#a8650f' });
      } else {
        circle(ctx, px, py, r, { fill: '#5b626d', stroke: '#30353c', width: 1.5 });
      }
    });
  }

  // The head's path this trial; a jump (poses a decision apart at full speed) breaks the line.
  drawTrail(ctx, toPx) {
    ctx.strokeStyle = 'rgba(47, 111, 223, 0.28)';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    this.trail.forEach(([x, y], i) => {
      const prev = this.trail[i - 1];
      if (prev && Math.hypot(x - prev[0], y - prev[1]) < 0.15) ctx.lineTo(...toPx(x, y));
      else ctx.moveTo(...toPx(x, y));
    });
    ctx.stroke();
  }

  // Both wires run along the sides at the wire offset b, from the head to the tail pulley.
  drawWires(ctx, toPx, scale, links, p) {
    const wires = this.info.config.env.wires;
    const b = wires.wire_offset;
    const tail = links[links.length - 1];
    const pulley = this.pulleyCentre(tail);
    [[1, p[9]], [-1, p[10]]].forEach(([side, tension]) => {
      const points = [];
      links.forEach((l, i) => {
        const c = Math.cos(l.angle);
        const s = Math.sin(l.angle);
        const nx = -s * b * side;
        const ny = c * b * side;
        // The wires are anchored at the head's back; the wedge is too narrow further forward.
        if (i > 0) points.push([l.x + (c * l.length) / 2 + nx, l.y + (s * l.length) / 2 + ny]);
        points.push([l.x - (c * l.length) / 2 + nx, l.y - (s * l.length) / 2 + ny]);
      });
      // Onto the pulley's rim on this side.
      const c = Math.cos(tail.angle);
      const s = Math.sin(tail.angle);
      const r = wires.pulley_radius;
      points.push([pulley[0] - s * r * side, pulley[1] + c * r * side]);
      const style = tensionStyle(tension, wires.max_tension);
      ctx.strokeStyle = style.color;
      ctx.lineWidth = style.width;
      ctx.lineJoin = 'round';
      ctx.beginPath();
      points.forEach((pt, i) => (i ? ctx.lineTo(...toPx(...pt)) : ctx.moveTo(...toPx(...pt))));
      ctx.stroke();
    });
  }

  pulleyCentre(tail) {
    const back = tail.length / 2 + this.info.config.env.wires.pulley_radius * 0.6;
    return [tail.x - Math.cos(tail.angle) * back, tail.y - Math.sin(tail.angle) * back];
  }

  drawBody(ctx, toPx, scale, links) {
    links.forEach((l, i) => {
      const [px, py] = toPx(l.x, l.y);
      ctx.save();
      ctx.translate(px, py);
      ctx.rotate(-l.angle);
      const hl = (l.length / 2) * scale;
      const hw = (l.width / 2) * scale;
      ctx.fillStyle = i === 0 ? 'rgba(29, 78, 170, 0.85)' : 'rgba(47, 111, 223, 0.55)';
      ctx.strokeStyle = '#1d3f8a';
      ctx.lineWidth = 1.2;
      ctx.beginPath();
      if (l.wedge) {
        ctx.moveTo(hl, 0);
        ctx.lineTo(-hl, -hw);
        ctx.lineTo(-hl, hw);
        ctx.closePath();
      } else {
        ctx.rect(-hl * 0.94, -hw, 2 * hl * 0.94, 2 * hw);
      }
      ctx.fill();
      ctx.stroke();
      ctx.restore();
      if (i > 0) {
        const [jx, jy] = toPx(l.x + (Math.cos(l.angle) * l.length) / 2, l.y + (Math.sin(l.angle) * l.length) / 2);
        circle(ctx, jx, jy, 2.2, { fill: '#1d2127' });
      }
    });
  }

  // The tail pulley: its spoke shows the tail angle ψ, the longer thin one the target.
  drawPulley(ctx, toPx, scale, links, p) {
    const tail = links[links.length - 1];
    const [cx, cy] = toPx(...this.pulleyCentre(tail));
    const r = Math.max(4, this.info.config.env.wires.pulley_radius * scale);
    circle(ctx, cx, cy, r, { fill: '#fff', stroke: '#1d2127', width: 1.5 });
    const spoke = (angle, len, color, width) => {
      const a = tail.angle + Math.PI + angle;
      ctx.strokeStyle = color;
      ctx.lineWidth = width;
      ctx.beginPath();
      ctx.moveTo(cx, cy);
      ctx.lineTo(cx + Math.cos(a) * len, cy - Math.sin(a) * len);
      ctx.stroke();
    };
    spoke(p[8], r * 1.35, '#a05fd0', 1.5);
    spoke(p[7], r, '#1d2127', 2.5);
  }

  drawHud(ctx, W, H, time) {
    const f = this.frame;
    ctx.font = '12px system-ui, sans-serif';
    ctx.fillStyle = '#1d2127';
    ctx.textAlign = 'left';
    ctx.fillText(`trial ${this.trials + 1} · ${time.toFixed(1)} s of ${this.info.config.trial_seconds} s`, 10, 18);
    const [, , , , , x, state] = f.pose;
    ctx.fillText(Number.isNaN(x) ? 'x: light out of view' : `x = ${x.toFixed(2)} · state ${state}`, 10, 34);
    ctx.textAlign = 'right';
    ctx.fillText(`${f.arena === 'pegs' ? 'peg arena' : 'empty arena'} · ${f.reward === 'approach-the-light' ? 'approach' : 'circle'} the light`, W - 10, 18);
    ctx.fillStyle = f.frozen ? '#a05fd0' : '#3a9b5c';
    ctx.fillText(f.frozen ? 'table unchanged · greedy' : '', W - 10, 34);
    // Wire tension key.
    const wires = this.info.config.env.wires;
    ctx.textAlign = 'right';
    ctx.fillStyle = '#666';
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillText(`wire tension 0 … ${wires.max_tension} N`, W - 10, H - 22);
    for (let i = 0; i <= 6; i++) {
      const s = tensionStyle((i / 6) * wires.max_tension, wires.max_tension);
      ctx.strokeStyle = s.color;
      ctx.lineWidth = s.width;
      ctx.beginPath();
      ctx.moveTo(W - 130 + i * 17, H - 10);
      ctx.lineTo(W - 117 + i * 17, H - 10);
      ctx.stroke();
    }
    ctx.textAlign = 'left';
  }

  // The sensor direction x on Table I's bins, and the tail on Table II's angles.
  drawInstruments(ctx, W, H, p) {
    const [, , , , , x, , psi, target, , , , , lightBin, tailBin] = p;
    const preset = this.frame.reward;
    const left = 58;
    const width = W - left - 14;
    const top = H + 12;
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillStyle = '#1d2127';
    ctx.fillText('light x', 8, top + 11);
    LIGHT_BINS.forEach(([lo, hi], bin) => {
      // The colour of the bin under the tail state the robot is in.
      const kind = stateKind(preset, bin * TAILS + Math.max(0, tailBin));
      ctx.fillStyle = kind === 'penalty' ? '#f6d3d0' : kind === 'reward' ? '#cdebd6' : '#eef0f3';
      ctx.fillRect(left + (lo / 5) * width, top, ((hi - lo) / 5) * width - 1, 16);
      ctx.fillStyle = bin === lightBin ? '#1d2127' : '#888';
      ctx.textAlign = 'center';
      ctx.fillText(String(bin), left + (((lo + hi) / 2) / 5) * width, top + 12);
    });
    ctx.textAlign = 'left';
    ctx.fillStyle = '#777';
    ctx.fillText('0 · right', left, top + 28);
    ctx.textAlign = 'center';
    ctx.fillText('2.5 ahead', left + width / 2, top + 28);
    ctx.textAlign = 'right';
    ctx.fillText('left · 5', left + width, top + 28);
    ctx.textAlign = 'left';
    if (Number.isNaN(x)) {
      ctx.fillStyle = '#d9534f';
      ctx.fillText('out of view', left + width / 2 - 30, top - 2);
    } else {
      const mx = left + (x / 5) * width;
      ctx.fillStyle = '#1d2127';
      ctx.beginPath();
      ctx.moveTo(mx, top + 1);
      ctx.lineTo(mx - 5, top - 8);
      ctx.lineTo(mx + 5, top - 8);
      ctx.closePath();
      ctx.fill();
      ctx.fillRect(mx - 1, top, 2, 16);
    }
    // Tail: Table II's five angles; the bar shows ψ, the ring the target.
    const ty = top + 44;
    ctx.fillStyle = '#1d2127';
    ctx.fillText('tail ψ', 8, ty + 4);
    const at = (degrees) => left + ((degrees + 62.5) / 125) * width;
    ctx.strokeStyle = '#c9ccd3';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(at(-62.5), ty);
    ctx.lineTo(at(62.5), ty);
    ctx.stroke();
    TAIL_DEG.forEach((d, i) => {
      circle(ctx, at(d), ty, i === tailBin ? 5 : 3.5, { fill: i === tailBin ? '#a05fd0' : '#c9ccd3' });
      ctx.fillStyle = '#777';
      ctx.textAlign = 'center';
      ctx.fillText(`${signed(d)}°`, at(d), ty + 16);
    });
    ctx.textAlign = 'left';
    ctx.strokeStyle = '#1d2127';
    ctx.lineWidth = 3;
    ctx.beginPath();
    ctx.moveTo(at(deg(psi)), ty - 8);
    ctx.lineTo(at(deg(psi)), ty + 8);
    ctx.stroke();
    circle(ctx, at(deg(target)), ty, 7.5, { stroke: '#a05fd0', width: 1.5 });
  }

  // --- Q-table --------------------------------------------------------------------------------

  updateTable() {
    const q = this.frame.qTable;
    const current = this.frame.pose[6];
    const preset = this.frame.reward;
    const key = `${preset}|${current}|${q.join(',')}`;
    if (key === this.tableKey) return;
    this.tableKey = key;
    let scale = 0;
    for (const v of q) scale = Math.max(scale, Math.abs(v));
    this.tableRows.forEach(({ tr, cells, lightCell }, s) => {
      tr.classList.toggle('current', s === current);
      tr.classList.toggle('reward', stateKind(preset, s) === 'reward');
      tr.classList.toggle('penalty', stateKind(preset, s) === 'penalty');
      if (lightCell) lightCell.classList.toggle('penalty', stateKind(preset, s) === 'penalty');
      const values = [q[s * 3], q[s * 3 + 1], q[s * 3 + 2]];
      const best = Math.max(...values);
      const tied = values.every((v) => v === best);
      values.forEach((v, a) => {
        const td = cells[a];
        const isBest = !tied && v === best;
        td.textContent = `${v.toFixed(1)}${isBest ? ' ★' : ''}`;
        td.style.background = heat(v, scale);
        td.classList.toggle('best', isBest);
      });
    });
  }

  // --- state-transition graphs ----------------------------------------------------------------

  drawGraphs() {
    const now = performance.now();
    // At full speed the counts change every frame; ten redraws a second are plenty.
    if (this.graphTimer) return;
    const wait = Math.max(0, 100 - (now - (this.graphDrawn ?? 0)));
    this.graphTimer = setTimeout(() => {
      this.graphTimer = null;
      this.graphDrawn = performance.now();
      const g = this.graphs;
      const current = this.frame.pose[6] < 0 ? OUT_OF_VIEW : this.frame.pose[6];
      const weights = { empty: nodeWeights(g.empty, g.nodes), pegs: nodeWeights(g.pegs, g.nodes) };
      // One layout for both graphs, so the same state sits at the same place: only the light
      // bins either arena has been in get a column, which spreads the visited states out.
      const seen = (node) => weights.empty[node] > 0 || weights.pegs[node] > 0;
      let columns = LIGHT_BINS.map((_, bin) => bin).filter((bin) => TAIL_DEG.some((_, t) => seen(bin * TAILS + t)));
      if (columns.length === 0) columns = LIGHT_BINS.map((_, bin) => bin);
      const layout = { columns, outOfView: seen(OUT_OF_VIEW) };
      ['empty', 'pegs'].forEach((arena, i) => {
        const here = arena === this.frame.arena;
        this.drawGraph(this.graphCtx[i], g[arena], weights[arena], g.nodes, layout, here ? current : -1);
        const doing = this.frame.frozen ? 'the learned table, unchanged' : 'learning';
        this.graphCaptions[i].textContent = `${arena === 'empty' ? 'empty arena' : 'peg arena'}${here ? ` — running now (${doing})` : ''}`;
      });
      const total = (arena) => g[arena].visits.reduce((a, b) => a + b, 0);
      const [ne, np] = [total('empty'), total('pegs')];
      this.distanceEl.textContent = ne && np
        ? `Total variation distance between the two arenas' state-visit distributions: ${g.distance.toFixed(3)} (0 = the same, 1 = no state in common) — ${ne} decisions in the empty arena, ${np} among pegs.`
        : `Total variation distance: needs decisions in both arenas (${ne} in the empty arena, ${np} among pegs so far) — learn, then press "Apply in the peg arena".`;
    }, wait);
  }

  drawGraph(ctx, graph, weight, nodes, layout, current) {
    const W = 490;
    const H = 330;
    const left = 62;
    const right = layout.outOfView ? 76 : 12; // the out-of-view node's column
    const top = 16;
    const bottom = 40;
    const cw = (W - left - right) / layout.columns.length;
    const ch = (H - top - bottom) / TAILS;
    const midY = top + (H - top - bottom) / 2;
    const column = new Map(layout.columns.map((bin, i) => [bin, i]));
    const pos = (node) => (node === OUT_OF_VIEW
      ? [W - right / 2, midY]
      : [left + (column.get(Math.floor(node / TAILS)) + 0.5) * cw, top + (TAILS - 1 - (node % TAILS) + 0.5) * ch]);
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, W, H);
    // Axes: light bin across (Table I), tail angle up (Table II).
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillStyle = '#777';
    ctx.textAlign = 'center';
    layout.columns.forEach((bin, i) => {
      const [lo, hi] = LIGHT_BINS[bin];
      ctx.fillText(`${bin}`, left + (i + 0.5) * cw, H - bottom + 13);
      ctx.fillText(`${bin === 0 ? '[' : '('}${lo}, ${hi}]`, left + (i + 0.5) * cw, H - bottom + 25);
    });
    ctx.fillText('light bin and x (0 far right · 3 ahead · 6 far left)', left + (layout.columns.length * cw) / 2, H - 3);
    if (layout.outOfView) {
      ctx.fillText('out of', W - right / 2, midY - 26);
      ctx.fillText('view', W - right / 2, midY - 14);
      ctx.strokeStyle = '#e1e4e8';
      ctx.setLineDash([3, 3]);
      ctx.beginPath();
      ctx.moveTo(W - right, top);
      ctx.lineTo(W - right, H - bottom);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.textAlign = 'right';
    TAIL_DEG.forEach((d, i) => ctx.fillText(`${signed(d)}°`, left - 8, top + (TAILS - 1 - i + 0.5) * ch + 4));
    ctx.save();
    ctx.translate(14, midY);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillText('tail angle', 0, 0);
    ctx.restore();
    for (const bin of layout.columns) {
      for (let t = 0; t < TAILS; t++) circle(ctx, ...pos(bin * TAILS + t), 2, { stroke: '#e6e8eb', width: 1 });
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
      ctx.fillStyle = '#999';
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
    for (const edge of edges) {
      const [a, b, c] = edge;
      const t = Math.sqrt(c / maxCount);
      ctx.strokeStyle = `rgba(47, 111, 223, ${0.25 + 0.65 * t})`;
      ctx.fillStyle = ctx.strokeStyle;
      ctx.lineWidth = 0.8 + 3.5 * t;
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
      const kind = stateKind(this.frame.reward, s);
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
      ctx.fillStyle = '#1d2127';
      ctx.fillText(text, lx, ly + 3);
    }
    ctx.textAlign = 'left';
  }

  // --- text, buttons, files -------------------------------------------------------------------

  updateStats() {
    const p = this.frame.pose;
    const [, , time, , , x, state, psi, target, tl, tr, setting, sum] = p;
    const f = this.frame;
    const where = `in the ${f.arena === 'pegs' ? 'peg' : 'empty'} arena`;
    const doing = f.frozen ? 'applying the learned table among pegs (greedy, learns nothing)'
      : f.mode === 'greedy' ? `watching the greedy policy ${where} (learns nothing)`
        : `learning (ε ${this.info.config.learning.epsilon.start}) ${where}`;
    const last = this.lastTrial;
    this.stats.textContent = [
      `trial ${this.trials + 1}, ${time.toFixed(1)} s — ${doing}`,
      `sensor x = ${Number.isNaN(x) ? '— (light out of view)' : x.toFixed(2)} · ${stateName(state)}`,
      `tail ψ ${signed(deg(psi), 1)}° (target ${signed(deg(target), 0)}°) · wires left ${tl.toFixed(2)} N, right ${tr.toFixed(2)} N`,
      `joint-angle sum ${signed(deg(sum), 1)}° (the wires hold ${signed(deg(setting), 1)}°)`,
      last ? `last trial ${last.trial} (${last.mode}, ${last.arena}): reward ${last.total_reward}, ${last.seconds.toFixed(1)} s, ended by ${last.end}` : '',
    ].filter(Boolean).join('\n');
    this.lab.status(`${this.trials} trials`);
  }

  async switchReward(preset) {
    await this.lab.command('setReward', { preset }).catch(() => {});
  }

  async applyInPegs() {
    await this.lab.command('applyInPegs');
    this.lab.play();
  }

  async learnHere() {
    await this.lab.command('learnHere').catch(() => {});
  }

  async exportJson() {
    download('light-snake-q-table.json', await this.lab.command('exportJson'), 'application/json');
  }

  async importFile(file) {
    await this.lab.command('importJson', { json: await file.text() }).catch(() => {});
  }
}
