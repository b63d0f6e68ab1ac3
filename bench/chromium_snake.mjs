// The learned Snake agent as a user gets it, in Debian's headless Chromium through the page
// itself (issue 17: greedy mean length ≥ 30 on 8×8 over the leaderboard's 1000 games, trained in
// ≤ 5 minutes in the browser): on a Snake-game lab on an 8×8 board (the page's default racers),
// the Settings tick DQN and choose what it observes (safe-moves: each move's outlook), Apply;
// the speed menu's "as fast as it goes" and Train train it while the race plays at the page's
// default speed, and the wall clock from Train until DQN has trained N steps is measured (then
// Pause); the page's leaderboard (1000 games on 8×8, seeds 0…999) runs and DQN's row (mean
// length, min–max, its budget note) is read from the table.
//
// Training in the page is paced by it: each advance request trains for at most 20 ms in the
// worker, and the next is sent once the page has drawn that frame (boards, curves, Q-values), so
// the worker idles meanwhile; the race's ticks run in the same worker between them. The run
// prints the share of the wall clock the worker spent training (the sum of the frames'
// `elapsedMs` over it) and the frame intervals, to tell that cost apart.
//
// Prints JSON lines for bench/report.mjs (target "wasm-chromium") and a human line with DQN's
// row.
//   node bench/chromium_snake.mjs [--steps N (100000)] [--seed S (the lab's default)] [--features F (safe-moves)]
//   (after scripts/build-pkg.sh and scripts/setup.sh browser)
import { existsSync } from 'node:fs';
import { CHROMIUM_PATH, launchChromium } from '../scripts/chromium.mjs';
import { startServer } from '../scripts/serve.mjs';

if (!existsSync(CHROMIUM_PATH)) {
  console.error(`skipped: no Chromium at ${CHROMIUM_PATH}`);
  process.exit(0);
}

const arg = (name, fallback) => {
  const at = process.argv.indexOf(`--${name}`);
  return at > 0 ? process.argv[at + 1] : fallback;
};
const STEPS = Number(arg('steps', 100000));
const SEED = arg('seed', null);
const FEATURES = arg('features', 'safe-moves');
const GAMES = 1000;
const SIDE = 8;

const LAB = 'snake-lab[task=snake-game]';
const PAGE = '/www/bench-snake-game.html';
const HTML = `<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>snake bench</title></head>
<body><script type="module" src="./snake-lab.js"></script>
<snake-lab task="snake-game" board-size="${SIDE}"${SEED === null ? '' : ` seed="${Number(SEED)}"`}></snake-lab></body></html>`;

const server = await startServer(0);
const base = `http://127.0.0.1:${server.address().port}`;
const browser = await launchChromium();
const line = (bench, value, extra = {}) => console.log(JSON.stringify({ bench, target: 'wasm-chromium', value, ...extra }));

try {
  const page = await browser.newPage({ viewport: { width: 1150, height: 1000 } });
  const failures = [];
  page.on('pageerror', (e) => failures.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') failures.push(m.text()); });
  await page.route(`**${PAGE}`, (route) => route.fulfill({ contentType: 'text/html', body: HTML }));
  await page.goto(`${base}${PAGE}`);
  const lab = page.locator(LAB);
  await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, LAB);

  // The Settings, as a user sets them.
  await lab.locator('summary').click();
  await lab.locator('input[name=agent-dqn]').check();
  await lab.locator('select[name=dqn_features]').selectOption(FEATURES);
  await lab.getByRole('button', { name: 'Apply (restarts everything)' }).click();
  await page.waitForFunction((sel) => document.querySelector(sel).view.info?.racers.includes('dqn'), LAB);
  const setup = await page.evaluate((sel) => {
    const { info } = document.querySelector(sel).view;
    return { racers: info.racers, seed: info.config.seed, features: info.config.dqn_features, dqn: info.config.dqn };
  }, LAB);
  if (setup.features !== FEATURES) throw new Error(`the lab observes ${setup.features}, not ${FEATURES}`);
  console.error(JSON.stringify({ setup }));

  // Train until DQN has trained STEPS steps, by its own count (its budget note in the frames; the
  // element's step counter runs a little ahead of it, as a learner stops at its episode's end
  // when the lab is saved); the frames' worker time is summed alongside.
  await page.evaluate((sel) => {
    const el = document.querySelector(sel);
    const onFrame = el.view.onFrame.bind(el.view);
    window.benchWorkerMs = 0;
    window.benchFrames = 0;
    el.view.onFrame = (frame) => {
      window.benchWorkerMs += frame.elapsedMs ?? 0;
      if (frame.elapsedMs !== undefined) window.benchFrames += 1;
      onFrame(frame);
    };
  }, LAB);
  await lab.locator('select[data-act=speed]').selectOption({ label: 'as fast as it goes' });
  await page.evaluate(() => { window.benchT0 = performance.now(); });
  await lab.getByRole('button', { name: 'Train', exact: true }).click();
  const trained = await page.evaluate(([sel, steps]) => new Promise((resolve) => {
    const el = document.querySelector(sel);
    const trainedSteps = () => Number(el.view.frame?.learners.dqn?.note.match(/(\d+) steps/)?.[1] ?? 0);
    const poll = () => {
      if (trainedSteps() < steps) {
        setTimeout(poll, 10);
        return;
      }
      const seconds = (performance.now() - window.benchT0) / 1000;
      el.pause();
      resolve({ seconds, workerMs: window.benchWorkerMs, frames: window.benchFrames, stepsDone: el.stepsDone, frameStats: el.frameStats() });
    };
    poll();
  }), [LAB, STEPS]);
  await page.waitForFunction((sel) => !document.querySelector(sel).inFlight, LAB);
  const note = await page.evaluate((sel) => document.querySelector(sel).view.frame.learners.dqn.note, LAB);
  const dqnSteps = Number(note.match(/(\d+) steps/)?.[1]);
  const episodes = Number(note.match(/(\d+) training episodes/)?.[1]);

  // The page's leaderboard: 1000 games per agent on 8×8, seeds 0…999.
  await lab.locator('input[name=games]').fill(String(GAMES));
  await lab.locator('input[name=lb_side]').fill(String(SIDE));
  const lbT0 = Date.now();
  await lab.getByRole('button', { name: 'Run leaderboard' }).click();
  await page.waitForFunction(([sel, games]) => {
    const root = document.querySelector(sel).shadowRoot;
    return new RegExp(`^(done: ${games} games|failed)`).test(root.querySelector('.lb-status').textContent);
  }, [LAB, GAMES], { timeout: 30 * 60 * 1000, polling: 500 });
  const lbSeconds = (Date.now() - lbT0) / 1000;
  const board = await page.evaluate((sel) => {
    const root = document.querySelector(sel).shadowRoot;
    const error = root.querySelector('.error');
    return {
      status: root.querySelector('.lb-status').textContent,
      rows: [...root.querySelectorAll('table.leaderboard tbody tr')].map((tr) => [...tr.cells].map((td) => td.textContent)),
      error: error.hidden ? null : error.textContent,
    };
  }, LAB);
  if (board.error || failures.length) throw new Error(board.error ?? failures.join('; '));
  const row = board.rows.find((r) => r[1] === 'dqn');
  if (!row) throw new Error(`no dqn row in the leaderboard: ${board.status}`);
  const [mean, std] = row[2].split(' ± ').map(Number);
  const [min, max] = row[3].split('–').map(Number);
  await page.close();

  const busy = trained.workerMs / 1000 / trained.seconds;
  line(`snake dqn (${FEATURES}) page s to ${STEPS} training steps (8x8, lower is better)`, Number(trained.seconds.toFixed(1)), {
    steps: dqnSteps, episodes, racers: setup.racers, page_clock_steps: trained.stepsDone,
  });
  line(`snake dqn (${FEATURES}) page training steps/s (8x8)`, Math.round(dqnSteps / trained.seconds));
  // The rest of the wall clock: the page drawing each frame, the messages, the race's ticks.
  line('snake page worker share of the wall clock spent training (8x8, dqn racing)', Number(busy.toFixed(3)), {
    frames: trained.frames, frame_interval_ms: trained.frameStats,
  });
  line(`snake dqn (${FEATURES}) leaderboard mean length (8x8, ${GAMES} games, seeds 0-${GAMES - 1})`, mean, {
    std, min, max, note: row.at(-1), leaderboard_seconds: Number(lbSeconds.toFixed(1)),
  });
  console.log(`DQN observing ${FEATURES} on 8x8 (lab seed ${setup.seed}), trained in the page to ${dqnSteps.toLocaleString('en')} steps in `
    + `${trained.seconds.toFixed(1)} s (the worker training ${(busy * 100).toFixed(0)}% of it): leaderboard row "${row.join(' | ')}" `
    + `(${board.status})`);
  for (const r of board.rows) console.error(r.join(' | '));
} finally {
  await browser.close();
  server.close();
}
