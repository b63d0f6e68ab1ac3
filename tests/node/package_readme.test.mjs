// The package README cannot drift from the package: every class pkg/snakelab.d.ts exports has
// its own `### Name` section (and no section names a class that is gone) whose example is three
// lines of JS, and each example runs against the package in Node and logs something; the element
// section names the element's class (from element.d.ts) and every task of www/tasks/registry.js.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import * as snakelab from '../../pkg/node.js';
import { TASKS } from '../../www/tasks/registry.js';

const read = (file) => readFileSync(new URL(`../../pkg/${file}`, import.meta.url), 'utf8');
const README = read('README.md');
const exportedClasses = (dts) => [...dts.matchAll(/^export (?:declare )?class (\w+)/gm)].map((m) => m[1]);
const CLASSES = exportedClasses(read('snakelab.d.ts'));
const AsyncFunction = (async () => {}).constructor;

// `### Name` → the first ```js block after it.
function sections() {
  const found = new Map();
  for (const m of README.matchAll(/^### (\w+)\n[\s\S]*?```js\n([\s\S]*?)```/gm)) found.set(m[1], m[2]);
  return found;
}

test('the README has a section for every exported class, and only for those', () => {
  assert.ok(CLASSES.length >= 6, `only ${CLASSES.length} classes found in snakelab.d.ts`);
  assert.deepEqual([...sections().keys()].sort(), [...CLASSES].sort());
});

for (const name of CLASSES) {
  test(`the README's ${name} example is three lines that run`, async () => {
    const code = sections().get(name);
    assert.ok(code, `no example for ${name}`);
    assert.equal(code.trimEnd().split('\n').length, 3, `${name}'s example:\n${code}`);
    assert.match(code, new RegExp(`\\b${name}\\b`), `${name}'s example does not use it`);
    const logged = [];
    const names = Object.keys(snakelab).filter((k) => k !== 'default');
    await new AsyncFunction(...names, 'console', code)(...names.map((k) => snakelab[k]), { log: (...args) => logged.push(args) });
    assert.ok(logged.length > 0 && logged.flat().every((v) => v !== undefined), `${name}'s example logged ${JSON.stringify(logged)}`);
  });
}

test('the README describes the element: its class and every task', () => {
  const element = exportedClasses(read('element.d.ts'));
  assert.deepEqual(element, ['SnakeLab']);
  for (const name of element) assert.match(README, new RegExp(`\\b${name}\\b`));
  assert.match(README, /<snake-lab task=/);
  for (const task of Object.keys(TASKS)) assert.ok(README.includes(`\`${task}\``), `the README does not name the task ${task}`);
});
