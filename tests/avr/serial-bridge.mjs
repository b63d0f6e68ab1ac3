// Shared by the link page test (not a test file itself, never shipped): a local WebSocket
// server whose every connection is a serial port, the simulated robot's pseudo-terminal opened
// with the `serialport` package, bytes relayed both ways unchanged. The page's side reaches it
// through the navigator.serial stand-in (serial-stand-in.mjs).
//
// `perturb: true` flips the sign of every value of the Q-table rows the page uploads (`q`
// lines) on their way to the robot, so the robot's own decisions then differ from the lab's
// greedy policy: a check that compares them must fail.
import { SerialPort } from 'serialport';
import { WebSocketServer } from 'ws';
import { SERIAL_OPTIONS } from '../../www/tasks/robot-link/protocol.js';

// A `q` line with each value's sign bit flipped.
function negatedRow(line) {
  const [q, state, ...values] = line.split(' ');
  return [q, state, ...values.map((hex) => ((parseInt(hex, 16) ^ 0x80000000) >>> 0).toString(16).padStart(8, '0'))].join(' ');
}

/** Serves `path` (a serial device) on ws://127.0.0.1:<port>/; resolves with `{url, close}`. */
export function serialBridge(path, { perturb = false } = {}) {
  const server = new WebSocketServer({ host: '127.0.0.1', port: 0 });
  const serials = new Set();
  server.on('connection', (socket) => {
    const serial = new SerialPort({ path, ...SERIAL_OPTIONS });
    serials.add(serial);
    let pending = '';
    serial.on('data', (bytes) => socket.readyState === socket.OPEN && socket.send(bytes));
    serial.on('error', (e) => socket.close(1011, e.message.slice(0, 100)));
    socket.on('message', (data) => {
      if (!perturb) {
        serial.write(data);
        return;
      }
      pending += data.toString('latin1');
      let end;
      while ((end = pending.indexOf('\n')) >= 0) {
        const line = pending.slice(0, end);
        pending = pending.slice(end + 1);
        serial.write(`${line.startsWith('q ') ? negatedRow(line) : line}\n`);
      }
    });
    socket.on('close', () => {
      serials.delete(serial);
      if (serial.isOpen) serial.close();
    });
  });
  return new Promise((resolve) => server.on('listening', () => resolve({
    url: `ws://127.0.0.1:${server.address().port}/`,
    close: () => new Promise((done) => {
      for (const serial of serials) if (serial.isOpen) serial.close();
      for (const client of server.clients) client.terminate();
      server.close(done);
    }),
  })));
}
