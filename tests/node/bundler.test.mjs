// The package works through a bundler: esbuild bundles an app that imports 'snakelab' by its
// package name into one ES module (no node built-ins pulled in), and the bundle trains when
// given the wasm bytes, as a web app would after fetching them: its greedy route reaches the goal
// in at most twice the shortest route's actions, where the untrained table on the same seed
// never reaches it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build } from 'esbuild';

const pkg = fileURLToPath(new URL('../../pkg/', import.meta.url));
const STEPS = 40000;

test('esbuild bundles the package for the browser and the bundle learns the maze', async () => {
  const dir = mkdtempSync(join(tmpdir(), 'snakelab-bundle-'));
  const entry = join(dir, 'app.js');
  writeFileSync(entry, `import init, { MazeLab } from 'snakelab';
export async function main(wasm, steps) {
  await init({ module_or_path: wasm });
  const untrained = new MazeLab({ seed: 7 });
  const lab = new MazeLab({ seed: 7 });
  lab.advance(steps, false);
  return {
    episodes: lab.pose()[7],
    trained: lab.greedyStepsToGoal() ?? null,
    untrained: untrained.greedyStepsToGoal() ?? null,
    shortest: lab.shortest().actions,
  };
}
`);
  const outfile = join(dir, 'bundle.js');
  await build({
    entryPoints: [entry], bundle: true, format: 'esm', platform: 'browser', outfile, logLevel: 'silent',
    alias: { snakelab: join(pkg, 'snakelab.js') },
  });
  const bundle = readFileSync(outfile, 'utf8');
  assert.doesNotMatch(bundle, /from\s+["']node:/, 'the browser bundle must not import node built-ins');
  const { main } = await import(outfile);
  // Seed 7 first reaches the goal after ~34,000 steps (tests/fixtures/maze_curve_seed7.txt).
  const run = await main(readFileSync(join(pkg, 'snakelab_bg.wasm')), STEPS);
  console.log(`bundle after ${STEPS} steps: ${JSON.stringify(run)}`);
  assert.equal(run.untrained, null, 'an untrained table should not reach the goal greedily');
  assert.ok(run.trained !== null && run.trained <= 2 * run.shortest,
    `the trained greedy route takes ${run.trained} actions, the shortest ${run.shortest}`);
});
