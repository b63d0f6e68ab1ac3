# Builds the static site (scripts/build-site.sh) and publishes it with GitHub Pages. In the
# repository's settings, Pages → Source must be "GitHub Actions".
name: Pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

# One deployment at a time; a newer push waits rather than cancelling one half done.
concurrency:
  group: pages
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-node@v4
        with:
          node-version: 20
      - name: Rust (stable, at least the crate's rust-version)
        run: rustup update stable && rustup default stable
      - name: wasm target, wasm-bindgen CLI, npm packages, .venv-py (pdoc reads the Python package for the site's reference)
        run: scripts/setup.sh python
      - name: Build the npm package and the site
        run: scripts/build-pkg.sh && scripts/build-site.sh
      - uses: actions/configure-pages@v5
      - uses: actions/upload-pages-artifact@v3
        with:
          path: site

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
