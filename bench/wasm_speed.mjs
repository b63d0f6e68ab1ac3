// How fast a built wasm package runs the page's heavy workloads under node, to weigh a size
// lever (opt-level, wasm-opt) against what it costs in training speed. Each figure is the best of
// `--runs` timed runs (the machine is shared: the fastest run is the least disturbed). One JSON
// line per package and workload.
//   node bench/wasm_speed.mjs [--runs N] name=dir [name=dir ...]   (dir: a wasm-bindgen --target web
//   output, e.g. pkg/; several packages are measured in turn, run after run)
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const at = args.indexOf('--runs');
const runs = at < 0 ? 5 : Number(args.splice(at, 2)[1]);
const packages = await Promise.all(args.map(async (arg) => {
  const [name, dir] = arg.includes('=') ? arg.split('=') : [arg, arg];
  const root = resolve(dir);
  const wasm = await import(pathToFileURL(`${root}/snakelab.js`).href);
  wasm.initSync({ module: readFileSync(`${root}/snakelab_bg.wasm`) });
  return { name, wasm };
}));

// Each workload builds its lab (untimed), then returns what one timed call does: [steps, seconds].
const WORKLOADS = {
  'crawler SAC steps/s (the page preset)': (w) => {
    const lab = new w.DeepLab({ task: 'crawler', preset: 'crawler', seed: 0 });
    lab.advance(1200, false); // past learning_starts: every step trains
    return () => timed(() => lab.advance(300, false).steps);
  },
  'pendulum SAC steps/s (networks only)': (w) => {
    const lab = new w.DeepLab({ task: 'pendulum', preset: 'browser', seed: 0 });
    lab.advance(1200, false);
    return () => timed(() => lab.advance(300, false).steps);
  },
  'light snake decisions/s': (w) => {
    const lab = new w.LightSnakeLab({ seed: 0 });
    return () => timed(() => lab.advanceDecisions(40, 'train').decisions);
  },
};

function timed(f) {
  const t0 = performance.now();
  const steps = f();
  return [steps, (performance.now() - t0) / 1000];
}

for (const [bench, setup] of Object.entries(WORKLOADS)) {
  const labs = packages.map(({ name, wasm }) => ({ name, run: setup(wasm), best: 0 }));
  for (let i = 0; i < runs; i++) {
    for (const lab of labs) {
      const [steps, seconds] = lab.run();
      lab.best = Math.max(lab.best, steps / seconds);
    }
  }
  for (const { name, best } of labs) console.log(JSON.stringify({ bench, package: name, value: Number(best.toFixed(1)), runs }));
}
