// The built site's link check: every relative href and src in every HTML file under a folder
// (site/ by default, the generated API references included) must name a file in that folder,
// and a #fragment must name an id (or <a name>) on the page it points at. No network: an
// absolute URL (https:, mailto:, data:, ...) is not followed; a root-relative one ('/x') is
// broken, as the site must work from any sub-path. Exits 1 listing each broken link with the
// page it is on.
//   node scripts/check-links.mjs [folder]
// htmlparser2 (npm) reads the HTML: fast and forgiving enough for the ~1,000 generated pages.
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join, relative, resolve, dirname, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Parser } from 'htmlparser2';

// Attributes that load or link a URL. srcset and the like are not used by these pages.
const URL_ATTRIBUTES = { a: ['href'], area: ['href'], link: ['href'], script: ['src'], img: ['src'], iframe: ['src'], source: ['src'], video: ['src', 'poster'], audio: ['src'], embed: ['src'], form: ['action'] };

/** Every file under `dir`, as paths relative to it with '/' separators. */
function filesUnder(dir) {
  const out = [];
  const walk = (d) => {
    for (const entry of readdirSync(d, { withFileTypes: true })) {
      const full = join(d, entry.name);
      if (entry.isDirectory()) walk(full);
      else out.push(relative(dir, full).split(sep).join('/'));
    }
  };
  walk(dir);
  return out;
}

/** The links and the anchor names of one HTML page. */
function readPage(html) {
  const links = [];
  const anchors = new Set();
  const parser = new Parser({
    onopentag(name, attributes) {
      if (attributes.id) anchors.add(attributes.id);
      if (name === 'a' && attributes.name) anchors.add(attributes.name);
      for (const attribute of URL_ATTRIBUTES[name] ?? []) {
        if (attributes[attribute] !== undefined) links.push({ tag: name, attribute, url: attributes[attribute].trim() });
      }
    },
  }, { decodeEntities: true, lowerCaseAttributeNames: true });
  parser.end(html);
  return { links, anchors };
}

/**
 * Checks every page under `root`; returns the broken links, each `{page, url, problem}` (page
 * relative to root), and the number of pages and links checked.
 * @param {string} root
 */
export function checkLinks(root) {
  root = resolve(root);
  const files = filesUnder(root);
  const fileSet = new Set(files);
  const pages = new Map();
  for (const file of files.filter((f) => /\.html?$/i.test(f))) pages.set(file, readPage(readFileSync(join(root, file), 'utf8')));
  const broken = [];
  let checked = 0;
  for (const [page, { links }] of pages) {
    for (const { url } of links) {
      // Scheme (https:, mailto:, data:, javascript:, ...) or protocol-relative: outside the site.
      if (url === '' || /^[a-z][a-z0-9+.-]*:/i.test(url) || url.startsWith('//')) continue;
      checked += 1;
      if (url.startsWith('/')) {
        broken.push({ page, url, problem: 'root-relative (the site must work from any sub-path)' });
        continue;
      }
      const hashAt = url.indexOf('#');
      const beforeHash = hashAt < 0 ? url : url.slice(0, hashAt);
      const fragment = hashAt < 0 ? '' : url.slice(hashAt + 1);
      const pathPart = beforeHash.split('?')[0];
      if (isRustdocImplementors(root, page, url)) continue;
      let target = page;
      if (pathPart !== '') {
        let decoded;
        try { decoded = decodeURIComponent(pathPart); } catch { broken.push({ page, url, problem: 'bad percent-encoding' }); continue; }
        const full = resolve(dirname(join(root, page)), decoded);
        target = relative(root, full).split(sep).join('/');
        if (target === '..' || target.startsWith('../')) {
          broken.push({ page, url, problem: 'points outside the site' });
          continue;
        }
        // A folder serves its index.html.
        if (target === '' || pathPart.endsWith('/') || (!fileSet.has(target) && isDirectory(full))) {
          target = target === '' ? 'index.html' : `${target}/index.html`;
        }
        if (!fileSet.has(target)) {
          broken.push({ page, url, problem: `no file ${target}` });
          continue;
        }
      }
      if (fragment !== '' && pages.has(target) && !anchorExists(pages.get(target).anchors, fragment)) {
        broken.push({ page, url, problem: `no id "${fragment}" in ${target}` });
      }
    }
  }
  return { broken, pages: pages.size, links: checked };
}

// rustdoc gives every trait's page a script listing the trait's implementors in other crates,
// trait.impl/<crate>/<path>/trait.<Name>.js, but writes that file only when the trait has
// implementors it shows (AnyEnv's are private): the page loads it async and does without it.
// Only that script's absence is let through, and only beside a trait.impl/ folder that is
// there (so a reference copied without it still fails); every other rustdoc link is checked.
function isRustdocImplementors(root, page, url) {
  const m = /^((?:\.\.\/)+)trait\.impl\/[^#?]+\/trait\.[A-Za-z0-9_]+\.js$/.exec(url);
  return m !== null && /(^|\/)trait\.[A-Za-z0-9_]+\.html$/.test(page)
    && isDirectory(resolve(dirname(join(root, page)), m[1], 'trait.impl'));
}

function isDirectory(path) {
  try { return statSync(path).isDirectory(); } catch { return false; }
}

// A fragment names an element's id. Two kinds are not ids: the page's own state in its address
// (`index.html#maze={...}`, read by the page's script) and rustdoc's source-line ranges
// (`#12-40`, whose first line is an id).
// A browser tries the fragment as written, then percent-decoded (rustdoc's ids hold '%3C').
function anchorExists(anchors, fragment) {
  if (anchors.has(fragment)) return true;
  let name;
  try { name = decodeURIComponent(fragment); } catch { return false; }
  if (anchors.has(name) || name.includes('=')) return true;
  const range = /^(\d+)-\d+$/.exec(name);
  return range !== null && anchors.has(range[1]);
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const root = process.argv[2] ?? join(dirname(fileURLToPath(import.meta.url)), '..', 'site');
  const started = performance.now();
  const { broken, pages, links } = checkLinks(root);
  const seconds = ((performance.now() - started) / 1000).toFixed(1);
  for (const { page, url, problem } of broken) console.error(`${page}: ${url}: ${problem}`);
  if (broken.length > 0) {
    console.error(`check-links: ${broken.length} broken of ${links} relative links in ${pages} pages under ${root} (${seconds} s)`);
    process.exit(1);
  }
  console.log(`check-links: ${links} relative links in ${pages} pages under ${root}, none broken (${seconds} s)`);
}
