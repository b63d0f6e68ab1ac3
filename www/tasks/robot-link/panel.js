// "Connect robot": a lab's live link to its robot over Web Serial (Chromium's navigator.serial),
// for the maze and light-snake views. The robot sends its readings; either the page answers each
// with the lab's greedy action ("Page decides") or the lab's Q-table goes into the robot's RAM
// ("Upload to robot") and the robot decides itself. Either way every decision comes back and is
// shown live beside the lab's own greedy choice for that reading, asked of Rust (the lab's
// `robotDecide` command: the state encoding and the argmax are Rust's), and kept for the CSV.
import { download, el } from '../ui.js';
import { recordsToCsv } from '../csv.js';
import { RobotLink } from './link.js';
import { READING_FIELDS } from './protocol.js';

// The pause between decisions the robot is asked for, ms: 0 = as fast as the link goes.
const PERIODS = { 'light-snake': [['2.5 s (paper)', 2500], ['0.5 s', 500], ['as fast as the link goes', 0]], maze: [['0.2 s after each move', 200], ['none', 0]] };
const SHOWN_ROWS = 8;
// Decisions the rate is measured over.
const RATE_WINDOW = 100;
const SKETCHES = { 'light-snake': 'light_snake', maze: 'maze' };

/** Whether this browser can talk to a robot on a serial port, and if not, why. */
export function serialSupport() {
  if (!('serial' in navigator)) {
    return 'This browser has no Web Serial (navigator.serial), so the page cannot talk to a robot on USB. '
      + 'Desktop Chrome, Edge and Opera (version 89 and later) have it.';
  }
  if (!window.isSecureContext) return 'Web Serial works only on https:// pages and on localhost: this page is neither.';
  return null;
}

/**
 * The panel of a view (`view.lab` its host, `view.info` and `view.frame` what it was sent) on
 * `task`'s lab: decisions by the lab's `robotDecide` command, the table of its newest frame.
 */
export function robotPanel(view, task) {
  return new RobotPanel({
    task,
    // keepError: a decision per reading says nothing about the lab's error line.
    decide: (reading) => view.lab.command('robotDecide', { reading }, { keepError: true }),
    table: () => (view.frame && view.info ? { values: view.frame.qTable, states: view.info.shape[0], actions: view.info.shape[1] } : null),
    actionLabels: () => view.info?.actionLabels ?? [],
  });
}

export class RobotPanel {
  /**
   * @param {object} options
   * @param {'maze'|'light-snake'} options.task
   * @param {(reading: object) => Promise<{state: number, action: number}>} options.decide the lab's greedy decision (Rust)
   * @param {() => ({values: ArrayLike<number>, states: number, actions: number} | null)} options.table the lab's Q-table now
   * @param {() => string[]} options.actionLabels
   */
  constructor({ task, decide, table, actionLabels }) {
    this.task = task;
    this.decide = decide;
    this.table = table;
    this.actionLabels = actionLabels;
    this.link = null;
    this.records = [];
    this.pending = new Map(); // seq → the reading and the lab's decision for it
    this.times = [];
    this.status = el('p', { class: 'robot-status', role: 'status' });
    this.problem = el('p', { class: 'robot-problem', hidden: '' });
    this.connectButton = el('button', { type: 'button', class: 'primary', 'data-act': 'robot-connect', onclick: () => this.toggleConnection() }, 'Connect robot');
    this.pageButton = el('button', { type: 'button', 'data-act': 'robot-page', onclick: () => this.pageDecides() }, 'Page decides');
    this.uploadButton = el('button', { type: 'button', 'data-act': 'robot-upload', onclick: () => this.uploadTable() }, 'Upload to robot');
    this.csvButton = el('button', { type: 'button', 'data-act': 'robot-csv', onclick: () => this.downloadCsv() }, 'Download robot CSV');
    this.period = el('select', { name: 'robot-period', onchange: () => this.link && this.run(this.link.setPeriod(Number(this.period.value))) },
      ...PERIODS[task].map(([label, ms]) => new Option(label, String(ms))));
    const fields = READING_FIELDS[task];
    this.rows = el('tbody');
    const log = el('table', { class: 'robot-log' },
      el('thead', {}, el('tr', {}, ...['#', `reading (${fields.join(', ')})`, 'state', 'robot did', 'by', 'lab\'s greedy'].map((h) => el('th', {}, h)))),
      this.rows);
    // The log scrolls sideways in a box of its own: rows redrawn every decision then never move
    // the panel (on a phone, or in a screenshot).
    this.logBox = el('div', { class: 'robot-log-box' }, log);
    const unsupported = serialSupport();
    const sketch = `examples/arduino/${SKETCHES[task]}/`;
    this.element = el('details', { class: 'robot-link settings-box' },
      el('summary', {}, 'Robot (live link over USB serial)'),
      unsupported
        ? el('p', { class: 'robot-unsupported' }, `${unsupported} Instead, use "Export C header (Arduino)" and flash the header with ${sketch}: the robot then runs the learned table on its own.`)
        : el('div', {},
          el('p', { class: 'hint' }, 'Flash examples/arduino/link/ (with this lab\'s exported header beside it) on the robot, plug it in by USB, then connect. '
            + '"Page decides" answers every reading with this lab\'s greedy action; "Upload to robot" puts the table into the robot\'s RAM and lets it decide.'),
          el('div', { class: 'row' }, this.connectButton, this.pageButton, this.uploadButton),
          el('div', { class: 'row' }, el('label', {}, 'pause between decisions ', this.period), this.csvButton),
          this.status, this.problem, this.logBox));
    this.update();
  }

  // Runs a request of the link, showing its failure.
  run(promise) {
    return promise.catch((e) => this.showProblem(e.message));
  }

  showProblem(text) {
    this.problem.textContent = text;
    this.problem.hidden = false;
  }

  async toggleConnection() {
    if (this.link) {
      await this.link.close();
      return;
    }
    this.problem.hidden = true;
    let port;
    try {
      port = await navigator.serial.requestPort();
    } catch (e) {
      this.showProblem(`No port chosen (${e.message}).`);
      return;
    }
    const link = new RobotLink(port, {
      onMessage: (m) => this.onMessage(m),
      onProblem: (text) => this.showProblem(text),
      onClose: () => { this.link = null; this.who = null; this.update(); },
    });
    this.link = link;
    this.connecting = true;
    this.update();
    try {
      const hello = await link.open();
      if (hello.task !== this.task) throw new Error(`this robot runs the link sketch for the ${hello.task} lab, not this ${this.task} lab`);
      const table = this.table();
      if (table && (hello.states !== table.states || hello.actions !== table.actions)) {
        throw new Error(`the robot's table is ${hello.states}×${hello.actions}, this lab's ${table.states}×${table.actions}`);
      }
      this.hello = hello;
      this.connectedAt = performance.now();
      await link.setPeriod(Number(this.period.value));
      await this.setWho('page');
    } catch (e) {
      this.showProblem(`Could not connect: ${e.message}`);
      await link.close();
    } finally {
      this.connecting = false;
      this.update();
    }
  }

  // `this.who` follows the robot's "ok mode" (onMessage), so the readings right after it are
  // taken as that mode's.
  async setWho(who) {
    await this.link.setMode(who);
    this.update();
  }

  pageDecides() {
    return this.run(this.setWho('page'));
  }

  // The lab's table into the robot's RAM, then the robot decides with it.
  uploadTable() {
    const table = this.table();
    if (!table) return this.showProblem('The lab has no table yet.');
    return this.run((async () => {
      this.uploading = true;
      this.update();
      try {
        await this.link.upload(table.values, table.states, table.actions);
        this.uploaded = table.states;
        await this.setWho('robot');
      } finally {
        this.uploading = false;
        this.update();
      }
    })());
  }

  onMessage(m) {
    if (m.type === 'ok' && m.what === 'mode') {
      this.who = m.value;
      this.times = [];
      this.pending.clear(); // readings of the other mode are not this one's
    }
    // Until the page has said who decides (while connecting), the robot runs on its own.
    if (!this.who) return;
    if (m.type === 'reading') {
      // The lab's decision for this reading: the answer when the page decides, the check of
      // the robot's own when it decides.
      const decision = this.decide(m.reading);
      this.pending.set(m.seq, { reading: m.reading, decision });
      if (this.who === 'page') {
        decision.then((d) => this.link?.answer(m.seq, d.action)).catch((e) => this.showProblem(e.message));
      }
    } else if (m.type === 'decision') {
      const asked = this.pending.get(m.seq);
      this.pending.delete(m.seq);
      if (!asked) return;
      asked.decision.then((lab) => this.record(m, asked.reading, lab), (e) => this.showProblem(e.message));
    } else if (m.type === 'err') {
      this.showProblem(`The robot said: err ${m.what}`);
    }
  }

  record(m, reading, lab) {
    const now = performance.now();
    this.records.push({
      ms: Math.round(now - this.connectedAt), seq: m.seq, by: m.by, ...reading,
      robot_state: m.state, robot_action: m.action, lab_state: lab.state, lab_action: lab.action,
      agrees: m.by !== 'timeout' && m.action === lab.action,
    });
    this.times.push(now);
    if (this.times.length > RATE_WINDOW) this.times.shift();
    if (!this.drawPending) {
      this.drawPending = true;
      requestAnimationFrame(() => { this.drawPending = false; this.update(); });
    }
  }

  /** Decisions per second over the newest ones. */
  rate() {
    const t = this.times;
    return t.length < 2 ? 0 : (1000 * (t.length - 1)) / (t[t.length - 1] - t[0]);
  }

  update() {
    const connected = Boolean(this.link) && !this.connecting;
    this.connectButton.textContent = this.link ? (this.connecting ? 'Connecting…' : 'Disconnect') : 'Connect robot';
    this.connectButton.disabled = Boolean(this.connecting);
    this.pageButton.disabled = !connected || this.uploading || this.who === 'page';
    this.uploadButton.disabled = !connected || this.uploading;
    this.csvButton.disabled = this.records.length === 0;
    const agree = this.records.filter((r) => r.agrees).length;
    const who = this.who === 'robot' ? `robot decides (its uploaded ${this.uploaded}-state table)` : 'page decides (the lab\'s greedy action)';
    this.status.textContent = this.link
      ? (connected ? `connected to a ${this.hello.task} robot (protocol ${this.hello.protocol}) · ${who} · ${this.records.length} decisions, ${agree} as the lab's greedy policy · ${this.rate().toFixed(1)} decisions/s` : 'connecting…')
      : (this.records.length ? `disconnected · ${this.records.length} decisions logged` : 'not connected');
    const label = (a) => (a < 0 ? 'none (hold)' : `${a}: ${this.actionLabels()[a] ?? ''}`);
    this.rows.replaceChildren(...this.records.slice(-SHOWN_ROWS).reverse().map((r) => el('tr', { class: r.agrees ? '' : 'differs' },
      el('td', {}, String(r.seq)),
      el('td', {}, READING_FIELDS[this.task].map((f) => r[f]).join(', ')),
      el('td', {}, String(r.robot_state)),
      el('td', {}, label(r.robot_action)),
      el('td', {}, r.by),
      el('td', {}, `${label(r.lab_action)} ${r.agrees ? '✓' : '✗'}`))));
  }

  downloadCsv() {
    download(`${this.task}-robot.csv`, recordsToCsv(this.records), 'text/csv');
  }
}
