# Releases a version when its tag is pushed (`git tag v0.1.0 && git push origin v0.1.0`; see
# CONTRIBUTING.md): everything is built first, and published only once every build has passed.
#   npm: pkg/ with provenance, by trusted publishing (on npm, the package's trusted publisher is
#        this repository's release.yml; no token)
#   PyPI: the abi3 wheels (Linux manylinux x86_64/aarch64, macOS x86_64/arm64, Windows x64) and
#        the sdist, by trusted publishing (environment `pypi`)
#   the crate: `cargo publish`, with the CARGO_REGISTRY_TOKEN secret
#   GitHub: a release named after the tag, its notes from CHANGELOG.md, site.zip attached
name: Release

on:
  push:
    tags: ['v*']

permissions:
  contents: read

jobs:
  version:
    name: The tag is the version
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - name: Tag, Cargo.toml, package.json, python/ and CHANGELOG.md agree
        run: |
          scripts/version.sh check
          test "v$(scripts/version.sh)" = "$GITHUB_REF_NAME"

  web:
    name: npm package and site
    needs: version
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-node@v4
        with:
          node-version: 20
          cache: npm
      - name: Rust (stable, at least the crate's rust-version)
        run: rustup update stable && rustup default stable
      - name: wasm target, wasm-bindgen CLI, npm packages, .venv-py (pdoc reads the Python package for the site's reference)
        run: scripts/setup.sh python
      - name: Build the npm package and the site
        run: scripts/build-pkg.sh && scripts/build-site.sh
      - name: The package as npm would publish it
        run: npx --no-install publint --strict pkg
      - uses: actions/upload-artifact@v4
        with:
          name: web
          path: |
            pkg/
            site.zip

  wheels:
    name: wheel ${{ matrix.os }} ${{ matrix.target }}
    needs: version
    runs-on: ${{ matrix.os }}
    strategy:
      matrix:
        include:
          - { os: ubuntu-latest, target: x86_64 }
          - { os: ubuntu-latest, target: aarch64 }
          - { os: macos-latest, target: x86_64 }
          - { os: macos-latest, target: aarch64 }
          - { os: windows-latest, target: x64 }
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: '3.10'
      # One abi3 wheel per platform serves CPython 3.10 and later.
      - uses: PyO3/maturin-action@v1
        with:
          working-directory: python
          target: ${{ matrix.target }}
          manylinux: auto
          args: --release --out dist
      - uses: actions/upload-artifact@v4
        with:
          name: wheel-${{ matrix.os }}-${{ matrix.target }}
          path: python/dist/*.whl

  sdist:
    needs: version
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: PyO3/maturin-action@v1
        with:
          working-directory: python
          command: sdist
          args: --out dist
      - uses: actions/upload-artifact@v4
        with:
          name: sdist
          path: python/dist/*.tar.gz

  crate:
    name: The crate packages and builds
    needs: version
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - name: Rust (stable)
        run: rustup update stable && rustup default stable
      - name: cargo publish --dry-run (packs the crate and builds it from the package)
        run: cargo publish --dry-run --locked -p snakelab

  publish-npm:
    needs: [web, wheels, sdist, crate]
    runs-on: ubuntu-latest
    permissions:
      contents: read
      id-token: write
    steps:
      - uses: actions/download-artifact@v4
        with:
          name: web
      # npm 11.5 or later publishes by trusted publishing (OIDC); Node 24 comes with it.
      - uses: actions/setup-node@v4
        with:
          node-version: 24
      - run: npm publish --provenance --access public ./pkg

  publish-pypi:
    needs: [web, wheels, sdist, crate]
    runs-on: ubuntu-latest
    environment: pypi
    permissions:
      contents: read
      id-token: write
    steps:
      - uses: actions/download-artifact@v4
        with:
          pattern: '{wheel-*,sdist}'
          path: dist
          merge-multiple: true
      - uses: pypa/gh-action-pypi-publish@release/v1
        with:
          packages-dir: dist

  publish-crate:
    needs: [web, wheels, sdist, crate]
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - name: Rust (stable)
        run: rustup update stable && rustup default stable
      - run: cargo publish --locked -p snakelab
        env:
          CARGO_REGISTRY_TOKEN: ${{ secrets.CARGO_REGISTRY_TOKEN }}

  github-release:
    needs: [publish-npm, publish-pypi, publish-crate]
    runs-on: ubuntu-latest
    permissions:
      contents: write
    steps:
      - uses: actions/checkout@v4
      - uses: actions/download-artifact@v4
        with:
          name: web
      - name: The release, its notes from CHANGELOG.md, site.zip attached
        run: |
          scripts/version.sh notes > notes.md
          gh release create "$GITHUB_REF_NAME" site.zip --title "$GITHUB_REF_NAME" --notes-file notes.md
        env:
          GH_TOKEN: ${{ github.token }}
