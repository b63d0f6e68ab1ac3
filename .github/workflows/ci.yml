# Runs the README's test command (scripts/test.sh, as .ci/run does) on every push to a branch and
# every pull request. In a Debian container, as root, because scripts/setup.sh installs Debian's
# chromium, shellcheck and the AVR toolchain with apt-get, as on the project's own machines.
name: CI

on:
  push:
    branches: ['**']
  pull_request:

permissions:
  contents: read

# A newer push to the same branch or pull request supersedes the run in progress.
concurrency:
  group: ci-${{ github.ref }}
  cancel-in-progress: true

jobs:
  test:
    runs-on: ubuntu-latest
    # The whole command takes 25-40 minutes on 2 cores once the caches are warm.
    timeout-minutes: 90
    container:
      image: debian:bookworm
      # Ray (the co-design and experiment tests) keeps its object store in /dev/shm.
      options: --shm-size=2g
    env:
      CARGO_TERM_COLOR: always
    steps:
      - name: Debian packages the steps below need (setup.sh installs the rest)
        run: |
          apt-get update -qq
          apt-get install -y -qq --no-install-recommends ca-certificates curl git build-essential \
            python3 python3-venv zip >/dev/null
      - uses: actions/checkout@v4
      - uses: actions/setup-node@v4
        with:
          node-version: 20
          cache: npm
      - uses: dtolnay/rust-toolchain@stable
        with:
          targets: wasm32-unknown-unknown
          components: rustfmt, clippy
      # Cargo's downloads, the wasm-bindgen CLI (6-11 minutes to build) and target/; a new
      # Cargo.lock starts from the newest cache of an older one.
      - uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/registry/index
            ~/.cargo/registry/cache
            ~/.cargo/git/db
            ~/.cargo/bin/wasm-bindgen*
            ~/.cargo/.crates.toml
            ~/.cargo/.crates2.json
            target
          key: cargo-${{ runner.os }}-${{ hashFiles('Cargo.lock', 'rust-toolchain.toml') }}
          restore-keys: cargo-${{ runner.os }}-
      # pip's downloads for .venv-py, .venv-onnx and the wheel test's fresh venv.
      - uses: actions/cache@v4
        with:
          path: ~/.cache/pip
          key: pip-${{ runner.os }}-${{ hashFiles('python/requirements.txt', 'scripts/onnx-venv.sh') }}
          restore-keys: pip-${{ runner.os }}-
      - name: The test command
        run: .ci/run
