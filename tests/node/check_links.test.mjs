// The site's link check (scripts/check-links.mjs, run on the built site by
// tests/e2e/site.test.mjs) on a small site made here with one of each kind of link: it must name
// exactly the broken ones, and its command must fail on them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { checkLinks } from '../../scripts/check-links.mjs';

const script = fileURLToPath(new URL('../../scripts/check-links.mjs', import.meta.url));

function makeSite(files) {
  const root = mkdtempSync(join(tmpdir(), 'snakelab-links-'));
  for (const [path, text] of Object.entries(files)) {
    mkdirSync(dirname(join(root, path)), { recursive: true });
    writeFileSync(join(root, path), text);
  }
  return root;
}

const SITE = {
  'index.html': `<!doctype html><link rel="stylesheet" href="style.css"><script src="./app.js"></script>
    <a href="a.html">ok</a> <a href="a.html#here">ok, anchor</a> <a href="#top" id="top">ok, own anchor</a>
    <a href="sub/">ok, folder</a> <a href="sub">ok, folder without slash</a> <img src="pic%20one.png">
    <a href="https://example.org/x">not followed</a> <a href="mailto:a@b.c">not followed</a> <a href="data:,">not followed</a>
    <a href='#maze={"seed":1}'>the page's own state</a> <a href="a.html?x=1#here">query</a>
    <a href="missing.html">broken: no file</a> <a href="a.html#nowhere">broken: no anchor</a>
    <a href="/root.html">broken: root-relative</a> <a href="../outside.html">broken: outside</a>
    <img src="docs/missing.png">`,
  'a.html': '<h2 id="here">here</h2><a name="old-style"></a><a href="index.html#top">back</a><a href="#old-style">ok</a>',
  'sub/index.html': '<a href="../a.html#here">ok</a><a href="../a.html#Here">broken: ids are case-sensitive</a>',
  'style.css': '', 'app.js': '', 'pic one.png': '',
  // rustdoc's optional implementors script, absent beside a trait.impl/ folder: let through.
  'rust/k/trait.T.html': '<script src="../trait.impl/k/trait.T.js" async></script><a href="struct.S.html#method.m">broken</a>',
  'rust/k/struct.S.html': '<section id="method.n"></section>',
  'rust/trait.impl/k/trait.U.js': '',
};

test('the link check names exactly the broken links, each with its page', () => {
  const root = makeSite(SITE);
  try {
    const { broken, pages } = checkLinks(root);
    assert.equal(pages, 5);
    assert.deepEqual(broken.map(({ page, url }) => `${page} ${url}`).sort(), [
      'index.html ../outside.html',
      'index.html /root.html',
      'index.html a.html#nowhere',
      'index.html docs/missing.png',
      'index.html missing.html',
      'rust/k/trait.T.html struct.S.html#method.m',
      'sub/index.html ../a.html#Here',
    ]);
    assert.match(broken.find((b) => b.url === 'missing.html').problem, /no file missing\.html/);
    assert.match(broken.find((b) => b.url === 'a.html#nowhere').problem, /no id "nowhere" in a\.html/);
    assert.match(broken.find((b) => b.url === '/root.html').problem, /root-relative/);
    assert.match(broken.find((b) => b.url === '../outside.html').problem, /outside the site/);
  } finally {
    rmSync(root, { recursive: true, force: true });
  }
});

test("rustdoc's implementors script is let through only beside a trait.impl/ folder", () => {
  const root = makeSite({ 'rust/k/trait.T.html': '<script src="../trait.impl/k/trait.T.js" async></script>' });
  try {
    assert.deepEqual(checkLinks(root).broken.map((b) => b.url), ['../trait.impl/k/trait.T.js']);
  } finally {
    rmSync(root, { recursive: true, force: true });
  }
});

test('the command fails on a broken link and passes on a whole site', () => {
  const root = makeSite({ 'index.html': '<a href="a.html">a</a>', 'a.html': '<a href="index.html">back</a>' });
  try {
    const ok = spawnSync(process.execPath, [script, root], { encoding: 'utf8' });
    assert.equal(ok.status, 0, ok.stderr);
    assert.match(ok.stdout, /2 relative links in 2 pages .*none broken/);
    rmSync(join(root, 'a.html'));
    const bad = spawnSync(process.execPath, [script, root], { encoding: 'utf8' });
    assert.equal(bad.status, 1);
    assert.match(bad.stderr, /^index\.html: a\.html: no file a\.html$/m);
    assert.match(bad.stderr, /1 broken of 1 relative links in 1 pages/);
  } finally {
    rmSync(root, { recursive: true, force: true });
  }
});
