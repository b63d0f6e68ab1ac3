// The package's declarations as a TypeScript user meets them: no `any` in a public signature of
// pkg/snakelab.d.ts, a program using every class and event compiles under `--strict`, and one
// with a misspelled config field, a wrong result field, a wrong layout field, two wrong event
// detail fields, a misspelled mode, a config field of the wrong type and a misspelled field of
// an env's config fails to compile with exactly those eight errors.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';

const tsc = new URL('../../node_modules/typescript/bin/tsc', import.meta.url).pathname;
const project = (name) => new URL(name, import.meta.url).pathname;

function compile(config) {
  const run = spawnSync(process.execPath, [tsc, '--strict', '--noEmit', '-p', project(config)], { encoding: 'utf8' });
  return { status: run.status, output: `${run.stdout}${run.stderr}` };
}

test('no `any` in a public signature of snakelab.d.ts', () => {
  const dts = readFileSync(new URL('../../pkg/snakelab.d.ts', import.meta.url), 'utf8');
  // `InitOutput` types the raw wasm exports (pointers and handles), not the classes' API.
  const open = dts.indexOf('export interface InitOutput');
  assert.ok(open > 0, 'InitOutput not found: has wasm-bindgen changed its output?');
  const publicPart = dts.slice(0, open) + dts.slice(dts.indexOf('\n}', open));
  const code = publicPart.split('\n').filter((line) => !/^\s*(\/\*\*|\*|\/\/)/.test(line));
  const offenders = code.filter((line) => /\bany\b/.test(line));
  assert.deepEqual(offenders, []);
  // It does declare the configs, with their docs and defaults.
  assert.match(dts, /export type MazeLabConfig = \{/);
  assert.match(dts, /@default 1000\n\s*\*\/\n\s*max_steps\?: number[;,]/);
  assert.match(dts, /constructor\(config: MazeLabConfig\);/);
});

test('a program using every class and event compiles with tsc --strict', () => {
  const { status, output } = compile('tsconfig.json');
  assert.equal(status, 0, output);
});

test('a misspelled config field or mode, a wrong result, layout or event field, a wrong config field type or env config field do not compile', () => {
  const { status, output } = compile('tsconfig.wrong.json');
  assert.notEqual(status, 0, 'tsc accepted tests/types/wrong.ts');
  const errors = output.split('\n').filter((line) => /error TS\d+/.test(line));
  const expected = [
    /wrong\.ts\(9,\d+\): error TS2561: .*'sed' does not exist in type 'MazeLabConfig'\. Did you mean to write 'seed'\?/,
    /wrong\.ts\(11,\d+\): error TS2551: Property 'episodes_finishd' does not exist on type 'MazeAdvance'\. Did you mean 'episodes_finished'\?/,
    /wrong\.ts\(12,\d+\): error TS2339: Property 'collumn' does not exist on type 'Record<MazePoseField, number>'/,
    /wrong\.ts\(14,\d+\): error TS2551: Property 'episodes' does not exist on type 'GoalDetail'\. Did you mean 'episode'\?/,
    /wrong\.ts\(15,\d+\): error TS2551: Property 'stepz' does not exist on type 'EpisodeDetail'\. Did you mean 'steps'\?/,
    /wrong\.ts\(17,\d+\): error TS2345: Argument of type '"greedyy"' is not assignable to parameter of type 'Mode'\./,
    /wrong\.ts\(18,\d+\): error TS2322: Type 'string' is not assignable to type 'number'\./,
    /wrong\.ts\(19,\d+\): error TS2561: .*'rewrad' does not exist in type 'CrawlerConfig'\. Did you mean to write 'reward'\?/,
  ];
  assert.equal(errors.length, expected.length, output);
  expected.forEach((pattern, i) => assert.match(errors[i], pattern, output));
});
