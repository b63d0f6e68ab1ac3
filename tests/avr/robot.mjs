// Shared by the link tests (not a test file itself): the simulated robot, the link firmware
// (examples/arduino/link/, built for the ATmega2560 by scripts/avr.sh) in simavr_link, on a
// pseudo-terminal; and a line reader over a serial stream. The firmware and the host must be
// built: a missing one fails the test, naming the command that builds it.
import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const REPO = fileURLToPath(new URL('../../', import.meta.url));
const HOST = `${REPO}target/avr/simavr_link`;
/** The firmware of each lab's robot, as scripts/avr.sh builds it. */
export const FIRMWARE = {
  'light-snake': `${REPO}target/avr/sketch-link_light_snake/sketch.elf`,
  maze: `${REPO}target/avr/sketch-link_maze/sketch.elf`,
};

/**
 * Starts the simulated robot of `task`; resolves with `{path, stop}` once its terminal is up:
 * `path` the pseudo-terminal to open, `stop()` ends it and resolves with the simulated and the
 * wall seconds it ran.
 */
export function startRobot(task, seed = 1) {
  for (const file of [HOST, FIRMWARE[task]]) {
    if (!existsSync(file)) throw new Error(`${file} is missing: run scripts/avr.sh, which builds the link firmware and its simavr host`);
  }
  const child = spawn(HOST, [FIRMWARE[task], 'atmega2560', String(seed)], { stdio: ['ignore', 'pipe', 'pipe'] });
  let stderr = '';
  child.stderr.on('data', (d) => { stderr += d; });
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  return new Promise((resolve, reject) => {
    let stdout = '';
    child.stdout.on('data', (d) => {
      stdout += d;
      const found = /^pty (\S+)$/m.exec(stdout);
      if (!found) return;
      child.stdout.removeAllListeners('data');
      child.stdout.resume();
      resolve({
        path: found[1],
        stop: async () => {
          child.kill('SIGTERM');
          const { code } = await exited;
          const ran = /simulated ([\d.]+) s in ([\d.]+) s/.exec(stderr);
          if (code !== 0 || !ran) throw new Error(`simavr_link ended with ${code}: ${stderr}`);
          return { simulated: Number(ran[1]), wall: Number(ran[2]) };
        },
      });
    });
    exited.then(({ code }) => reject(new Error(`simavr_link stopped before its terminal was up (${code}): ${stderr}`)));
  });
}

/** Lines as they arrive: `next(accept, ms)` resolves with the first (new) line `accept`s. */
export class Lines {
  constructor() {
    this.pending = '';
    this.queue = [];
    this.waiter = null;
  }

  push(text) {
    this.pending += text;
    let end;
    while ((end = this.pending.indexOf('\n')) >= 0) {
      this.queue.push(this.pending.slice(0, end).replace(/\r$/, ''));
      this.pending = this.pending.slice(end + 1);
    }
    this.waiter?.();
  }

  async next(accept = () => true, ms = 5000) {
    const end = Date.now() + ms;
    for (;;) {
      while (this.queue.length) {
        const line = this.queue.shift();
        if (accept(line)) return line;
      }
      const left = end - Date.now();
      if (left <= 0) throw new Error(`no line as wanted within ${ms} ms`);
      await new Promise((resolve) => {
        const timer = setTimeout(resolve, left);
        this.waiter = () => { clearTimeout(timer); resolve(); };
      });
    }
  }
}
