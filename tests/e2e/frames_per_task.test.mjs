// While training with everything on (share and export controls, canvases' text alternatives,
// autosave, CSV bookkeeping), per task: the element keeps at most one advance request in flight
// (the clock asks again only once the worker has answered, so a slow worker slows the steps,
// never the page), and every reply with a frame is handed to the view exactly once, with no
// error on the page. None of it depends on how loaded the machine is: the frame intervals and
// the main thread's time per reply, which do, are reported by bench/frames.mjs instead.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, waitUntil } from './browser.mjs';
import { EMBEDS } from './pages.mjs';

// Wraps the element's `send` (advance requests in flight) and `onMessage` (how many times each
// reply reaches the view's onFrame).
function watchReplies() {
  window.watch = { inFlight: 0, maxInFlight: 0, answered: 0, withFrame: 0, notDrawnOnce: 0 };
  customElements.whenDefined('snake-lab').then(() => {
    const proto = customElements.get('snake-lab').prototype;
    const send = proto.send;
    proto.send = function watched(message) {
      const w = window.watch;
      if (message.type !== 'advance') return send.call(this, message);
      w.inFlight++;
      w.maxInFlight = Math.max(w.maxInFlight, w.inFlight);
      return send.call(this, message).finally(() => { w.inFlight--; w.answered++; });
    };
    const handle = proto.onMessage;
    proto.onMessage = function counted(data) {
      const view = this.view;
      const onFrame = view.onFrame;
      let drawn = 0;
      view.onFrame = function once(frame) { drawn++; return onFrame.call(this, frame); };
      try {
        return handle.call(this, data);
      } finally {
        delete view.onFrame;
        if (data.frame) window.watch.withFrame++;
        if (data.frame && drawn !== 1) window.watch.notDrawnOnce++;
      }
    };
  });
}

const ANSWERED = 30;

for (const [task, path] of Object.entries(EMBEDS)) {
  test(`${task}: while training, one advance request in flight and every reply drawn once`, { timeout: 180000 }, async () => {
    const { page, problems } = await openPage(path, { initScript: [watchReplies] });
    const sel = `snake-lab[task=${task}]`;
    await page.evaluate((sel) => document.querySelector(sel).start(), sel);
    await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, sel, { timeout: 90000 });
    // Training (the embeds autoplay; play() also starts co-design's schedule).
    await page.evaluate((sel) => document.querySelector(sel).play(), sel);
    const watch = await waitUntil(`${ANSWERED} advance requests answered`, async () => {
      const w = await page.evaluate(() => window.watch);
      return w.answered >= ANSWERED ? w : null;
    }, { timeout: 120000, interval: 100 });
    const steps = await page.evaluate((sel) => document.querySelector(sel).stepsDone, sel);
    console.log(`REPLIES ${task}: ${JSON.stringify(watch)}, ${steps} steps`);
    assert.equal(watch.maxInFlight, 1, 'advance requests in flight at once');
    assert.ok(watch.withFrame >= ANSWERED, `${watch.withFrame} replies with a frame`);
    assert.equal(watch.notDrawnOnce, 0, 'replies whose frame the view did not draw exactly once');
    assert.ok(steps > 0, 'no steps after the answered requests');
    assert.deepEqual(problems, []);
    await page.close();
  });
}
