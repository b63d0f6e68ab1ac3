// The wasm package, as every page module and worker imports it: the one place that says where
// it lives. In the repository and the static site it is ../pkg/; scripts/build-pkg.sh copies
// www/ into the npm package, where the package itself is one folder up, and rewrites the
// quoted paths below to '../' (it checks that it did).
export * from '../pkg/snakelab.js';
export { default } from '../pkg/snakelab.js';

const WASM_URL = new URL('../pkg/snakelab_bg.wasm', import.meta.url);

/**
 * The wasm binary, compiled (once for a pool of workers that each instantiate it). Streams when
 * the server labels it application/wasm; a plain static server that does not (a course's file
 * area) still works, from the whole download.
 * @returns {Promise<WebAssembly.Module>}
 */
export async function compileWasm() {
  const response = await fetch(WASM_URL);
  if (!response.ok) throw new Error(`${WASM_URL} could not be fetched: HTTP ${response.status}`);
  if (response.headers.get('content-type')?.startsWith('application/wasm')) return WebAssembly.compileStreaming(response);
  return WebAssembly.compile(await response.arrayBuffer());
}
