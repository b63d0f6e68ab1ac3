// The light-snake's top view: links, both wires with their tension, the tail pulley, the light,
// the pegs (with where pushed ones started), the head's trail, and under it the instruments
// (the sensor's x on Table I's bins, the tail on Table II's angles). It only draws what it is
// handed; its own state is the camera's zoom and the trail.
import { circle, deg, setupCanvas, signed } from './canvas.js';
import { SENSOR_RANGE } from './scene.js';
import { canvasTheme } from '../../theme.js';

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

export class ArenaView {
  constructor(canvas) {
    this.ctx = setupCanvas(canvas, 400, 490);
    this.extent = 1.25;
    this.trail = [];
    this.pegOrigins = null;
    this.lastTime = -1;
  }

  // `scene` is the frame's pose read by scene.js; `trials` the finished trials so far.
  draw({ frame, info, states, scene, trials }) {
    Object.assign(this, { frame, info, states, scene, trials });
    const ctx = this.ctx;
    const { header: p, links, pegs } = scene;
    const { time, light_x: lightX, light_y: lightY, sensor_x: x } = p;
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
    ctx.fillStyle = canvasTheme(ctx.canvas).bg ?? '#fbfbf8';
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
    ctx.strokeStyle = canvasTheme(ctx.canvas).grid ?? '#ecedf0';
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
    ctx.fillStyle = canvasTheme(ctx.canvas).muted ?? '#666';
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
    [[1, p.tension_left], [-1, p.tension_right]].forEach(([side, tension]) => {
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
    spoke(p.tail_target, r * 1.35, '#a05fd0', 1.5);
    spoke(p.tail_angle, r, '#1d2127', 2.5);
  }

  drawHud(ctx, W, H, time) {
    const f = this.frame;
    ctx.font = '12px system-ui, sans-serif';
    ctx.fillStyle = canvasTheme(ctx.canvas).ink ?? '#1d2127';
    ctx.textAlign = 'left';
    ctx.fillText(`trial ${this.trials + 1} · ${time.toFixed(1)} s of ${this.info.config.trial_seconds} s`, 10, 18);
    const { sensor_x: x, state } = this.scene.header;
    ctx.fillText(Number.isNaN(x) ? 'x: light out of view' : `x = ${x.toFixed(2)} · state ${state}`, 10, 34);
    ctx.textAlign = 'right';
    ctx.fillText(`${f.arena === 'pegs' ? 'peg arena' : 'empty arena'} · ${f.reward === 'approach-the-light' ? 'approach' : 'circle'} the light`, W - 10, 18);
    ctx.fillStyle = f.frozen ? '#a05fd0' : '#3a9b5c';
    ctx.fillText(f.frozen ? 'table unchanged · greedy' : '', W - 10, 34);
    // Wire tension key.
    const wires = this.info.config.env.wires;
    ctx.textAlign = 'right';
    ctx.fillStyle = canvasTheme(ctx.canvas).muted ?? '#666';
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
    const { sensor_x: x, tail_angle: psi, tail_target: target, light_bin: lightBin, tail_bin: tailBin } = p;
    const preset = this.frame.reward;
    const left = 58;
    const width = W - left - 14;
    const top = H + 12;
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillStyle = canvasTheme(ctx.canvas).ink ?? '#1d2127';
    ctx.fillText('light x', 8, top + 11);
    const [, xMax] = SENSOR_RANGE;
    this.states.lightBins.forEach(([lo, hi], bin) => {
      // The colour of the bin under the tail state the robot is in.
      const kind = this.states.kind(preset, bin * this.states.tails + Math.max(0, tailBin));
      ctx.fillStyle = kind === 'penalty' ? '#f6d3d0' : kind === 'reward' ? '#cdebd6' : '#eef0f3';
      ctx.fillRect(left + (lo / xMax) * width, top, ((hi - lo) / xMax) * width - 1, 16);
      ctx.fillStyle = bin === lightBin ? '#1d2127' : '#888';
      ctx.textAlign = 'center';
      ctx.fillText(String(bin), left + (((lo + hi) / 2) / xMax) * width, top + 12);
    });
    ctx.textAlign = 'left';
    ctx.fillStyle = canvasTheme(ctx.canvas).muted ?? '#777';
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
      const mx = left + (x / xMax) * width;
      ctx.fillStyle = canvasTheme(ctx.canvas).ink ?? '#1d2127';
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
    ctx.fillStyle = canvasTheme(ctx.canvas).ink ?? '#1d2127';
    ctx.fillText('tail ψ', 8, ty + 4);
    const at = (degrees) => left + ((degrees + 62.5) / 125) * width;
    ctx.strokeStyle = canvasTheme(ctx.canvas).grid ?? '#c9ccd3';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(at(-62.5), ty);
    ctx.lineTo(at(62.5), ty);
    ctx.stroke();
    this.states.tailDeg.forEach((d, i) => {
      circle(ctx, at(d), ty, i === tailBin ? 5 : 3.5, { fill: i === tailBin ? '#a05fd0' : '#c9ccd3' });
      ctx.fillStyle = canvasTheme(ctx.canvas).muted ?? '#777';
      ctx.textAlign = 'center';
      ctx.fillText(`${signed(d)}°`, at(d), ty + 16);
    });
    ctx.textAlign = 'left';
    ctx.strokeStyle = canvasTheme(ctx.canvas).ink ?? '#1d2127';
    ctx.lineWidth = 3;
    ctx.beginPath();
    ctx.moveTo(at(deg(psi)), ty - 8);
    ctx.lineTo(at(deg(psi)), ty + 8);
    ctx.stroke();
    circle(ctx, at(deg(target)), ty, 7.5, { stroke: '#a05fd0', width: 1.5 });
  }
}
