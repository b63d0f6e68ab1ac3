// The light-snake facade in pkg/ from Node 20: poses in the documented layout, trials and the
// peg transfer through the page's calls, the same trial records as the native golden run, and
// readable errors for bad input without losing the table.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { LightSnakeLab } from '../../pkg/node.js';

const HEADER = 15, LINK = 6, PEG = 4;

function checkPose(pose) {
  const [n, p] = pose;
  assert.equal(pose.length, HEADER + n * LINK + p * PEG);
  assert.equal(n, 6);
  return p;
}

test('advancing by time shows moving poses and decides every 2.5 s', () => {
  const lab = new LightSnakeLab({ seed: 2 });
  checkPose(lab.pose());
  let decisions = 0;
  for (let i = 0; i < 150; i++) decisions += lab.advanceTime(1 / 30, 'train').decisions;
  assert.ok(decisions >= 2 && decisions <= 3, `${decisions} decisions in 5 s`);
  const pose = lab.pose();
  checkPose(pose);
  assert.ok(pose[9] >= 0 && pose[10] >= 0, 'wire tensions');
});

test('wasm reproduces the native golden trial records for seed 21', () => {
  const golden = readFileSync(new URL('../fixtures/light_snake_seed21.txt', import.meta.url), 'utf8')
    .split('\n').filter((l) => /^\d/.test(l));
  const lab = new LightSnakeLab({ seed: 21 });
  while (lab.historySince(0).length < 3) lab.advanceDecisions(1, 'train');
  lab.applyInPegs();
  for (let i = 0; i < 10; i++) lab.advanceDecisions(1, 'greedy');
  const lines = lab.historySince(0).map((t) => `${t.trial} ${t.mode} ${t.decisions} ${t.total_reward} ${t.end}`);
  assert.deepEqual(lines, golden.map((l) => { const f = l.split(' '); return [...f.slice(0, 4), ...f.slice(5)].join(' '); }));
});

test('peg transfer keeps the table; graphs, presets and JSON work; bad input throws', () => {
  const lab = new LightSnakeLab({ seed: 3 });
  lab.trainTrials(3);
  const table = lab.qTable();
  assert.deepEqual(Array.from(lab.tableShape()), [35, 3]);
  lab.applyInPegs();
  lab.advanceDecisions(20, 'greedy');
  assert.deepEqual(lab.qTable(), table);
  assert.ok(checkPose(lab.pose()) > 0, 'pegs in the peg arena');
  assert.equal(lab.visits('pegs').reduce((a, b) => a + b, 0), 20);
  assert.equal(lab.transitions('empty').length, lab.graphNodes() ** 2);
  assert.ok(lab.graphDistance() >= 0 && lab.graphDistance() <= 1);
  lab.setReward('approach-the-light');
  assert.equal(lab.rewardPreset(), 'approach-the-light');
  assert.throws(() => lab.setReward('dance'), /unknown preset/);
  assert.throws(() => lab.visits('moon'), /unknown arena/);
  assert.throws(() => lab.advanceDecisions(1, 'sprint'), /unknown mode/);
  assert.throws(() => lab.importJson('{"format":"snakelab-policy","version":1,"task":"maze/sensors","kind":"q-table","shape":[8,3],"data":{}}'), /task/);
  assert.deepEqual(lab.qTable(), table);
  const copy = new LightSnakeLab({ seed: 9 });
  copy.importJson(lab.exportJson());
  assert.deepEqual(copy.qTable(), table);
  assert.throws(() => new LightSnakeLab({ trial_seconds: -1 }), /trial_seconds/);
});
