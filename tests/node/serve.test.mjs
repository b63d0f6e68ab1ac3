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

test('HOST=0.0.0.0 listens on every interface and prints where', async () => {
  const child = spawn(process.execPath, ['scripts/serve.mjs', '0'], { env: { ...process.env, HOST: '0.0.0.0' } });
  try {
    child.stdout.setEncoding('utf8');
    // What it prints in the moment after its first line (one line per address).
    const out = await new Promise((resolve) => {
      let text = '';
      child.stdout.on('data', (chunk) => { text += chunk; });
      child.stdout.once('data', () => setTimeout(() => resolve(text), 300));
    });
    const urls = [...out.matchAll(/http:\/\/(\S+)\//g)].map((m) => m[0]);
    assert.ok(urls[0].startsWith('http://localhost:'), out);
    const lan = Object.values(networkInterfaces()).flat().filter((a) => a.family === 'IPv4' && !a.internal);
    assert.equal(urls.length, 1 + lan.length, out);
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
