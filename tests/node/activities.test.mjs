// The guided activities (www/tasks/activities.js) are data a teacher reads, but every config one
// sets must be a config its lab accepts: each is built through the npm package, as a shared link
// builds it (TaskLab for the labs behind lab-task.js, CodesignRun for co-design's `run`), and
// the Rust configs refuse unknown fields, so a misspelt or vanished field fails here by name.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CodesignRun, TaskLab } from '../../pkg/node.js';
import { ACTIVITIES, LABS, activitiesFor, findActivity } from '../../www/tasks/activities.js';

// Builds `task`'s lab from `config` as the page's worker would; throws the package's error.
function build(task, config) {
  if (task === 'codesign') {
    // co-design's config is {run, workers} (codesign/coordinator.js); `run` is the Rust config.
    const extra = Object.keys(config).filter((k) => !['run', 'workers'].includes(k));
    if (extra.length) throw new Error(`codesign config: unknown field ${extra.join(', ')}`);
    new CodesignRun(config.run ?? {}).free();
    return;
  }
  new TaskLab(task, config).free();
}

test('every activity sets only fields its lab knows, and the lab builds', () => {
  for (const a of ACTIVITIES) {
    assert.doesNotThrow(() => build(a.task, a.config), `${a.id}: ${JSON.stringify(a.config)}`);
  }
});

test('the check catches a field the Rust config does not have', () => {
  // The same builder refuses a misspelt field (so the loop above is not passing by accident).
  assert.throws(() => build('maze', { learning: { discont: 0 } }), /discont/);
  assert.throws(() => build('codesign', { run: { proposr: 'random' } }), /proposr/);
  assert.throws(() => build('crawler', { crawler: { frction: 1 } }), /frction/);
});

test('each lab has four to six activities, each with every part, and ids are unique', () => {
  const ids = new Set();
  for (const { task } of LABS) {
    const list = activitiesFor(task);
    assert.ok(list.length >= 4 && list.length <= 6, `${task}: ${list.length} activities`);
  }
  for (const a of ACTIVITIES) {
    assert.ok(LABS.some((l) => l.task === a.task), `${a.id}: unknown task ${a.task}`);
    for (const part of ['title', 'predict', 'action', 'look', 'why']) assert.ok(a[part]?.length > 10, `${a.id}.${part}`);
    assert.equal(typeof a.config, 'object');
    assert.ok(!ids.has(a.id), `duplicate id ${a.id}`);
    ids.add(a.id);
  }
  assert.equal(findActivity('maze-gamma-zero').task, 'maze');
  assert.throws(() => findActivity('nope'), /activity: unknown activity 'nope'/);
});
