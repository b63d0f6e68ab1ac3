// The element survives its worker: a worker that dies (a real wasm trap in it, through the
// worker's test-only `trap` request: caught in a request, a fatal reply; or uncaught, the
// worker's error event) shows what happened and a Restart that brings the lab back with its
// settings on a fresh worker; and
// Pause stops a lab running as fast as it goes after the reply already in flight (counted, not
// timed); Train pressed before a new worker has its lab waits for it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, waitUntil } from './browser.mjs';

const LAB = 'snake-lab[task=maze]';

// The error line's text, or null while it is hidden.
const errorLine = (page) => page.evaluate((sel) => {
  const line = document.querySelector(sel).shadowRoot.querySelector('.error');
  return line.hidden ? null : line.textContent;
}, LAB);

const stepsDone = (page) => page.evaluate((sel) => document.querySelector(sel).stepsDone, LAB);

async function openLab() {
  const opened = await openPage('/');
  await opened.page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, LAB);
  await opened.page.locator(LAB).locator('select[data-act=speed]').selectOption({ label: 'as fast as it goes' });
  return opened;
}

// Trains until the step counter has moved, and returns it; a timeout shows the element's state.
async function trains(page) {
  const before = await stepsDone(page);
  await page.locator(LAB).getByRole('button', { name: 'Train', exact: true }).click();
  try {
    return await waitUntil('the lab trains', async () => ((await stepsDone(page)) > before + 1000 ? stepsDone(page) : null));
  } catch (err) {
    const state = await page.evaluate((sel) => {
      const lab = document.querySelector(sel);
      return { steps: lab.stepsDone, running: lab.running, inFlight: lab.inFlight, worker: !!lab.worker, pending: lab.pending.size };
    }, LAB);
    throw new Error(`${err.message}; the element: ${JSON.stringify(state)}`);
  }
}

// Sends the worker's test-only `trap` request (a real wasm `unreachable` in its instance) and
// returns what the request was rejected with; the worker it went to is gone afterwards.
async function trapsFor(page, { uncaught = false }) {
  const { message, stopped } = await page.evaluate(async ([sel, uncaught]) => {
    const lab = document.querySelector(sel);
    const worker = lab.worker;
    const message = await lab.request({ type: 'trap', uncaught }).then(() => 'answered', (e) => e.message);
    return { message, stopped: lab.worker !== worker };
  }, [LAB, uncaught]);
  assert.ok(stopped, `the worker that trapped is still the element's (${message})`);
  return message;
}

// Presses Restart and waits for the new worker's lab (its info reaches the view), which trains.
async function restarts(page) {
  assert.ok(await page.evaluate((sel) => !document.querySelector(sel).hasAttribute('running'), LAB), 'still running');
  await page.evaluate((sel) => { document.querySelector(sel).view.info = null; }, LAB);
  await page.locator(LAB).getByRole('button', { name: 'Restart', exact: true }).click();
  await page.waitForFunction((sel) => document.querySelector(sel).view.info, LAB);
  assert.equal(await errorLine(page), null);
  await trains(page);
  assert.equal(await errorLine(page), null);
}

test('a worker that dies shows why and Restart brings the lab back', async () => {
  const { page, problems } = await openLab();
  // The settings survive the restart: a seed other than the default, set through the form.
  await page.locator(LAB).getByText('Settings', { exact: true }).click();
  await page.locator(LAB).locator('input[name=seed]').fill('7');
  await page.evaluate((sel) => document.querySelector(sel).reset(), LAB);
  const seed = () => page.evaluate((sel) => document.querySelector(sel).view.info.config.seed, LAB);
  assert.equal(await seed(), 7);
  await trains(page);

  // A trap outside any request (from a timer in the worker) reaches the page as the worker's
  // error event.
  await trapsFor(page, { uncaught: true });
  assert.equal(await errorLine(page), "The lab's worker stopped: Uncaught RuntimeError: unreachable. Restart");
  await restarts(page);
  assert.equal(await seed(), 7);

  // A trap within a request comes back as a fatal error reply.
  assert.equal(await trapsFor(page, {}), 'wasm RuntimeError: unreachable');
  assert.equal(await errorLine(page), "The lab's worker stopped: wasm RuntimeError: unreachable. Restart");
  await restarts(page);

  // Train pressed in the same task as Restart, before the new worker has its lab, trains it.
  await page.evaluate((sel) => { document.querySelector(sel).pause(); }, LAB);
  await trapsFor(page, {});
  const before = await stepsDone(page);
  await page.evaluate((sel) => {
    const root = document.querySelector(sel).shadowRoot;
    root.querySelector('[data-act=restart]').click();
    root.querySelector('[data-act=train]').click();
  }, LAB);
  await waitUntil('Train right after Restart trains', async () => ((await stepsDone(page)) > before ? true : null));
  assert.equal(await errorLine(page), null);
  assert.deepEqual(problems, []);
});

test('Pause at the fastest speed applies only the reply in flight, then the step counter stays put', async () => {
  const { page, problems } = await openLab();
  await trains(page);
  // At the fastest speed the element keeps one advance request in flight (`inFlight`) and sends
  // the next as its reply lands. Pause sends no new request: the steps after it are exactly those
  // of the reply already in flight, and the counter then stays put for 30 animation frames. What
  // it checks is counted, not timed (how long the reply takes depends on the shared machine).
  const seen = await page.evaluate(async (sel) => {
    const lab = document.querySelector(sel);
    const inFlight = new Set();
    let sentAfter = 0;
    let paused = false;
    const request = lab.request.bind(lab);
    lab.request = (message) => {
      if (message.type !== 'advance') return request(message);
      sentAfter += paused ? 1 : 0;
      const reply = request(message);
      const entry = reply.then(({ frame }) => frame.stepsDone);
      inFlight.add(entry);
      entry.finally(() => inFlight.delete(entry));
      return reply;
    };
    // The wrapper sees requests from the next one on: wait for one it sent to be in flight.
    while (inFlight.size === 0) await new Promise(requestAnimationFrame);
    lab.shadowRoot.querySelector('[data-act=pause]').click();
    paused = true;
    const atPause = lab.stepsDone;
    const pending = [...inFlight];
    const owed = (await Promise.all(pending)).reduce((sum, n) => sum + n, 0);
    const afterReplies = lab.stepsDone;
    const counts = [];
    for (let i = 0; i < 30; i++) {
      await new Promise(requestAnimationFrame);
      counts.push(lab.stepsDone);
    }
    return { inFlightAtPause: pending.length, owed, atPause, afterReplies, counts, sentAfter, stillInFlight: lab.inFlight };
  }, LAB);
  console.log(`Pause with ${seen.inFlightAtPause} request in flight owing ${seen.owed} steps: ${seen.atPause} -> ${seen.afterReplies}, then ${seen.counts.at(-1)} after 30 frames`);
  assert.equal(seen.inFlightAtPause, 1, 'the fastest speed keeps exactly one advance request in flight');
  assert.equal(seen.sentAfter, 0, 'an advance request was sent after Pause');
  assert.equal(seen.afterReplies - seen.atPause, seen.owed, 'the steps after Pause are not those of the reply in flight');
  assert.ok(seen.owed > 0, 'the reply in flight ran no steps: the check above could not tell');
  assert.deepEqual(seen.counts, Array(30).fill(seen.afterReplies), 'the step counter moved after the reply in flight');
  assert.equal(seen.stillInFlight, false);
  assert.deepEqual(problems, []);
});
