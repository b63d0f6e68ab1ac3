// Page side of the co-design task (after the snake-robot co-adaptation paper): the designs being
// trained, drawn to scale and moving; the gallery of finished designs; the paper's Fig. 2 (a)
// return per design, optimised vs random, (b) total length vs within-design variation with Pearson
// ρ, (c) the top-10 designs as coloured segment bars; progress with the time left; CSV/JSON export;
// the settings. It only draws what the coordinator (coordinator.js) sends.
//
// Train starts or resumes the run, Pause stops it: the job workers are terminated, finished
// designs stay, and the designs that were in flight are trained again on resume.
import { ScatterChart } from '../../chart.js';
import { download, el } from '../ui.js';
import { drawBody, drawWorld } from './world.js';
import { KINDS, KIND_COLOR, SEGMENT_COLORS, TOP, fmt } from './style.js';
import { drawTopDesigns } from './top-designs.js';
import { paperResults } from './paper-results.js';
import { canvasTheme } from '../../theme.js';

const PROPOSERS = [
  ['fear', 'FEAR (surrogate PSO, alternating with random)'],
  ['random', 'random design search'],
  ['cmaes', 'CMA-ES on simulated return'],
];
// The kinds of design each proposer makes (every run starts with uniformly random ones).
const PROPOSER_KINDS = { fear: ['optimised', 'random', 'initial'], random: ['random', 'initial'], cmaes: ['cmaes', 'initial'] };
const SCHEDULE = ['initial_designs', 'designs', 'batch', 'seed', 'episodes'];
// The learners of the designs and the population (CodesignConfig::learner; its settings are
// Rust's defaults for co-design, CodesignConfig::default_sac / default_crossq).
const LEARNERS = [
  ['sac', 'SAC (the paper’s)'],
  ['crossq', 'CrossQ (no target networks)'],
];

function mean(values) {
  return values.reduce((a, b) => a + b, 0) / values.length;
}

// Population standard deviation, for the least-squares line through figure (b).
function std(values) {
  const m = mean(values);
  return Math.sqrt(mean(values.map((v) => (v - m) ** 2)));
}

function duration(ms) {
  const s = Math.round(ms / 1000);
  if (s < 90) return `${s} s`;
  const m = Math.round(s / 60);
  return m < 90 ? `${m} min` : `${Math.floor(m / 60)} h ${m % 60} min`;
}

// The embed attributes that set a form field: attribute → field.
const FORM_ATTRIBUTES = { proposer: 'proposer', learner: 'learner', designs: 'designs', 'initial-designs': 'initial_designs', batch: 'batch', seed: 'seed',
  episodes: 'episodes', 'episode-steps': 'episode_steps', workers: 'workers' };

export class View {
  static attributes = Object.keys(FORM_ATTRIBUTES);
  static title = 'Co-designed serpent — body and behaviour learned together, in parallel workers, after the paper on co-adapting a snake robot’s morphology and behaviour';

  // Nothing here is stepped or has a greedy mode, and the workers set their own pace: no Step,
  // greedy box or speed menu.
  static controls = ['train', 'pause', 'reset'];

  // The coordinator works on its own; the clock only fetches a frame per animation frame.
  static clock = {
    speeds: [['live', 60]],
    defaultSpeed: 60,
    rate: (stepsPerSecond) => `${Math.round(stepsPerSecond).toLocaleString()} simulated steps/s over all workers`,
  };

  constructor(root, lab) {
    this.lab = lab;
    this.info = null;
    this.designs = [];
    this.trails = [];
    const field = (label, name, extra = {}) => el('label', {}, label, el('input', { name, size: '6', ...extra }));
    this.workersInput = el('input', { name: 'workers', type: 'number', min: '1', max: '16', size: '3' });
    // The pool size changes the current run's pace, not its results: no need for Apply.
    this.workersInput.addEventListener('change', () => {
      if (this.workersInput.checkValidity()) this.lab.command('setWorkers', { workers: this.workersInput.value }).catch(() => {});
    });
    this.form = el('form', { class: 'settings', onsubmit: (e) => { e.preventDefault(); lab.reset(); } },
      el('fieldset', {}, el('legend', {}, 'Outer loop: the designs'),
        el('label', {}, 'proposer ', el('select', { name: 'proposer' }, ...PROPOSERS.map(([v, label]) => new Option(label, v)))),
        field('initial random designs', 'initial_designs', { type: 'number', min: '1' }),
        field('then designs', 'designs', { type: 'number', min: '0' }),
        field('designs per round (batch)', 'batch', { type: 'number', min: '1' }),
        field('seed', 'seed', { type: 'number', min: '0' })),
      el('fieldset', {}, el('legend', {}, 'Inner loop: the learner on each design'),
        el('label', {}, 'learner ', el('select', { name: 'learner' }, ...LEARNERS.map(([v, label]) => new Option(label, v)))),
        field('episodes per design', 'episodes', { type: 'number', min: '1' }),
        field('steps per episode', 'episode_steps', { type: 'number', min: '1' })),
      el('fieldset', {}, el('legend', {}, 'This browser'),
        el('label', { title: 'each worker is a module Web Worker with its own wasm instance; a change applies at once, to this run' }, 'job workers ', this.workersInput),
        el('span', { class: 'hint-inline' })),
      el('button', { type: 'submit', class: 'primary' }, 'Apply (starts a new run)'));

    this.progressBar = el('progress', { class: 'cd-progress', max: '1', value: '0' });
    this.progressText = el('span', { class: 'cd-progress-text' }, 'loading…');
    this.liveEl = el('div', { class: 'cd-live' });
    this.galleryEl = el('div', { class: 'cd-gallery' });
    this.noResults = el('p', { class: 'hint' }, 'The charts appear when the first round of designs has finished.');
    this.galleryNote = el('small', {});
    const figA = el('figure', { class: 'cd-fig' });
    const figB = el('figure', { class: 'cd-fig' });
    this.topCanvas = el('canvas', { class: 'cd-top', width: '330', height: '300' });
    this.rhoEl = el('figcaption', { class: 'cd-rho' });
    this.figAStats = el('figcaption', {});
    root.append(
      el('p', { class: 'hint' }, 'Each design ξ is the 8 segment lengths (0–149 mm each, plus a fixed connector). ',
        'SAC (or CrossQ, a setting) learns to reach the goal at (2, 2) m on each design; FEAR proposes the next designs from the population ',
        'critic (particle swarm), alternating with uniformly random ones. ', el('b', {}, 'Train'), ' starts or resumes the run on a pool of workers, ',
        el('b', {}, 'Pause'), ' stops it: finished designs are kept, the ones in flight are trained again on resume.'),
      el('div', { class: 'row' }, this.progressBar, this.progressText),
      el('h3', {}, 'Training now ', el('small', {}, 'one world per worker; top view, to scale; the head is purple')),
      this.liveEl,
      el('h3', {}, 'Finished designs ', this.galleryNote),
      this.galleryEl,
      el('div', { class: 'row' },
        el('button', { type: 'button', onclick: () => this.export('exportCsv', 'codesign-designs.csv', 'text/csv') }, 'Export CSV'),
        el('button', { type: 'button', onclick: () => this.export('exportJson', 'codesign-designs.json', 'application/json') }, 'Export JSON')),
      el('h3', {}, 'Results ', el('small', {}, 'as the paper’s Fig. 2')),
      this.noResults,
      this.figsEl = el('div', { class: 'cd-figs', hidden: '' },
        figA,
        figB,
        el('figure', { class: 'cd-fig' }, el('div', { class: 'cd-fig-title' }, `(c) the best ${TOP} designs, lengths in mm`), this.topCanvas,
          el('figcaption', {}, 'best to the left; segments head (purple, top) to tail (red), variable length in mm; the design number and its best return underneath'))),
      el('details', { class: 'settings-box' }, el('summary', {}, 'Settings'), this.form),
      paperResults(() => this.info?.layout));
    this.figA = figA;
    figA.append(this.figAStats);
    this.spreadChart = new ScatterChart(figB, {
      title: `(b) top ${TOP}: total length vs variation`,
      xLabel: 'total length (mm)',
      yLabel: 'std of lengths (mm)',
      series: [{ label: 'design', color: '#6a3d9a' }, { label: 'least squares', color: '#888', line: true }],
      width: 300,
    });
    figB.append(this.rhoEl);
    drawTopDesigns(this.topCanvas, this.top(), this.info?.layout);
  }
  configFromAttributes(host, { opening = false } = {}) {
    // One saved run per co-design lab of a page, kept in this browser.
    const index = [...document.querySelectorAll('snake-lab[task=codesign]')].indexOf(host);
    this.store = `codesign:${location.pathname}:${index}`;
    const f = this.form.elements;
    for (const [attr, name] of Object.entries(FORM_ATTRIBUTES)) {
      if (host.hasAttribute(attr)) f[name].value = host.getAttribute(attr);
    }
    // Opening the page continues the run saved here, if any; Apply, or a later attribute change,
    // starts a new one.
    return { ...this.config(), restore: opening };
  }

  // The form as { run: CodesignConfig, workers }; an empty field means the run's default (the
  // form is filled with the effective config once the run exists), and a non-number is passed
  // through so Rust names the bad field.
  config() {
    const f = this.form.elements;
    const number = (name) => (f[name].value.trim() === '' ? undefined : Number(f[name].value));
    const run = { proposer: f.proposer.value, learner: f.learner.value };
    for (const name of SCHEDULE) {
      const v = number(name);
      if (v !== undefined) run[name] = v;
    }
    const steps = number('episode_steps');
    if (steps !== undefined) run.env = { episode_steps: steps };
    const workers = this.workersInput.value.trim();
    return { run, workers: workers === '' ? null : Number(workers), store: this.store };
  }

  beforeReset() {
    this.designs = [];
    this.summary = null;
    this.trails = [];
  }

  // The form shows the effective config, so a blank field never hides what runs.
  // Every command's reply carries the info; only a new run (Apply, reload) resets the form and
  // the worlds.
  onInfo(info) {
    const fresh = info.id !== this.info?.id;
    this.info = info;
    if (!fresh) {
      if (info.workers !== this.live?.length) this.buildLive(info.workers);
      return;
    }
    const f = this.form.elements;
    const c = info.config;
    f.proposer.value = c.proposer;
    // A SAC run's config leaves `learner` out (so its fingerprint is the one it always had).
    f.learner.value = c.learner ?? 'sac';
    for (const name of SCHEDULE) f[name].value = String(c[name]);
    f.episode_steps.value = String(c.env.episode_steps);
    this.workersInput.value = String(info.workers);
    this.form.querySelector('.hint-inline').textContent = `this browser reports ${info.hardwareConcurrency} logical cores; `
      + 'a round trains up to "designs per round" at once, so more workers than that wait';
    this.buildLive(info.workers);
    this.restored = info.restored;
    if (info.restoreError) this.lab.error(`The run saved in this browser could not be continued, so a new one starts: ${info.restoreError}`);
  }

  onFrame(frame) {
    this.frame = frame;
    if (frame.designs) {
      this.designs = frame.designs.list;
      this.summary = frame.designs.summary;
      this.figsEl.hidden = this.designs.length === 0;
      this.noResults.hidden = this.designs.length > 0;
      this.drawGallery();
      this.drawFigures();
    }
    frame.slots.forEach((slot, i) => this.drawLive(i, slot));
    this.updateProgress(frame);
    // A restore replays on its own before Train, when the clock asks for no frames.
    if (frame.state === 'idle' && (frame.restoring || frame.trainLeft > 0) && !this.pollTimer) {
      this.pollTimer = setTimeout(() => {
        this.pollTimer = null;
        this.lab.command('poll', {}, { keepError: true }).catch(() => {});
      }, 200);
    }
    if (frame.error) {
      this.lab.error(frame.error);
      this.lab.pause();
    } else if (frame.state === 'done') {
      this.lab.pause();
    }
  }

  onRunning(running) {
    this.lab.command(running ? 'start' : 'stop').catch(() => {});
  }

  async export(command, name, type) {
    download(name, await this.lab.command(command), type);
  }

  updateProgress(frame) {
    const { designs_done: done, designs_total: total, round } = frame.progress;
    const perDesign = this.info?.config.episodes ?? 0;
    const liveEpisodes = frame.slots.reduce((n, s) => n + (s?.progress?.episodes_done ?? 0), 0);
    const doneEpisodes = done * perDesign + liveEpisodes;
    const totalEpisodes = total * perDesign;
    this.progressBar.max = String(Math.max(1, totalEpisodes));
    this.progressBar.value = String(doneEpisodes);
    const { ms, episodes } = frame.session;
    const parts = [`${done} / ${total} designs`];
    if (round > 0) parts.push(`round ${round}`);
    if (frame.state === 'running') {
      const n = frame.slots.filter(Boolean).length;
      parts.push(n === 0 && frame.trainLeft > 0
        ? `${frame.restoring ? 'replaying the saved rounds' : 'training the population networks'} (${frame.trainLeft.toLocaleString()} gradient steps left)`
        : `${n} of ${frame.slots.length} worker${frame.slots.length > 1 ? 's' : ''} busy`);
      if (episodes > 0 && ms > 3000) {
        const left = ((totalEpisodes - doneEpisodes) * ms) / episodes;
        parts.push(`about ${duration(left)} left`);
      } else {
        parts.push('measuring the pace…');
      }
    } else if (frame.state === 'stopped') {
      parts.push('paused — Train resumes; finished designs are kept');
    } else if (frame.state === 'done') {
      parts.push(ms > 0 ? `finished in ${duration(ms)}` : 'finished');
    } else if (frame.trainLeft > 0 || frame.restoring) {
      parts.push(`restoring the run saved in this browser: its population networks retrain (about ${frame.trainLeft.toLocaleString()} gradient steps left); Train carries on from here`);
    } else if (this.restored && done > 0) {
      parts.push(`${done} finished design${done > 1 ? 's' : ''} restored from this browser — Train continues the run, Apply starts afresh`);
    } else {
      parts.push('press Train to start');
    }
    // Stopping saves everything; the count of a write that completes later would be stale here.
    if (frame.savedDesigns) parts.push(frame.state === 'running' ? `${frame.savedDesigns} saved in this browser` : 'saved in this browser');
    if (ms > 0 && done > 0 && frame.state !== 'idle') parts.push(`${((3600e3 * done) / ms).toFixed(0)} designs/h${frame.state === 'done' ? '' : ' so far'}`);
    this.progressText.textContent = parts.join(' · ');
    this.lab.status(`${done}/${total} designs`);
  }

  // One world per job worker: the design it is training, moving as its episodes run.
  buildLive(workers) {
    this.live = Array.from({ length: workers }, (_, i) => {
      const canvas = el('canvas', { class: 'cd-world', width: '360', height: '300', 'data-label': 'a design training on a job worker' });
      const caption = el('figcaption', {});
      const bar = el('progress', { max: '1', value: '0' });
      const lengths = el('div', { class: 'cd-lengths', title: 'the design: variable length of each segment, head to tail, mm (plus the connector)' });
      return { canvas, caption, bar, lengths, figure: el('figure', { class: 'cd-slot' }, canvas, bar, caption, lengths), worker: i + 1 };
    });
    this.liveEl.replaceChildren(...this.live.map((s) => s.figure));
    this.trails = [];
  }

  drawLive(i, slot) {
    const view = this.live?.[i];
    if (!view) return;
    const ctx = view.canvas.getContext('2d');
    const { width: W, height: H } = view.canvas;
    const { px, py, scale } = drawWorld(ctx, W, H, this.info.config.env.goal);
    if (!slot) {
      // Idle (between rounds, paused or finished): the last design this worker had, faded.
      const last = view.last;
      if (last?.pose && last.body) {
        ctx.globalAlpha = 0.35;
        drawBody(ctx, last.pose, last.body, px, py, scale, this.info.layout.segment_pose);
        ctx.globalAlpha = 1;
      }
      view.caption.textContent = `worker ${view.worker}: idle${last ? ` (last: design ${last.id + 1})` : ''}`;
      view.lengths.replaceChildren();
      view.lengthsOf = null;
      view.bar.value = 0;
      this.trails[i] = null;
      return;
    }
    view.last = slot;
    const p = slot.progress;
    const trail = this.trails[i]?.id === slot.id && this.trails[i].episode === p?.episodes_done ? this.trails[i] : { id: slot.id, episode: p?.episodes_done, points: [] };
    this.trails[i] = trail;
    if (slot.pose) {
      trail.points.push([slot.pose[0], slot.pose[1]]);
      if (trail.points.length > 600) trail.points.shift();
      ctx.strokeStyle = 'rgba(106, 61, 154, 0.35)';
      ctx.beginPath();
      trail.points.forEach(([x, y], k) => (k ? ctx.lineTo(px(x), py(y)) : ctx.moveTo(px(x), py(y))));
      ctx.stroke();
      if (slot.body) drawBody(ctx, slot.pose, slot.body, px, py, scale, this.info.layout.segment_pose);
    }
    view.bar.max = String(slot.episodes);
    view.bar.value = String(p?.episodes_done ?? 0);
    view.caption.textContent = `worker ${view.worker}: design ${slot.id + 1} (${slot.kind}) · episode ${Math.min(slot.episodes, (p?.episodes_done ?? 0) + 1)} / ${slot.episodes}`
      + (p?.episodes_done ? ` · last return ${fmt(p.last_return)}` : '')
      + ` · critic’s value ${fmt(slot.estimate, 2)}`;
    view.caption.title = 'critic’s value: the population critic’s estimate for this design’s start (discounted, in the learner’s scaled reward units) — what FEAR maximises when it proposes a design';
    if (view.lengthsOf !== slot.id) {
      view.lengthsOf = slot.id;
      view.lengths.replaceChildren('ξ (mm) ', ...slot.design.map((x, s) => el('span', { style: `border-color: ${SEGMENT_COLORS[s]}` }, (x * 1000).toFixed(0))));
    }
  }

  // The best designs, best first (the run's own ranking).
  top() {
    return (this.summary?.top ?? []).map((i) => this.designs[i]);
  }

  // Full segment lengths, m: the variable part plus the connector every segment has.
  fullLengths(d) {
    const connector = this.info.config.env.connector_length;
    return d.design.map((x) => x + connector);
  }

  // Thumbnails to one common scale (the longest possible body fills the width), each with its
  // episode returns underneath on one common return scale.
  drawGallery() {
    const ranks = new Map(this.top().map((d, r) => [d.index, r + 1]));
    const all = this.designs.flatMap((d) => d.returns);
    const lo = Math.min(...all);
    const hi = Math.max(...all);
    const { segments, max_variable_length: maxLength } = this.info.layout;
    const longest = segments * (maxLength + this.info.config.env.connector_length);
    const W = 150;
    const scale = (W - 10) / longest;
    this.galleryNote.textContent = this.designs.length
      ? `${this.designs.length} so far, to scale (bar: 10 cm); returns per episode underneath; ★ = top ${TOP}`
      : 'none yet';
    const cards = this.designs.map((d) => {
      const canvas = el('canvas', { width: String(W), height: '54' });
      const ctx = canvas.getContext('2d');
      ctx.fillStyle = canvasTheme(ctx.canvas).bg ?? '#fff';
      ctx.fillRect(0, 0, W, 54);
      let x = 5;
      this.fullLengths(d).forEach((len, s) => {
        ctx.fillStyle = SEGMENT_COLORS[s];
        ctx.fillRect(x, 6, Math.max(1, len * scale - 1), 8);
        x += len * scale;
      });
      ctx.fillStyle = canvasTheme(ctx.canvas).ink ?? '#333';
      ctx.fillRect(5, 18, 0.1 * scale, 2);
      if (d.returns.length > 1 && hi > lo) {
        ctx.strokeStyle = KIND_COLOR[d.kind] ?? '#555';
        ctx.lineWidth = 1;
        ctx.beginPath();
        d.returns.forEach((r, k) => {
          const gx = 5 + ((W - 10) * k) / (d.returns.length - 1);
          const gy = 52 - (28 * (r - lo)) / (hi - lo);
          if (k) ctx.lineTo(gx, gy); else ctx.moveTo(gx, gy);
        });
        ctx.stroke();
      }
      const rank = ranks.get(d.index);
      return el('figure', { class: `cd-card${rank && this.designs.length > TOP ? ' top' : ''}`, title: `lengths (mm), head to tail: ${d.lengths_mm.map((v) => v.toFixed(0)).join(', ')}` },
        canvas,
        el('figcaption', {},
          el('div', {}, el('span', { class: 'name' }, `#${d.index + 1} `),
            el('span', { class: 'kind', style: `color: ${KIND_COLOR[d.kind] ?? '#555'}` }, d.kind),
            el('span', { class: 'rank' }, rank ? `★${rank}` : '')),
          el('div', {}, `best ${fmt(d.max_return)} · last ${fmt(d.returns.at(-1))}`)));
    });
    this.galleryEl.replaceChildren(...cards);
  }

  drawFigures() {
    const ds = this.designs;
    // (a) in design order, one series per kind the proposer makes.
    const wanted = new Set([...(PROPOSER_KINDS[this.info?.config.proposer] ?? []), ...ds.map((d) => d.kind)]);
    const kinds = KINDS.filter(([kind]) => wanted.has(kind));
    const key = kinds.map(([k]) => k).join();
    if (this.returnKinds !== key) {
      this.returnKinds = key;
      this.returnChart?.plot.destroy();
      this.returnChart = new ScatterChart(this.figA, {
        title: '(a) return per design',
        xLabel: 'design',
        yLabel: 'max episode return',
        series: kinds.map(([, label, color]) => ({ label, color })),
        width: 350,
      });
      this.figA.append(this.figAStats);
    }
    const x = ds.map((d) => d.index + 1);
    this.returnChart.setData(x, kinds.map(([kind]) => ds.map((d) => (d.kind === kind ? d.max_return : null))));
    const byKind = (kind) => ds.filter((d) => d.kind === kind).map((d) => d.max_return);
    this.figAStats.textContent = kinds.map(([kind, label]) => [label, byKind(kind)])
      .filter(([, v]) => v.length)
      .map(([label, v]) => `${label}: mean ${fmt(mean(v))} (n = ${v.length})`).join(' · ');
    // (b) among the top designs.
    const spreadsMm = this.summary?.top_spreads_mm ?? [];
    const top = this.top()
      .map((d, k) => ({ total: d.total_length * 1000, spread: spreadsMm[k] }))
      .sort((a, b) => a.total - b.total);
    const totals = top.map((t) => t.total);
    const spreads = top.map((t) => t.spread);
    const rho = this.summary?.rho ?? NaN;
    let fit = totals.map(() => null);
    if (Number.isFinite(rho)) {
      const slope = (rho * std(spreads)) / std(totals);
      const icept = mean(spreads) - slope * mean(totals);
      fit = totals.map((t) => icept + slope * t);
    }
    this.spreadChart.setData(totals, [spreads, fit]);
    this.rhoEl.textContent = Number.isFinite(rho)
      ? `Pearson ρ = ${fmt(rho, 3)} over the top ${top.length} (the paper: −0.977)`
      : 'Pearson ρ needs at least 3 designs with different lengths';
    drawTopDesigns(this.topCanvas, this.top(), this.info?.layout);
  }

}
