// The robot link's line protocol (examples/arduino/link/README.md says it for the firmware's
// side): every message the robot and the page exchange over the serial port, one ASCII line
// each, fields split by single spaces, ending in "\n" (a "\r" before it is ignored). This is the
// one place the page knows their shapes: `parseRobotLine` reads the robot's, the `format`
// functions write the page's. The firmware is examples/arduino/link/link.ino.

/** The protocol version the page speaks (the robot's `hello` names its own). */
export const PROTOCOL = 1;
/** The serial settings: 115200 baud, 8 data bits, no parity, 1 stop bit. */
export const SERIAL_OPTIONS = { baudRate: 115200, dataBits: 8, parity: 'none', stopBits: 1 };

/**
 * A reading's fields, by task, in the order the robot sends them.
 * - light-snake: `xMilli` the CdS direction x ∈ [0, 5] in thousandths (−1: the light is out of
 *   view), `tailDeg` the tail angle in degrees;
 * - maze: `left`, `right`, `ahead`, each 1 when that sensor sees an obstacle, else 0.
 */
export const READING_FIELDS = {
  'light-snake': ['xMilli', 'tailDeg'],
  maze: ['left', 'right', 'ahead'],
};

/**
 * Robot → page.
 * @typedef {{type: 'hello', protocol: number, task: string, states: number, actions: number}} HelloMessage
 *   `hello snakelab-link <protocol> <task> <states> <actions>`: at power-up and in answer to `hello`.
 * @typedef {{type: 'reading', seq: number, reading: Object<string, number>}} ReadingMessage
 *   `r <seq> <fields…>`: a sensor reading (READING_FIELDS); while the page decides, the robot waits
 *   up to 1 s for `a <seq> …`.
 * @typedef {{type: 'decision', seq: number, by: 'page'|'robot'|'timeout', state: number, action: number}} DecisionMessage
 *   `d <seq> <by> <state> <action>`: what the robot carried out for reading `seq`: the page's answer,
 *   its own table's choice, or nothing (−1) when no answer came in time; `state` is the robot's own
 *   state of the reading (the exported header's numbering; −1 out of view).
 * @typedef {{type: 'ok', what: string, value: string}} OkMessage
 *   `ok <what> <value>`: `ok mode page`, `ok period 0`, `ok q <state>`.
 * @typedef {{type: 'err', what: string}} ErrMessage
 *   `err <what>`: a page message the robot refused (`mode`, `period`, `q state`, `q value`, `a`, …).
 * @typedef {HelloMessage|ReadingMessage|DecisionMessage|OkMessage|ErrMessage} RobotMessage
 */

/**
 * Page → robot: `hello`; `mode page` | `mode robot` (who decides); `period <ms>` (pause between
 * decisions, 0..60000); `q <state> <hex> <hex> <hex>` (one row of an uploaded Q-table, each value
 * the 8 hex digits of its IEEE single-precision bits, so it arrives exact); `a <seq> <action>`
 * (the answer to reading `seq`; −1 holds still).
 */
export const format = {
  hello: () => 'hello\n',
  mode: (who) => {
    if (who !== 'page' && who !== 'robot') throw new Error(`mode: who decides must be 'page' or 'robot', got ${JSON.stringify(who)}`);
    return `mode ${who}\n`;
  },
  period: (ms) => {
    if (!Number.isInteger(ms) || ms < 0 || ms > 60000) throw new Error(`period: ms must be an integer in [0, 60000], got ${ms}`);
    return `period ${ms}\n`;
  },
  tableRow: (state, values) => `q ${state} ${Array.from(values, floatBits).join(' ')}\n`,
  answer: (seq, action) => `a ${seq} ${action}\n`,
};

// A number as the 8 hex digits of the single-precision float nearest it.
function floatBits(value) {
  const view = new DataView(new ArrayBuffer(4));
  view.setFloat32(0, value);
  return view.getUint32(0).toString(16).padStart(8, '0');
}

const integer = (text) => (/^-?\d+$/.test(text) ? Number(text) : NaN);

/**
 * The robot's line as a message; throws an Error naming the line when it is none of the above
 * (a robot's boot noise, a wrong baud rate), which the page shows and skips.
 * @param {string} line without its "\n"
 * @param {string} task the robot's task (its hello's), which says a reading's fields
 * @returns {RobotMessage}
 */
export function parseRobotLine(line, task) {
  const words = line.trim().split(' ');
  const fail = () => { throw new Error(`not a robot-link message: ${JSON.stringify(line.slice(0, 80))}`); };
  const numbers = (list) => {
    const values = list.map(integer);
    if (values.some(Number.isNaN)) fail();
    return values;
  };
  switch (words[0]) {
    case 'hello': {
      if (words.length !== 6 || words[1] !== 'snakelab-link') fail();
      const [protocol, states, actions] = numbers([words[2], words[4], words[5]]);
      return { type: 'hello', protocol, task: words[3], states, actions };
    }
    case 'r': {
      const fields = READING_FIELDS[task];
      if (!fields || words.length !== 2 + fields.length) fail();
      const [seq, ...values] = numbers(words.slice(1));
      return { type: 'reading', seq, reading: Object.fromEntries(fields.map((f, i) => [f, values[i]])) };
    }
    case 'd': {
      if (words.length !== 5 || !['page', 'robot', 'timeout'].includes(words[2])) fail();
      const [seq, state, action] = numbers([words[1], words[3], words[4]]);
      return { type: 'decision', seq, by: words[2], state, action };
    }
    case 'ok':
      if (words.length < 2) fail();
      return { type: 'ok', what: words[1], value: words.slice(2).join(' ') };
    case 'err':
      return { type: 'err', what: words.slice(1).join(' ') };
    default:
      return fail();
  }
}
