// A tiny static server for the demo and the browser tests: the repository root on localhost,
// with the MIME types module workers and WebAssembly need, and no caching.
// usage: node scripts/serve.mjs [port]   (PORT env var also works; 0 picks a free port)
//        HOST=0.0.0.0 node scripts/serve.mjs   listens on every interface, so other machines on
//        the LAN (a classroom) can open it; the default, 127.0.0.1, is this machine only.
import { createServer } from 'node:http';
import { networkInterfaces } from 'node:os';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const repository = resolve(fileURLToPath(new URL('..', import.meta.url)));
const types = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.wasm': 'application/wasm', '.png': 'image/png',
  '.svg': 'image/svg+xml', '.ts': 'text/plain; charset=utf-8', '.md': 'text/plain; charset=utf-8', '.h': 'text/plain; charset=utf-8',
};

// `root`: the folder served (the repository by default; bench/startup.mjs serves two trees);
// `headers`: sent with every file (the cross-origin test serves the package with
// `access-control-allow-origin`); `host`: the interface listened on.
export function startServer(port = 0, { root: folder = repository, headers = {}, host = '127.0.0.1' } = {}) {
  const root = resolve(folder);
  const server = createServer(async (req, res) => {
    try {
      const path = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
      let file = normalize(join(root, path));
      if (file !== root && !file.startsWith(root + sep)) throw Object.assign(new Error('outside root'), { code: 'ENOENT' });
      if ((await stat(file)).isDirectory()) file = join(file, 'index.html');
      const body = await readFile(file);
      res.writeHead(200, { 'content-type': types[extname(file)] ?? 'application/octet-stream', 'cache-control': 'no-store', ...headers });
      res.end(body);
    } catch (err) {
      res.writeHead(err.code === 'ENOENT' || err.code === 'EISDIR' ? 404 : 500, { 'content-type': 'text/plain' });
      res.end(err.code === 'ENOENT' ? 'not found' : String(err));
    }
  });
  return new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(port, host, () => ok(server));
  });
}

// The addresses other machines can use to reach a server listening on `host`.
function reachableAt(host) {
  if (host !== '0.0.0.0' && host !== '::') return [host === '127.0.0.1' ? 'localhost' : host];
  const lan = Object.values(networkInterfaces()).flat()
    .filter((a) => a.family === 'IPv4' && !a.internal).map((a) => a.address);
  return ['localhost', ...lan];
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const port = Number(process.argv[2] ?? process.env.PORT ?? 8080);
  const host = process.env.HOST || '127.0.0.1';
  const server = await startServer(port, { host });
  for (const address of reachableAt(host)) console.log(`snakelab demo: http://${address}:${server.address().port}/`);
}
