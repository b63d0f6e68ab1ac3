// What `npm pack` would publish from pkg/ is exactly the package: the wasm and its JS and types,
// the Node entry, the element's entry and every module, stylesheet and vendored file of its
// www/ (the repository's www/ less the demo pages and their example agents, www/agents/), the README and both licences; nothing else
// (no demo page, no stray build output). Prints the file count and the packed size.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readdirSync } from 'node:fs';
import { join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';

const repo = fileURLToPath(new URL('../../', import.meta.url));
const ROOT_FILES = ['package.json', 'README.md', 'LICENSE-MIT', 'LICENSE-APACHE', 'snakelab.js', 'snakelab.d.ts',
  'snakelab_bg.wasm', 'snakelab_bg.wasm.d.ts', 'node.js', 'node.d.ts', 'element.js', 'element.d.ts'];
// Built into the package's www/, not in the repository's: the events' types for element.d.ts.
const DECLARED = ['www/events.d.ts'];

function filesUnder(dir) {
  return readdirSync(dir, { recursive: true, withFileTypes: true })
    .filter((e) => e.isFile())
    .map((e) => relative(repo, join(e.parentPath ?? e.path, e.name)));
}

test('npm pack publishes exactly the package and the element', () => {
  const [pack] = JSON.parse(execFileSync('npm', ['pack', '--dry-run', '--json'], { cwd: join(repo, 'pkg'), encoding: 'utf8' }));
  const packed = pack.files.map((f) => f.path).sort();
  const element = filesUnder(join(repo, 'www')).filter((f) => !f.endsWith('.html') && !f.startsWith('www/agents/'));
  assert.ok(element.includes('www/vendor/uPlot.esm.js'), 'www/vendor/ is missing: run scripts/build-pkg.sh');
  const expected = [...ROOT_FILES, ...element, ...DECLARED].sort();
  assert.deepEqual(packed.filter((f) => !expected.includes(f)), [], 'files npm would publish that the package should not hold');
  assert.deepEqual(expected.filter((f) => !packed.includes(f)), [], 'files the package should hold that npm would not publish');
  console.log(`npm pack: ${pack.entryCount} files, ${pack.size} bytes packed, ${pack.unpackedSize} unpacked`);
});
