// Sharing a run: "Copy link" writes the task and the config the lab was built from into the URL
// hash (`#maze={"seed":3,...}`, one entry per task, so the index page's labs can share one link),
// and a page opened at that link builds the same lab: the core is deterministic, so the learning
// curve is the same bit for bit. "Copy embed code" gives the `<snake-lab>` tag that does the same
// from a teaching page, through its `config` attribute (JSON, taking the place of the task's own
// attributes).
import { el } from './tasks/ui.js';

// The config a link carries for `task`, or undefined; a hash entry that is not JSON is an Error
// naming it.
export function configFromHash(task, hash = location.hash) {
  const entry = new URLSearchParams(hash.replace(/^#/, '')).get(task);
  if (entry === null) return undefined;
  return parseConfig(entry, `the link's "${task}" entry`);
}

// The element's `config` attribute (JSON), or undefined without one.
export function configFromAttribute(element) {
  const text = element.getAttribute('config');
  return text === null ? undefined : parseConfig(text, 'the config attribute');
}

function parseConfig(text, what) {
  let config;
  try {
    config = JSON.parse(text);
  } catch (err) {
    throw new Error(`${what} is not JSON: ${err.message}`);
  }
  if (config === null || typeof config !== 'object' || Array.isArray(config)) throw new Error(`${what} must be a JSON object`);
  return config;
}

// The config a link or embed code carries for `lab` (the element): the one the lab was built
// from (blank form fields left out, so the lab's defaults fill them again), with the seed the lab
// ran (its default when none was given), so a link always names it; a view may add what changed
// since (`view.sharedConfig(config)`: the maze's edited walls).
export function sharedConfig(lab) {
  const { experiment: _, ...config } = lab.config ?? {};
  const seed = config.seed ?? lab.effectiveConfig?.seed;
  if (seed !== undefined) config.seed = seed;
  // Several runs: their seeds, so the link builds the same experiment (runs/plan.js), and the
  // first run's as the config's (the shown run may be another).
  const experiment = lab.runsPanel?.shared();
  if (experiment) Object.assign(config, { seed: experiment.seeds[0], experiment });
  return lab.view.sharedConfig?.(config) ?? config;
}

// This page's address with `task`'s entry in the hash set to `config` (other tasks' entries kept).
export function shareLink(task, config, href = location.href) {
  const url = new URL(href);
  const params = new URLSearchParams(url.hash.replace(/^#/, ''));
  params.set(task, JSON.stringify(config));
  url.hash = params.toString();
  return url.href;
}

const escapeAttribute = (text) => text.replaceAll('&', '&amp;').replaceAll('"', '&quot;').replaceAll("'", '&#39;').replaceAll('<', '&lt;');

const escapeJsonAttribute = (text) => text.replaceAll('&', '&amp;').replaceAll("'", '&#39;');

// The script tag and the element that embed this lab with `config` in another page.
export function embedCode(task, config, { speed, scriptUrl }) {
  const speedAttr = speed === undefined ? '' : ` speed="${escapeAttribute(String(speed))}"`;
  return `<script type="module" src="${escapeAttribute(scriptUrl)}"></script>\n`
    // Single quotes around the JSON, so its double quotes stay readable.
    + `<snake-lab task="${escapeAttribute(task)}"${speedAttr} config='${escapeJsonAttribute(JSON.stringify(config))}'></snake-lab>`;
}

// Puts `text` on the clipboard; where the page may not (an insecure origin, a denied permission)
// the caller shows it to copy by hand.
export async function copyText(text) {
  try {
    await navigator.clipboard.writeText(text);
    return true;
  } catch {
    return false;
  }
}

// The "Copy link" and "Copy embed code" buttons in `row`, for `lab` (the element): each copies
// its text and also shows it in a read-only field (to copy by hand where the clipboard is closed).
export function mountShareControls(row, lab) {
  const shown = el('textarea', { class: 'shared', part: 'shared', readonly: '', rows: '3', 'aria-label': 'the copied link or embed code', hidden: '' });
  const show = async (text) => {
    shown.value = text;
    shown.hidden = false;
    lab.status((await copyText(text)) ? 'copied' : 'select the text to copy it');
  };
  const button = (label, act, make) => el('button', { type: 'button', 'data-act': act, part: 'control', onclick: () => show(make(sharedConfig(lab))) }, label);
  row.append(
    button('Copy link', 'copy-link', (config) => shareLink(lab.task, config)),
    button('Copy embed code', 'copy-embed', (config) => embedCode(lab.task, config, { speed: lab.speedAttribute(), scriptUrl: lab.scriptUrl })),
  );
  return shown;
}
