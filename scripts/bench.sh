#!/usr/bin/env bash
# Runs every benchmark natively and in wasm (node) in one go and prints one table with ratios.
# With --peers it also runs the Python peers measured on this machine (a small venv with numpy
# for the CPython Q-learning peer; SB3 and PyTorch through shared/peers/run.sh, whose first run
# installs torch, ~3 GB; PEERS_DIR says where it is; not in CI).
#   scripts/bench.sh [--peers]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
# pkg/ for the page benchmarks, pkg-bench/ (with the `bench` feature's handles) for the rest.
scripts/build-pkg.sh >/dev/null
SNAKELAB_FEATURES=bench scripts/build-pkg.sh >/dev/null
out=$(mktemp)
for example in examples/bench_*.rs; do
  name=$(basename "$example" .rs)
  cargo run --quiet --release --features bench --example "$name" | tee -a "$out"
done
for script in bench/*.mjs; do
  # The two readers of benchmark output, not benchmarks.
  case "$(basename "$script")" in report.mjs|peer_lines.mjs) continue ;; esac
  # The browser figures need Debian's chromium (scripts/setup.sh browser installs it).
  case "$(basename "$script")" in chromium*.mjs) [ -x /usr/bin/chromium ] || continue ;; esac
  node "$script" | tee -a "$out"
done
if [ "${1:-}" = --peers ]; then
  venv=${PEERS_QLEARN_VENV:-$HOME/.cache/snakelab-qlearn-venv}
  [ -x "$venv/bin/python" ] || { python3 -m venv "$venv" && "$venv/bin/pip" install -q numpy; }
  "$venv/bin/python" bench/peer_qlearn.py | tee -a "$out"
  peers=${PEERS_DIR:-../shared/peers}
  if [ -x "$peers/run.sh" ]; then
    { "$peers/run.sh" sac; "$peers/run.sh" torch; } | node bench/peer_lines.mjs | tee -a "$out"
  else
    echo "bench: no $peers/run.sh: the SB3 and PyTorch peer columns stay empty" >&2
  fi
fi
echo
node bench/report.mjs < "$out"
