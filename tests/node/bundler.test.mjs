// The package works through a bundler: esbuild bundles an app that imports 'snakelab' by its
// package name into one ES module (no node built-ins pulled in), and the bundle trains when
// given the wasm bytes, as a web app would after fetching them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build } from 'esbuild';

const pkg = fileURLToPath(new URL('../../pkg/', import.meta.url));

test('esbuild bundles the package for the browser and the bundle trains', async () => {
  const dir = mkdtempSync(join(tmpdir(), 'snakelab-bundle-'));
  const entry = join(dir, 'app.js');
  writeFileSync(entry, `import init, { MazeLab } from 'snakelab';
export async function main(wasm) {
  await init({ module_or_path: wasm });
  const lab = new MazeLab({ seed: 7 });
  lab.advance(20000, false);
  return lab.pose()[7];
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
  const episodes = await main(readFileSync(join(pkg, 'snakelab_bg.wasm')));
  assert.ok(episodes > 10, `episodes after 20000 steps: ${episodes}`);
});
