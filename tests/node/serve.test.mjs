// The dev server listens on this machine only unless HOST says otherwise, and with
// HOST=0.0.0.0 prints addresses the LAN can use that do serve the page.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { networkInterfaces } from 'node:os';
import { startServer } from '../../scripts/serve.mjs';

test('startServer listens on 127.0.0.1 by default', async () => {
  const server = await startServer(0);
  try {
    assert.equal(server.address().address, '127.0.0.1');
  } finally {
    server.close();
  }
});

test('HOST=0.0.0.0 listens on every interface and prints where', { timeout: 30000 }, async (t) => {
  const lan = Object.values(networkInterfaces()).flat().filter((a) => a.family === 'IPv4' && !a.internal);
  const urlsIn = (text) => [...text.matchAll(/http:\/\/(\S+)\//g)].map((m) => m[0]);
  const child = spawn(process.execPath, ['scripts/serve.mjs', '0'], { env: { ...process.env, HOST: '0.0.0.0' } });
  try {
    child.stdout.setEncoding('utf8');
    // Its output once it holds as many addresses as it should print (localhost and each LAN
    // address, one line each); a server that exits first fails with what it printed, one that
    // prints fewer at the test's timeout (which then kills it).
    const out = await new Promise((resolve, reject) => {
      let text = '';
      child.stdout.on('data', (chunk) => {
        text += chunk;
        if (urlsIn(text).length >= 1 + lan.length) resolve(text);
      });
      child.once('exit', (code) => reject(new Error(`the server exited (${code}) after printing: ${text}`)));
      t.signal.addEventListener('abort', () => reject(new Error(`too few addresses printed by the timeout: ${text}`)));
    });
    const urls = urlsIn(out);
    const { port } = new URL(urls[0]);
    assert.deepEqual(urls, ['localhost', ...lan.map((a) => a.address)].map((host) => `http://${host}:${port}/`), out);
    // Every printed address serves the index page (a LAN address, where the machine has one).
    for (const url of urls) {
      const page = await fetch(url);
      assert.equal(page.status, 200, url);
      assert.match(await page.text(), /<snake-lab /);
    }
  } finally {
    child.kill();
  }
});
