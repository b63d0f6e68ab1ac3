// Frame intervals while training, per task, with everything on (share and export controls,
// canvases' text alternatives, autosave, CSV bookkeeping): each task's embed page trains at its
// page's speed while the page's animation frames are recorded, and the main thread's work per
// worker reply (the element's onMessage: the view drawing the frame, the text alternatives, the
// events) is timed with performance.now(), with the long tasks (> 50 ms) the browser reports.
// Printed on FRAMES lines with the machine's load average.
//
// Asserted: the median interval is at most 17.5 ms (a 60 Hz page keeps most frames on time even
// on a loaded machine; a page whose main thread falls behind every frame fails), and the main
// thread's median work per reply stays under 8 ms (half a frame). The p95 is reported, not
// asserted: on a shared 2-core machine it measures the neighbours' load too.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadavg } from 'node:os';
import { openPage } from './browser.mjs';
import { EMBEDS } from './pages.mjs';
import { frameStats, recordFrames } from './frames.mjs';


// Times every call of the element's onMessage (a worker reply handled on the main thread).
function timeReplies() {
  window.replyMs = [];
  window.longTasks = 0;
  new PerformanceObserver((list) => { window.longTasks += list.getEntries().length; }).observe({ type: 'longtask' });
  customElements.whenDefined('snake-lab').then(() => {
    const proto = customElements.get('snake-lab').prototype;
    const handle = proto.onMessage;
    proto.onMessage = function timed(data) {
      const start = performance.now();
      try {
        return handle.call(this, data);
      } finally {
        window.replyMs.push(performance.now() - start);
      }
    };
  });
}

const quantile = (values, q) => {
  const t = [...values].sort((a, b) => a - b);
  return t.length ? Number(t[Math.min(t.length - 1, Math.floor(q * t.length))].toFixed(2)) : null;
};

for (const [task, path] of Object.entries(EMBEDS)) {
  test(`${task}: frames while training stay on time, and the main thread's work per reply is small`, { timeout: 180000 }, async () => {
    const { page, problems } = await openPage(path, { initScript: [timeReplies] });
    const sel = `snake-lab[task=${task}]`;
    await page.evaluate((sel) => document.querySelector(sel).start(), sel);
    await page.waitForFunction((sel) => document.querySelector(sel)?.view?.frame, sel, { timeout: 90000 });
    // Training (the embeds autoplay; co-design's schedule starts with its Run button).
    await page.evaluate((sel) => document.querySelector(sel).play(), sel);
    if (task === 'codesign') await page.locator(sel).getByRole('button', { name: /^Run/ }).first().click().catch(() => {});
    await page.waitForTimeout(2000);
    await page.evaluate(() => { window.replyMs = []; window.longTasks = 0; });
    await recordFrames(page);
    await page.waitForTimeout(8000);
    const frames = await frameStats(page);
    const { replyMs, longTasks } = await page.evaluate(() => ({ replyMs: window.replyMs, longTasks: window.longTasks }));
    const work = { replies: replyMs.length, median: quantile(replyMs, 0.5), p95: quantile(replyMs, 0.95), max: quantile(replyMs, 1) };
    console.log(`FRAMES ${task} (${path}, training, load ${loadavg().map((l) => l.toFixed(2)).join(' ')}): intervals median ${frames.median} ms, p95 ${frames.p95} ms, max ${frames.max} ms over ${frames.frames} frames; main thread per reply median ${work.median} ms, p95 ${work.p95} ms, max ${work.max} ms over ${work.replies} replies; ${longTasks} long tasks`);
    assert.ok(frames.frames > 100, `only ${frames.frames} frames in 8 s`);
    assert.ok(frames.median <= 17.5, `median frame interval ${frames.median} ms`);
    assert.ok(work.replies > 10, `only ${work.replies} replies in 8 s: is it training?`);
    assert.ok(work.median < 8, `the main thread spends ${work.median} ms per reply`);
    assert.deepEqual(problems, []);
    await page.close();
  });
}
