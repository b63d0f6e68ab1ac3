// A co-design job worker (one per pool slot, its own wasm instance): trains one design at a time
// for the coordinator (coordinator.js). It never waits for the coordinator mid-job — stopping
// means terminating it — so it just runs the job in short calls and posts the pose between them.
//
// in:  {type:'init', module}  (the compiled WebAssembly.Module, compiled once for the pool)
//      {type:'job', job}       (a job object from CodesignRun.nextJobs())
// out: {type:'body', id, lengths, width}      once, at the start (full segment lengths, m)
//      {type:'progress', id, progress, pose}  about 30 times a second
//      {type:'result', id, result}             once, when the job is done
//      {type:'error', id, message}
import init, { DesignJob } from '../../wasm.js';

let ready = null;
const POSE_EVERY_MS = 33;
// Steps per advance call, tuned so one call takes about this long: short enough to post the
// pose smoothly, long enough that the calls cost nothing.
const CALL_MS = 8;

self.onmessage = async ({ data: msg }) => {
  if (msg.type === 'init') {
    ready = init({ module_or_path: msg.module });
    return;
  }
  if (msg.type !== 'job') return;
  const id = msg.job?.id;
  let job = null;
  try {
    if (!ready) throw new Error('the job worker got a job before its wasm module');
    await ready;
    job = new DesignJob(msg.job);
    self.postMessage({ type: 'body', id, lengths: Array.from(job.lengths()), width: job.width() });
    let chunk = 4;
    let lastPost = -Infinity;
    for (;;) {
      const t0 = performance.now();
      const progress = job.advance(chunk);
      const now = performance.now();
      const took = Math.max(0.05, now - t0);
      chunk = Math.max(1, Math.min(4096, Math.round((chunk * CALL_MS) / took)));
      if (progress.done) break;
      if (now - lastPost >= POSE_EVERY_MS) {
        lastPost = now;
        const pose = job.pose();
        self.postMessage({ type: 'progress', id, progress, pose }, [pose.buffer]);
      }
    }
    const result = job.result();
    const transfer = Object.values(result).filter((v) => ArrayBuffer.isView(v)).map((v) => v.buffer);
    self.postMessage({ type: 'result', id, result }, transfer);
  } catch (err) {
    self.postMessage({ type: 'error', id, message: err?.message ?? String(err) });
  } finally {
    job?.free();
  }
};
