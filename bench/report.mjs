// Reads the benchmarks' JSON lines on stdin and prints one markdown table, with each figure's
// ratio to the peer and to native where they were measured in the same run.
import { createInterface } from 'node:readline';

const rows = new Map();
for await (const line of createInterface({ input: process.stdin })) {
  if (!line.startsWith('{')) continue;
  const r = JSON.parse(line);
  if (!rows.has(r.bench)) rows.set(r.bench, {});
  rows.get(r.bench)[r.target] = r.value;
}
const targets = ['native', 'wasm-node', 'wasm-chromium', 'peer'];
console.log(`| benchmark | ${targets.join(' | ')} | native / peer | wasm / peer | wasm / native |`);
console.log(`|---|${targets.map(() => '---:').join('|')}|---:|---:|---:|`);
const fmt = (v) => (v === undefined ? '–' : Number(v).toLocaleString('en-US', { maximumFractionDigits: 2 }));
const ratio = (a, b) => (a && b ? `${(a / b).toFixed(1)}×` : '–');
for (const [bench, r] of rows) {
  console.log(`| ${bench} | ${targets.map((t) => fmt(r[t])).join(' | ')} | ${ratio(r.native, r.peer)} | ${ratio(r['wasm-node'], r.peer)} | ${ratio(r['wasm-node'], r.native)} |`);
}
