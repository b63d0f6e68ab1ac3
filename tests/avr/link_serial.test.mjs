// The robot link end to end without hardware, from Node: the link firmware (ATmega2560, the real
// Arduino core) runs in simavr on a pseudo-terminal; this test opens it with the `serialport`
// package, speaks the protocol (www/tasks/robot-link/protocol.js) and checks that every
// decision the robot carries out is the lab's greedy policy (Rust's `robotDecide`, through the
// npm package) for the reading it sent: with the lab's table uploaded into its RAM (the robot
// decides) and with the page answering each reading. It prints the decisions per second of each.
//
//   SNAKELAB_LINK_PERTURB=table node --test tests/avr/link_serial.test.mjs
//     uploads the table negated (every row's worst action best): the test must then fail.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { SerialPort } from 'serialport';
import { TaskLab } from '../../pkg/node.js';
import { format, parseRobotLine, SERIAL_OPTIONS } from '../../www/tasks/robot-link/protocol.js';
import { Lines, startRobot } from './robot.mjs';

// Decisions checked per mode: the maze robot takes 0.6 s to turn and 1.2 s to cross a cell
// (link.ino), the light snake decides as fast as the link goes.
const DECISIONS = { 'light-snake': 200, maze: 12 };
const PERTURB = process.env.SNAKELAB_LINK_PERTURB === 'table';

// A lab of `task` trained a little, so its table has preferences.
function trainedLab(task) {
  const lab = new TaskLab(task, { seed: 3 });
  if (task === 'maze') lab.advance(3000, false, false);
  else for (let i = 0; i < 300; i++) lab.advance(500, false, true);
  return lab;
}

async function open(path) {
  const port = new SerialPort({ path, ...SERIAL_OPTIONS, autoOpen: false });
  await new Promise((resolve, reject) => port.open((e) => (e ? reject(e) : resolve())));
  const lines = new Lines();
  port.on('data', (d) => lines.push(d.toString('latin1')));
  const send = (text) => new Promise((resolve, reject) => port.write(text, (e) => (e ? reject(e) : port.drain(resolve))));
  return { port, lines, send, close: () => new Promise((resolve) => port.close(resolve)) };
}

for (const task of ['light-snake', 'maze']) {
  test(`the ${task} robot in simavr decides as the lab's greedy policy, uploaded or answered by the page`, { timeout: 180000 }, async (t) => {
    const robot = await startRobot(task, task === 'maze' ? 11 : 5);
    const link = await open(robot.path);
    const lab = trainedLab(task);
    const { shape: [states, actions] } = lab.info();
    const decide = (reading) => lab.command('robotDecide', { reading });
    const message = (line) => parseRobotLine(line, task);
    try {
      await link.send(format.hello());
      const hello = message(await link.lines.next((l) => l.startsWith('hello')));
      assert.deepEqual(hello, { type: 'hello', protocol: 1, task, states, actions });
      await link.send(format.period(0));
      await link.lines.next((l) => l === 'ok period 0');

      // Bad messages are refused by name, and the link works on.
      for (const [text, err] of [[`q ${states} 00000000 00000000 00000000\n`, 'err q state'], ['q 0 3f80 0 0\n', 'err q value'],
        ['mode nobody\n', 'err mode'], [`a 1 ${actions}\n`, 'err a'], ['jump\n', 'err unknown']]) {
        await link.send(text);
        assert.equal(await link.lines.next((l) => l.startsWith('err')), err, text);
      }

      // Upload: the table into the robot's RAM, then the robot decides.
      const table = lab.frame().qTable.map((v) => (PERTURB ? -v : v));
      for (let s = 0; s < states; s++) {
        await link.send(format.tableRow(s, table.slice(s * actions, (s + 1) * actions)));
        assert.equal(await link.lines.next((l) => l.startsWith('ok q') || l.startsWith('err')), `ok q ${s}`);
      }
      await link.send(format.mode('robot'));
      await link.lines.next((l) => l === 'ok mode robot');
      const robotRate = await run(link, message, DECISIONS[task], async (reading, decision) => {
        assert.equal(decision.by, 'robot');
        const expected = decide(reading);
        assert.deepEqual([decision.state, decision.action], [expected.state, expected.action],
          `reading ${JSON.stringify(reading)}: the robot decided ${decision.action} in state ${decision.state}`);
      });

      // The page decides: each reading answered with Rust's greedy action.
      await link.send(format.mode('page'));
      await link.lines.next((l) => l === 'ok mode page');
      const visited = new Set();
      const pageRate = await run(link, message, DECISIONS[task], async (reading, decision, seq) => {
        assert.equal(decision.by, 'page', `decision ${seq}: no answer in time?`);
        const expected = decide(reading);
        assert.deepEqual([decision.state, decision.action], [expected.state, expected.action]);
        visited.add(decision.state);
      }, (seq, reading) => link.send(format.answer(seq, decide(reading).action)));
      assert.ok(visited.size >= (task === 'maze' ? 4 : 15), `the readings visited only states ${[...visited]}`);
      const ran = await robot.stop();
      const speed = ran.simulated / ran.wall;
      t.diagnostic(`${task}: robot decides ${robotRate.toFixed(1)} decisions/s, page decides (over serialport) ${pageRate.toFixed(1)} decisions/s (wall clock); simavr ran at ${(100 * speed).toFixed(0)} % of real time`);
    } finally {
      await link.close();
      await robot.stop().catch(() => {});
    }
  });
}

// Reads `n` decisions (an `r` line, then its `d` line), `answer`ing each reading first when
// given; `check`s each; returns the decisions per second (wall clock).
async function run(link, message, n, check, answer) {
  let started;
  for (let i = 0; i < n; i++) {
    const r = message(await link.lines.next((l) => l.startsWith('r ')));
    started ??= performance.now();
    if (answer) await answer(r.seq, r.reading);
    const d = message(await link.lines.next((l) => l.startsWith('d ')));
    assert.equal(d.seq, r.seq, 'each decision follows its reading');
    await check(r.reading, d, r.seq);
  }
  return (1000 * (n - 1)) / (performance.now() - started);
}
