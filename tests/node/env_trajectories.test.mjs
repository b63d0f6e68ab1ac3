// The wasm `Env` replays every golden trajectory the native build wrote
// (tests/fixtures/env_trajectories/*.json, by tests/env_trajectories.rs) bit for bit: the same
// actions from the same seeded reset give the same observations, rewards and episode ends.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import { Env } from '../../pkg/node.js';

const dir = new URL('../fixtures/env_trajectories/', import.meta.url);
const files = readdirSync(dir).filter((f) => f.endsWith('.json')).sort();

/** A golden observation as the package returns it: an index, or float32s. */
function expected(obs) {
  return Array.isArray(obs) ? Float32Array.from(obs) : obs;
}

function sameBits(actual, golden) {
  if (actual instanceof Float32Array) return actual.length === golden.length && actual.every((v, i) => Object.is(v, golden[i]));
  return Object.is(actual, golden);
}

test('there is a golden trajectory for every env', () => {
  const names = new Set(files.map((f) => JSON.parse(readFileSync(new URL(f, dir), 'utf8')).name));
  assert.deepEqual([...names].sort(), [...Env.names()].sort());
});

for (const file of files) {
  test(`${file}: the wasm Env gives the native trajectory bit for bit`, () => {
    const { name, config, records } = JSON.parse(readFileSync(new URL(file, dir), 'utf8'));
    const env = new Env(name, config);
    for (const [i, record] of records.entries()) {
      const at = `${file} record ${i}`;
      if ('reset' in record) {
        const { obs } = record.reset === null ? env.reset() : env.reset({ seed: record.reset });
        assert.ok(sameBits(obs, expected(record.obs)), `${at}: reset obs ${obs} != ${record.obs}`);
        continue;
      }
      const action = Array.isArray(record.action) ? Float32Array.from(record.action) : record.action;
      const step = env.step(action);
      assert.ok(sameBits(step.obs, expected(record.obs)), `${at}: obs ${step.obs} != ${record.obs}`);
      assert.ok(Object.is(step.reward, record.reward), `${at}: reward ${step.reward} != ${record.reward}`);
      assert.equal(step.terminated, record.terminated, `${at}: terminated`);
      assert.equal(step.truncated, record.truncated, `${at}: truncated`);
    }
  });
}
