// Every Error the npm package throws carries `kind` (one of the `.d.ts`'s SnakelabErrorKind) and
// `field` (a config field's path or an argument's name, or null) besides its message: one case
// per kind a JS caller can meet.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { DeepLab, Env, EnvBatch, MazeLab } from '../../pkg/node.js';

const dts = readFileSync(new URL('../../pkg/snakelab.d.ts', import.meta.url), 'utf8');
const KINDS = dts.match(/export type SnakelabErrorKind = ([^;]+);/)[1].split('|').map((k) => JSON.parse(k.trim()));

// What `call` threw: its kind, field and message (an Error, with a declared kind).
function refusal(call) {
  try {
    call();
  } catch (e) {
    assert.ok(e instanceof Error, `threw a non-Error: ${e}`);
    assert.ok(KINDS.includes(e.kind), `kind ${e.kind} is not declared in snakelab.d.ts`);
    return { kind: e.kind, field: e.field, message: e.message };
  }
  assert.fail('the call returned');
}

test('the declared kinds are a small fixed set', () => {
  assert.deepEqual(KINDS, ['config', 'config-format', 'too-large', 'maze', 'action', 'not-finite', 'shape',
    'episode-over', 'policy-file', 'design', 'codesign', 'snapshot', 'agent', 'argument', 'internal']);
});

test('an argument of a facade call is an "argument" error naming it', () => {
  assert.deepEqual(refusal(() => new MazeLab().importJson(42)),
    { kind: 'argument', field: 'json', message: 'MazeLab.importJson: `json` must be a string, got number' });
  assert.deepEqual(refusal(() => new MazeLab().advance(-1, false)),
    { kind: 'argument', field: 'steps', message: 'MazeLab.advance: `steps` must be an integer in [0, 1000000], got -1' });
});

test('a nested value out of range is a "config" error with its path', () => {
  assert.deepEqual(refusal(() => new DeepLab({ task: 'pendulum', sac: { batch_size: 0 } })),
    { kind: 'config', field: 'sac.batch_size', message: 'invalid config `sac.batch_size`: must be at least 1' });
  assert.equal(refusal(() => new MazeLab({ max_steps: 0 })).field, 'max_steps');
});

test('a config that does not read is a "config-format" error, naming the field when there is one', () => {
  const unknown = refusal(() => new DeepLab({ sac: { hidden: [8], nope: 1 } }));
  assert.deepEqual([unknown.kind, unknown.field], ['config-format', 'sac.nope']);
  assert.match(unknown.message, /^invalid config at `sac.nope`: unknown field `nope`/);
  // The JS config is read as JSON text we wrote, so no line and column of it are shown.
  assert.deepEqual(refusal(() => new MazeLab({ max_steps: 2.5 })),
    { kind: 'config-format', field: 'max_steps', message: 'invalid config at `max_steps`: invalid type: floating point `2.5`, expected usize' });
  assert.deepEqual(refusal(() => new MazeLab({ max_steps: NaN })),
    { kind: 'config-format', field: 'max_steps', message: 'invalid config at `max_steps`: must be a finite number, got NaN' });
  assert.deepEqual(refusal(() => new MazeLab(new Map())),
    { kind: 'config-format', field: null, message: 'invalid config: config must be a plain object, got Map' });
});

test('the other families carry their kind', () => {
  const maze = new MazeLab();
  assert.equal(refusal(() => maze.setMaze('paper-printed')).kind, 'maze');
  assert.equal(refusal(() => maze.importJson('{}')).kind, 'policy-file');
  assert.equal(refusal(() => MazeLab.restore(new Uint8Array([1, 2]))).kind, 'snapshot');
  assert.equal(refusal(() => new DeepLab({ task: 'pendulum', sac: { buffer_size: 1e9 } })).kind, 'too-large');
  const batch = new EnvBatch('cartpole', {}, 2);
  batch.reset(0);
  assert.equal(refusal(() => batch.step([1, 2])).kind, 'action');
  const env = new Env('maze', { max_steps: 1 });
  env.reset({ seed: 0 });
  env.step(0);
  assert.equal(refusal(() => env.step(0)).kind, 'episode-over');
});
