// The Snake game's race on the page: one board per racer, all on the same seed, with its own
// clock (Pause/Play race, race speed in ticks per second; one tick = one move on every live
// board), Step race, Restart round, the planners' searches drawn on their boards while the race
// is paused, the lines under the controls (the round now; the last round's results, best
// first) and your board when you join (race-player.js). The rounds, moves and results are
// Rust's (the commands `raceStep`, `raceReset`; the frame's `boards`, `standings`, `searches`,
// `raceSeed`, `raceWaits`, `lastRound`): this only paces the requests and draws what comes back.
import { el } from '../ui.js';
import { drawBoard, readBoards } from './board.js';
import { SearchView } from './search.js';
import { RacePlayer } from './race-player.js';

/** The race speed menu: [label, ticks per second]. */
export const RACE_SPEEDS = [['2 ticks/s', 2], ['5 ticks/s', 5], ['10 ticks/s', 10], ['30 ticks/s', 30], ['100 ticks/s', 100], ['1k ticks/s', 1000]];

const fmt = (v, d = 1) => (Number.isFinite(v) ? v.toFixed(d) : '–');

export class Race {
  // `lab`: the element's LabHost (protocol.js); `explaining()`: whether the explanation is on
  // (the searches are drawn only then).
  constructor(lab, { explaining }) {
    this.lab = lab;
    this.explaining = explaining;
    this.running = false;
    this.inFlight = false;
    this.credit = 0;
    this.frame = null;
    this.info = null;
    this.boardViews = [];

    this.button = el('button', { type: 'button', class: 'primary', onclick: () => (this.running ? this.pause() : this.play()) }, 'Pause race');
    this.speed = el('select', { 'aria-label': 'race speed' });
    RACE_SPEEDS.forEach(([label], i) => this.speed.add(new Option(label, String(i))));
    this.speed.value = '2';
    this.infoLine = el('span', { class: 'race-info' });
    this.resultsLine = el('p', { class: 'race-results', hidden: '' });
    this.boardsEl = el('div', { class: 'boards' });
    this.searches = new SearchView({ announce: (text) => lab.announce?.(text) });
    this.player = new RacePlayer(lab, this);
    this.element = el('div', { class: 'race' },
      el('h3', {}, 'Race ', el('small', {}, 'every agent plays the same seed at once; a new round (seed + 1) starts when all have ended')),
      el('div', { class: 'row' }, this.button, el('label', {}, 'race speed ', this.speed),
        el('button', { type: 'button', onclick: () => this.step() }, 'Step race'),
        el('button', { type: 'button', onclick: () => this.restart() }, 'Restart round'), this.infoLine),
      this.player.element, this.resultsLine,
      this.boardsEl, this.searches.legend);
  }

  // The `race-speed` attribute (ticks/s): the menu's first speed at least that fast.
  setSpeed(wanted) {
    const i = RACE_SPEEDS.findIndex(([, v]) => v >= wanted);
    this.speed.value = String(i < 0 ? RACE_SPEEDS.length - 1 : i);
  }

  // The boards again when the racers changed (you joined or left): every command's reply
  // carries the lab's info.
  sync(info) {
    const changed = JSON.stringify(info.racers) !== JSON.stringify(this.info?.racers);
    if (changed) this.build(info);
    else this.info = info;
    this.player.update(info);
  }

  // One board per racer of the lab's `info` (its `racers`, in board order).
  build(info) {
    this.info = info;
    this.player.update(info);
    // As many boards on one row as fit (card chrome 16 px, gap 12 px), 110 to 200 px each.
    const n = info.racers.length;
    const width = this.boardsEl.clientWidth || 1000;
    this.boardPx = Math.max(110, Math.min(200, Math.floor((width - 12 * (n - 1)) / n) - 16));
    this.boardsEl.style.setProperty('--board', `${this.boardPx}px`);
    this.boardViews = info.racers.map((name) => {
      const yours = name === info.player;
      const canvas = el('canvas', { class: 'board', width: '200', height: '200', 'data-label': yours ? 'your board: steer with the arrow keys or W A S D' : `board of ${name}` });
      if (yours) this.player.attach(canvas);
      const title = el('span', { class: 'name' }, name);
      const badge = el('span', { class: 'badge' });
      const length = el('span', { class: 'length' });
      const record = el('div', { class: 'record' });
      // A learner's training so far (its training note from Rust), as the leaderboard names it.
      const trained = el('div', { class: 'record trained' });
      // What its planner searched for the last move, while the search is drawn (search.js).
      const search = el('div', { class: 'record search-text', hidden: '' });
      const card = el('figure', { class: yours ? 'board-card you' : 'board-card' }, canvas,
        el('figcaption', {}, el('div', { class: 'line' }, title, badge), el('div', { class: 'line' }, length), record, trained, search));
      return { canvas, badge, length, record, trained, search, card, yours };
    });
    this.boardsEl.replaceChildren(...this.boardViews.map((b) => b.card));
  }

  // The boards of `frame` (and `info`, the lab's), each with its end, length, record over the
  // finished rounds and its learner's training note.
  draw(frame, info = this.info) {
    this.frame = frame;
    this.info = info;
    const boards = readBoards(frame.boards, info.layout.board);
    const standings = Object.fromEntries((frame.standings ?? []).map((s) => [s.name, s]));
    boards.forEach((board, i) => {
      const view = this.boardViews[i];
      if (!view) return;
      drawBoard(view.canvas, board, this.boardPx);
      // Your board while the race waits for you: your move.
      const end = view.yours && frame.raceWaits ? 'your move' : info.ends[board.end] ?? `end ${board.end}`;
      view.badge.textContent = end;
      view.badge.className = `badge ${board.end === 0 ? 'alive' : board.end === 1 ? 'won' : 'dead'}`;
      view.length.textContent = `length ${board.length} · ${board.steps} steps`;
      const s = standings[info.racers[i]];
      view.record.textContent = s && s.games ? `${s.games} round${s.games > 1 ? 's' : ''} · avg ${fmt(s.length.mean)} · ${s.won} won` : 'no finished round yet';
      const note = frame.learners[info.racers[i]]?.note;
      view.trained.textContent = note ? `trained: ${note}` : '';
      view.trained.hidden = !note;
    });
    // The planners' searches, while the explanation is on and the race paused (Step race).
    this.searches.draw(this.boardViews, boards, frame.searches, info.racers, this.explaining() && !this.running);
    this.infoLine.textContent = `round seed ${frame.raceSeed} · ${boards.filter((b) => b.end === 0).length} of ${boards.length} still playing`
      + (frame.raceWaits ? ' · waiting for your move' : '');
    this.drawResults(frame.lastRound, info);
  }

  // The newest finished round, best first as Rust ranks it: "you: length 14 in 212 steps".
  drawResults(round, info) {
    this.resultsLine.hidden = !round;
    if (!round) return;
    const text = round.results.map((r, i) => `${i + 1}. ${r.name}: length ${r.length} in ${r.steps} steps (${info.ends[r.end] ?? `end ${r.end}`})`).join(' · ');
    const line = `last round (seed ${round.seed}): ${text}`;
    if (this.resultsLine.textContent !== line) this.resultsLine.textContent = line;
  }

  // Your board's canvas, while you race.
  playerCanvas() {
    return this.boardViews.find((v) => v.yours)?.canvas ?? null;
  }

  // The boards again (a new colour scheme, the explanation turned on or off, the race paused).
  redraw() {
    if (this.frame && this.info) this.draw(this.frame, this.info);
  }

  // Says the drawn searches through the live region (after the status line).
  say() {
    this.searches.say();
  }

  // A race board's canvas in words: what its planner searched, while that is drawn.
  describe(canvas) {
    return SearchView.describe(this.boardViews.find((v) => v.canvas === canvas));
  }

  // The race's own clock: ticks per second from its menu, at most a quarter second of backlog.
  play() {
    if (this.running) return;
    this.running = true;
    this.button.textContent = 'Pause race';
    let last = performance.now();
    const tick = (now) => {
      if (!this.running) return;
      const speed = RACE_SPEEDS[Number(this.speed.value)][1];
      this.credit = Math.min(this.credit + (speed * Math.max(0, now - last)) / 1000, Math.max(1, speed / 4));
      last = now;
      // While the race waits for your move, its clock has nothing to tick (Rust would make no
      // tick): no requests until your game has ended.
      if (this.frame?.raceWaits) this.credit = 0;
      else if (!this.inFlight && this.credit >= 1) {
        const ticks = Math.floor(this.credit);
        this.credit -= ticks;
        this.inFlight = true;
        this.lab.command('raceStep', { ticks }, { keepError: true })
          .catch(() => this.pause())
          .finally(() => { this.inFlight = false; });
      }
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  pause() {
    this.running = false;
    this.button.textContent = 'Play race';
    this.redraw();
  }

  // One move of every live board, the race paused: the planners' searches are drawn after it.
  async step() {
    this.pause();
    while (this.inFlight) await new Promise((resolve) => setTimeout(resolve, 10));
    await this.lab.command('raceStep', { ticks: 1 }).catch(() => {});
  }

  async restart() {
    await this.lab.command('raceReset', {}).catch(() => {});
  }
}
