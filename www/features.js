// What a browser must have to run a lab, checked in the page before any worker starts, so a
// browser that lacks it is told what is missing instead of seeing a worker that fails to load.
// Both checks are synchronous and start nothing.

// The smallest module that uses a wasm SIMD instruction: one function `() -> v128` whose body
// is `i32.const 0; i8x16.splat; end`. A browser without SIMD fails to validate it.
const SIMD_PROBE = new Uint8Array([
  0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00, // "\0asm", version 1
  0x01, 0x05, 0x01, 0x60, 0x00, 0x01, 0x7b, // type section: one type, () -> v128
  0x03, 0x02, 0x01, 0x00, // function section: one function of type 0
  0x0a, 0x08, 0x01, 0x06, 0x00, 0x41, 0x00, 0xfd, 0x0f, 0x0b, // code: i32.const 0, i8x16.splat, end
]);

function hasWasmSimd() {
  try {
    return typeof WebAssembly === 'object' && WebAssembly.validate(SIMD_PROBE);
  } catch {
    return false;
  }
}

// The Worker constructor reads its options (and so `type`) before it parses the URL; a browser
// without module workers never asks for `type`. The URL cannot be parsed, so no worker starts.
function hasModuleWorkers() {
  if (typeof Worker !== 'function') return false;
  let readType = false;
  const options = {
    get type() {
      readType = true;
      return 'module';
    },
  };
  try {
    new Worker('http://[', options).terminate();
  } catch {
    // The unparsable URL throws once the options have been read.
  }
  return readType;
}

/** What the labs need, with the first browser versions that have it. */
export const FEATURES = [
  { name: 'WebAssembly SIMD', present: hasWasmSimd, since: 'Chrome 91, Edge 91, Firefox 89, Safari 16.4' },
  { name: 'module Web Workers', present: hasModuleWorkers, since: 'Chrome 80, Edge 80, Firefox 114, Safari 15' },
];

/**
 * The features this browser lacks, in FEATURES order (empty when it has everything).
 * @returns {{name: string, since: string}[]}
 */
export function missingFeatures() {
  return FEATURES.filter((feature) => !feature.present()).map(({ name, since }) => ({ name, since }));
}

/**
 * The message a lab shows when features are missing, one line each.
 * @param {{name: string, since: string}[]} missing
 */
export function unsupportedMessage(missing) {
  const lines = missing.map(({ name, since }) => `• ${name} (${since} and later)`);
  return `This browser cannot run the lab: it lacks\n${lines.join('\n')}\nPlease open this page in a newer browser.`;
}
