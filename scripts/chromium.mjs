// Debian's headless Chromium as the browser tests, benchmarks and screenshots drive it: one
// place for its path (`CHROMIUM` overrides /usr/bin/chromium) and its flags (no sandbox or GPU in
// a container; no background traffic, updates, first-run or sync work that would add noise to a
// timing or a request a test does not expect).
import { chromium } from 'playwright-core';

/** Where the browser is. */
export const CHROMIUM_PATH = process.env.CHROMIUM ?? '/usr/bin/chromium';

/** The flags every launch uses. */
export const CHROMIUM_ARGS = ['--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--no-first-run', '--disable-sync', '--disable-quic'];

/** A headless Chromium (playwright-core's Browser). */
export function launchChromium() {
  return chromium.launch({ executablePath: CHROMIUM_PATH, args: CHROMIUM_ARGS, headless: true });
}
