// Bad input through the npm package (issue 12): every case in bad_input_cases.mjs must throw an
// Error whose message names the argument (and, where a case says, has its `kind` and `field`),
// and the same instance must still work afterwards.
// Each group runs in a worker thread, so a case that hangs (a wrapped count) or traps (the wasm
// instance dies) fails on its own: the worker is terminated or replaced and the group goes on
// with its next case. BAD_INPUT_TIMEOUT_MS (default 20000) is how long a case may take.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Worker, isMainThread, parentPort, workerData } from 'node:worker_threads';
import { groups } from './bad_input_cases.mjs';

const TIMEOUT_MS = Number(process.env.BAD_INPUT_TIMEOUT_MS ?? 20_000);

// What one case did: 'ok', or the way it failed ('mistyped': the Error's `kind` and `field` are
// not the case's `expect`).
function outcome(error, { arg, expect }) {
  if (error === undefined) return { outcome: 'silent', message: 'the call returned without an error' };
  if (error instanceof WebAssembly.RuntimeError) return { outcome: 'trap', message: String(error) };
  const message = error instanceof Error ? error.message : `threw a non-Error: ${String(error)}`;
  if (!(error instanceof Error) || !message.includes(arg)) return { outcome: 'unnamed', message };
  if (expect && (error.kind !== expect.kind || error.field !== expect.field)) {
    return { outcome: 'mistyped', message: `kind ${error.kind}, field ${error.field}, not ${expect.kind}, ${expect.field}: ${message}` };
  }
  return { outcome: 'ok', message };
}

// Worker side: runs the group's cases from index `from`, posting each result; stops after a trap
// or a broken instance (the main thread starts a fresh worker for the next case).
async function runWorker() {
  const pkg = await import('../../pkg/node.js');
  const group = groups[workerData.group];
  const target = group.make(pkg);
  parentPort.postMessage({ ready: true });
  for (let i = workerData.from; i < group.cases.length; i++) {
    const c = group.cases[i];
    parentPort.postMessage({ start: i });
    let error;
    try {
      c.call(target, pkg);
    } catch (e) {
      error = e;
    }
    const result = outcome(error, c);
    if (result.outcome !== 'trap') {
      try {
        group.sane(target);
      } catch (e) {
        result.outcome = result.outcome === 'ok' ? 'broken' : result.outcome;
        result.message += ` (then the instance failed: ${e instanceof Error ? e.message : e})`;
        result.broken = true;
      }
    }
    parentPort.postMessage({ done: i, result });
    if (result.outcome === 'trap' || result.broken) return;
  }
}

// Main side: runs a group's cases in workers, one after another; returns a result per case.
async function runGroup(name) {
  const count = groups[name].cases.length;
  const results = new Array(count);
  let from = 0;
  while (from < count) {
    from = await new Promise((resolve, reject) => {
      const worker = new Worker(new URL(import.meta.url), { workerData: { group: name, from } });
      let current = from;
      let ready = false;
      let timer;
      const arm = () => {
        clearTimeout(timer);
        timer = setTimeout(() => {
          results[current] = { outcome: 'hang', message: `hung: no answer within ${TIMEOUT_MS} ms` };
          worker.terminate();
          resolve(current + 1);
        }, TIMEOUT_MS);
      };
      arm();
      worker.on('message', (msg) => {
        arm();
        if (msg.ready) ready = true;
        if (msg.start !== undefined) current = msg.start;
        if (msg.done !== undefined) {
          results[msg.done] = msg.result;
          current = msg.done + 1;
        }
      });
      worker.on('error', (e) => {
        clearTimeout(timer);
        if (!ready) {
          reject(e);
          return;
        }
        results[current] ??= { outcome: 'trap', message: `the worker died: ${e}` };
        resolve(current + 1);
      });
      worker.on('exit', () => {
        clearTimeout(timer);
        resolve(Math.max(current, from + 1));
      });
    });
  }
  return results;
}

if (isMainThread) {
  const tally = { cases: 0, ok: 0 };
  for (const name of Object.keys(groups)) {
    test(name, async (t) => {
      const results = await runGroup(name);
      const byCategory = new Map();
      groups[name].cases.forEach((c, i) => {
        if (!byCategory.has(c.category)) byCategory.set(c.category, []);
        byCategory.get(c.category).push([c, results[i]]);
      });
      for (const [category, cases] of byCategory) {
        await t.test(category, async (tc) => {
          for (const [c, r] of cases) {
            tally.cases++;
            const got = r ?? { outcome: 'missing', message: 'the case did not run' };
            tally[got.outcome] = (tally[got.outcome] ?? 0) + 1;
            await tc.test(c.name, () => {
              assert.equal(got.outcome, 'ok', `${got.outcome}: ${got.message}`);
            });
          }
        });
      }
    });
  }
  test('summary', () => {
    const failed = Object.entries(tally).filter(([k]) => !['cases', 'ok'].includes(k));
    const n = (k) => tally[k] ?? 0;
    console.log(`bad input: ${tally.cases} cases, ${n('ok')} ok, ${n('trap')} traps, ${n('hang')} hangs, `
      + `${n('silent')} silent acceptances, ${n('unnamed')} errors not naming the argument, `
      + `${n('mistyped')} errors of another kind or field, `
      + `${n('broken')} broken instances, ${n('missing')} not run`);
    assert.ok(tally.cases >= 150, `only ${tally.cases} cases`);
    assert.deepEqual(failed, []);
  });
} else {
  await runWorker();
}
