// Starts a module Web Worker from any origin. A worker script must come from the page's own
// origin, so a page that loads the element from another one (a CDN) cannot start
// `new Worker(url)` on the element's own files: there the worker starts from a `blob:` module
// of the page's origin whose one line imports the module by its absolute URL (the server must
// allow CORS, as it must for the element's module script anyway). Inside, `import.meta.url` is
// the real URL, so relative imports and the wasm's fetch go to the element's server. The same
// holds in a worker that starts workers (the co-design coordinator's job pool).

// One bootstrap per module URL, kept for the page's life: a worker fetches its script after
// the constructor returns, so the URL cannot be revoked there, and there are only a handful.
const bootstraps = new Map();

function bootstrap(href) {
  let url = bootstraps.get(href);
  if (!url) {
    const source = `import ${JSON.stringify(href)};\n`;
    url = URL.createObjectURL(new Blob([source], { type: 'text/javascript' }));
    bootstraps.set(href, url);
  }
  return url;
}

/**
 * A module worker running the module at `url`, an absolute URL (callers build it from their own
 * `import.meta.url`: a blob: worker has no base to resolve a relative one against).
 * @param {string | URL} url
 * @returns {Worker}
 */
export function startModuleWorker(url) {
  const href = new URL(url).href;
  // A blob: worker's origin, like its location's, is its creator's.
  const sameOrigin = new URL(href).origin === self.location.origin;
  return new Worker(sameOrigin ? href : bootstrap(href), { type: 'module' });
}
