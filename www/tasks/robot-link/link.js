// One robot on a serial port (Web Serial's SerialPort, or anything with its open/readable/
// writable/close): opens it at the protocol's settings, splits what arrives into lines and reads
// each as a message (protocol.js), writes the page's messages, waits for the robot's
// acknowledgements. It decides nothing: the panel (panel.js) asks the lab's Rust for that.
import { format, parseRobotLine, PROTOCOL, SERIAL_OPTIONS } from './protocol.js';

// How long the robot has to say hello after the port opens: an Arduino resets when its USB
// serial port opens, and its bootloader waits about 1.5 s before the sketch starts.
const HELLO_MS = 6000;
// How long the robot has to acknowledge one message (a table row, a mode, a period).
const ACK_MS = 3000;

export class RobotLink {
  /**
   * @param {SerialPort} port
   * @param {{onMessage: (m: import('./protocol.js').RobotMessage) => void, onProblem: (text: string) => void, onClose: () => void}} handlers
   */
  constructor(port, { onMessage, onProblem, onClose }) {
    this.port = port;
    this.handlers = { onMessage, onProblem, onClose };
    this.task = null;
    this.waiters = new Set();
    this.closed = false;
  }

  /** Opens the port and waits for the robot's hello; returns it. */
  async open() {
    await this.port.open(SERIAL_OPTIONS);
    this.writer = this.port.writable.getWriter();
    this.reading = this.readLoop();
    const hello = this.waitFor((m) => m.type === 'hello', HELLO_MS, 'the robot\'s hello (is the link sketch flashed, at 115200 baud?)');
    // Ask too, in case the robot started before the port opened (no reset on this board).
    await this.send(format.hello());
    const message = await hello;
    if (message.protocol !== PROTOCOL) throw new Error(`the robot speaks robot-link protocol ${message.protocol}, this page ${PROTOCOL}`);
    this.task = message.task;
    return message;
  }

  async send(text) {
    if (this.closed) throw new Error('the robot is not connected');
    await this.writer.write(new TextEncoder().encode(text));
  }

  // Sends `text` and waits for the robot's `ok <what>` (or fails on its `err`).
  async request(text, what) {
    const answer = this.waitFor((m) => (m.type === 'ok' && `${m.what} ${m.value}`.startsWith(what)) || m.type === 'err', ACK_MS, `the robot's "ok ${what}"`);
    await this.send(text);
    const message = await answer;
    if (message.type === 'err') throw new Error(`the robot refused "${text.trim().slice(0, 40)}": err ${message.what}`);
    return message;
  }

  /** Who decides: 'page' (each reading is answered) or 'robot' (its own table). */
  setMode(who) {
    return this.request(format.mode(who), `mode ${who}`);
  }

  /** The pause between decisions, ms. */
  setPeriod(ms) {
    return this.request(format.period(ms), `period ${ms}`);
  }

  /** Sends a Q-table (row-major `values`, `states` × `actions`) into the robot's RAM, row by row. */
  async upload(values, states, actions) {
    for (let s = 0; s < states; s++) {
      await this.request(format.tableRow(s, values.slice(s * actions, (s + 1) * actions)), `q ${s}`);
    }
  }

  answer(seq, action) {
    return this.send(format.answer(seq, action));
  }

  // Resolves with the first message `accept`s, or fails after `ms` naming `what`.
  waitFor(accept, ms, what) {
    return new Promise((resolve, reject) => {
      const waiter = { accept, resolve, reject };
      waiter.timer = setTimeout(() => {
        this.waiters.delete(waiter);
        reject(new Error(`no ${what} within ${ms / 1000} s`));
      }, ms);
      this.waiters.add(waiter);
    });
  }

  async readLoop() {
    const decoder = new TextDecoder();
    let pending = '';
    this.reader = this.port.readable.getReader();
    try {
      for (;;) {
        const { value, done } = await this.reader.read();
        if (done) break;
        pending += decoder.decode(value, { stream: true });
        let end;
        while ((end = pending.indexOf('\n')) >= 0) {
          this.onLine(pending.slice(0, end).replace(/\r$/, ''));
          pending = pending.slice(end + 1);
        }
      }
    } catch (e) {
      if (!this.closed) this.handlers.onProblem(`the serial port failed: ${e.message}`);
    } finally {
      this.reader.releaseLock();
    }
    if (!this.closed) this.close();
  }

  onLine(line) {
    if (!line.trim()) return;
    let message;
    try {
      message = parseRobotLine(line, this.task);
    } catch (e) {
      this.handlers.onProblem(e.message);
      return;
    }
    for (const waiter of this.waiters) {
      if (waiter.accept(message)) {
        clearTimeout(waiter.timer);
        this.waiters.delete(waiter);
        waiter.resolve(message);
      }
    }
    this.handlers.onMessage(message);
  }

  async close() {
    if (this.closed) return;
    this.closed = true;
    for (const waiter of this.waiters) {
      clearTimeout(waiter.timer);
      waiter.reject(new Error('the robot was disconnected'));
    }
    this.waiters.clear();
    await this.reader?.cancel().catch(() => {});
    await this.reading?.catch(() => {});
    this.writer?.releaseLock();
    await this.port.close().catch(() => {});
    this.handlers.onClose();
  }
}
