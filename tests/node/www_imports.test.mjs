// The page's ES modules under www/ import one way, as the crate's files do (tests/layers.rs): no
// modules import each other in a cycle, and a task's entry modules (its worker module and its
// view, which tasks/registry.js loads, each on its own side) are imported by the registry
// alone, so a view never pulls worker code into the page. Imports are read by TypeScript's own
// scanner (ts.preProcessFile: static imports, `export … from`, `import('…')` with a literal;
// comments and strings left out). A worker started from a URL (`new Worker(url)`) is a module
// graph of its own, not an import. www/vendor (the copied chart library) is not ours.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, posix } from 'node:path';
import { fileURLToPath } from 'node:url';
import ts from 'typescript';

const REPO = fileURLToPath(new URL('../../', import.meta.url));

// Every .js/.mjs file under `dir` (relative to `root`, with `/`), vendor/ left out.
function moduleFiles(root, dir) {
  return readdirSync(join(root, dir), { withFileTypes: true }).flatMap((entry) => {
    const path = posix.join(dir, entry.name);
    if (entry.isDirectory()) return entry.name === 'vendor' ? [] : moduleFiles(root, path);
    return /\.m?js$/.test(entry.name) ? [path] : [];
  });
}

// Each module under `dir` → the modules under `dir` it imports, each `{ to, line }` (the line
// of its first import); imports of anything else (node:, ../pkg/, a URL) are left out.
function importGraph(root, dir) {
  const files = new Set(moduleFiles(root, dir));
  const graph = new Map();
  for (const file of files) {
    const source = readFileSync(join(root, file), 'utf8');
    const imports = new Map();
    for (const { fileName, pos } of ts.preProcessFile(source, true, true).importedFiles) {
      if (!fileName.startsWith('.')) continue;
      const to = posix.normalize(posix.join(posix.dirname(file), fileName));
      if (files.has(to) && !imports.has(to)) imports.set(to, source.slice(0, pos).split('\n').length);
    }
    graph.set(file, [...imports].map(([to, line]) => ({ to, line })));
  }
  return graph;
}

// Every cycle of modules in `graph`, as "a.js:3 imports b.js, b.js:9 imports a.js": the
// shortest cycle through each module that is on one, each set of modules once.
function cycles(graph) {
  const seen = new Set();
  const found = [];
  for (const start of [...graph.keys()].sort()) {
    // Breadth first from `start`'s imports back to `start`: the shortest way round.
    const cameFrom = new Map();
    const queue = [start];
    let closing = null;
    while (queue.length && closing === null) {
      const file = queue.shift();
      for (const { to } of graph.get(file) ?? []) {
        if (to === start) { closing = file; break; }
        if (!cameFrom.has(to)) { cameFrom.set(to, file); queue.push(to); }
      }
    }
    if (closing === null) continue;
    const ring = [closing];
    while (ring.at(-1) !== start) ring.push(cameFrom.get(ring.at(-1)));
    ring.reverse();
    const key = [...ring].sort().join(' ');
    if (seen.has(key)) continue;
    seen.add(key);
    found.push(ring.map((from, k) => {
      const to = ring[(k + 1) % ring.length];
      return `${from}:${graph.get(from).find((i) => i.to === to).line} imports ${to}`;
    }).join(', '));
  }
  return found;
}

// Imports of the registry's entries (the modules `registry` imports) by any other module.
function entriesImportedElsewhere(graph, registry) {
  const entries = new Set((graph.get(registry) ?? []).map(({ to }) => to));
  return [...graph].flatMap(([from, imports]) => (from === registry ? [] : imports
    .filter(({ to }) => entries.has(to))
    .map(({ to, line }) => `${from}:${line} imports ${to}, which only ${registry} may load`)));
}

test('no modules under www/ import each other in a cycle', () => {
  const graph = importGraph(REPO, 'www');
  assert.ok(graph.size > 40, `found only ${graph.size} modules under www/`);
  assert.deepEqual(cycles(graph), []);
});

test('a task\'s worker module and view are loaded by the registry alone', () => {
  const graph = importGraph(REPO, 'www');
  const entries = graph.get('www/tasks/registry.js').map(({ to }) => to);
  assert.ok(entries.includes('www/tasks/lab-task.js') && entries.includes('www/tasks/maze/view.js'), entries.join(' '));
  assert.deepEqual(entriesImportedElsewhere(graph, 'www/tasks/registry.js'), []);
});

test('the checks name a cycle and an entry imported elsewhere, with files and lines', () => {
  const root = mkdtempSync(join(tmpdir(), 'www-imports-'));
  const files = {
    'www/tasks/registry.js': "// import('./a/view.js') in a comment is not an import\nexport const t = { worker: () => import('./a/worker.js'), view: () => import('./a/view.js') };\n",
    'www/tasks/a/worker.js': "import { run } from './student.js';\nimport { x } from '../../../pkg/snakelab.js';\n",
    'www/tasks/a/student.js': "import './shared.js';\n\nexport { pace } from './worker.js';\n",
    'www/tasks/a/shared.js': "const s = \"import './worker.js'\";\n",
    'www/tasks/a/view.js': "import { pace } from './worker.js';\nconst w = new Worker(new URL('./view.js', import.meta.url));\n",
    'www/vendor/lib.js': "import '../tasks/a/view.js';\n",
  };
  for (const [path, text] of Object.entries(files)) {
    mkdirSync(dirname(join(root, path)), { recursive: true });
    writeFileSync(join(root, path), text);
  }
  const graph = importGraph(root, 'www');
  assert.deepEqual(cycles(graph), ['www/tasks/a/student.js:3 imports www/tasks/a/worker.js, www/tasks/a/worker.js:1 imports www/tasks/a/student.js']);
  assert.deepEqual(entriesImportedElsewhere(graph, 'www/tasks/registry.js'), [
    'www/tasks/a/student.js:3 imports www/tasks/a/worker.js, which only www/tasks/registry.js may load',
    'www/tasks/a/view.js:1 imports www/tasks/a/worker.js, which only www/tasks/registry.js may load',
  ]);
});
