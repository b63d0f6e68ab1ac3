// The npm package's lab snapshots: a DeepLab (the crawler, with its replay), a MazeLab and a
// LightSnakeLab restored from `snapshot()` bytes in wasm train on as the uninterrupted lab, bit
// for bit (the same next snapshot); a foreign or broken snapshot throws a readable error, and a
// deep lab refuses a snapshot mid-episode. Each lab's snapshot size is printed on a line starting
// SNAPSHOT (the crawler's at two replay sizes, with the bytes a transition adds).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { DeepLab, LightSnakeLab, MazeLab } from '../../pkg/node.js';

const same = (a, b) => a.length === b.length && a.every((v, i) => v === b[i]);

test('a crawler restored from its snapshot trains on bit for bit, and the snapshot grows with the replay', () => {
  const lab = new DeepLab({ task: 'crawler', seed: 1, preset: 'crawler' });
  assert.throws(() => { lab.advance(3, false); lab.snapshot(); }, /between training episodes/);
  lab.advanceToEpisodeEnd(10000);
  const small = lab.snapshot();
  const atSmall = lab.totalSteps();
  lab.advance(1000, false);
  lab.advanceToEpisodeEnd(10000);
  const bytes = lab.snapshot();
  const steps = lab.totalSteps();
  const perTransition = (bytes.length - small.length) / (steps - atSmall);
  console.log(`SNAPSHOT crawler (SAC (64, 64), browser preset): ${small.length} bytes at ${atSmall} steps, ${bytes.length} bytes at ${steps} steps: ${perTransition.toFixed(1)} bytes a transition, so ${((small.length + (20000 - atSmall) * perTransition) / 1e6).toFixed(1)} MB at the page's 20,000-step budget and ${((small.length + (100000 - atSmall) * perTransition) / 1e6).toFixed(1)} MB with the replay full (100,000)`);
  const restored = DeepLab.restore(bytes);
  assert.equal(restored.totalSteps(), steps);
  for (const l of [lab, restored]) {
    l.advance(300, false);
    l.advanceToEpisodeEnd(10000);
  }
  assert.ok(same(restored.snapshot(), lab.snapshot()), 'the restored crawler trained differently');
  assert.deepEqual(restored.historySince(0), lab.historySince(0));
  assert.throws(() => MazeLab.restore(bytes), /snapshot of the deep lab, not of the maze lab/);
  assert.throws(() => DeepLab.restore(bytes.subarray(0, 100)), /snapshot: not a snapshot/);
  assert.throws(() => DeepLab.restore([1, 2, 3]), /DeepLab\.restore: `bytes` must be a Uint8Array, got array/);
});

test('a maze and a light snake restored from their snapshots run on bit for bit', () => {
  const maze = new MazeLab({ seed: 3 });
  maze.advance(20003, false);
  const mazeBytes = maze.snapshot();
  const mazeEpisodes = maze.historySince(0).length / MazeLab.layout().history.length;
  const mazeBack = MazeLab.restore(mazeBytes);
  for (const l of [maze, mazeBack]) l.advance(5000, false);
  assert.ok(same(mazeBack.snapshot(), maze.snapshot()));

  const snake = new LightSnakeLab({ seed: 2 });
  snake.advanceDecisions(41, 'train');
  while (!snake.atTrialBoundary()) snake.advanceDecisions(1, 'train');
  const snakeBytes = snake.snapshot();
  const snakeTrials = snake.historySince(0).length;
  const snakeBack = LightSnakeLab.restore(snakeBytes);
  // Seeded: the two trials after the snapshot end 20 and 25 decisions after it (the time limit,
  // then out of view), so 30 decisions end mid-trial, where a snapshot is refused.
  for (const l of [snake, snakeBack]) l.advanceDecisions(30, 'train');
  assert.deepEqual(snakeBack.historySince(0), snake.historySince(0));
  assert.equal(snake.atTrialBoundary(), false, 'the lab should be mid-trial 30 decisions after the snapshot');
  assert.throws(() => snake.snapshot(), /between trials/);
  console.log(`SNAPSHOT maze (paper maze, ${mazeEpisodes} episodes): ${mazeBytes.length} bytes; light snake (${snakeTrials} trials): ${snakeBytes.length} bytes`);
});

// One digit changed inside a weight (base64 of its bytes) used to load and train on silently.
test('a snapshot with one digit changed inside a weight is refused, naming its checksum', () => {
  const lab = new DeepLab({ task: 'pendulum', seed: 4 });
  lab.advanceToEpisodeEnd(10000);
  const bytes = lab.snapshot();
  const text = new TextDecoder().decode(bytes);
  const weight = text.indexOf('"actor":"') + '"actor":"'.length; // the actor's parameters
  const digit = weight + text.slice(weight).search(/[0-9]/);
  assert.ok(weight > 8 && digit < text.indexOf('"', weight), 'no digit inside the actor\'s parameters');
  const changed = bytes.slice();
  changed[digit] = changed[digit] === 0x37 ? 0x33 : 0x37; // '7', else '3'
  assert.throws(() => DeepLab.restore(changed), (err) => err instanceof Error
    && /snapshot: its content does not match its checksum/.test(err.message)
    && /changed or damaged after it was taken/.test(err.message));
  assert.equal(DeepLab.restore(bytes).totalSteps(), lab.totalSteps(), 'the intact snapshot still loads');
  // A snapshot of the version before checksums is refused by its version.
  const v1 = text.replace('"version":2', '"version":1').replace(/,"checksum":"crc32:[0-9a-f]{8}"/, '');
  assert.throws(() => DeepLab.restore(new TextEncoder().encode(v1)), /snapshot version 1, from before snapshots carried a checksum/);
});
