#!/usr/bin/env bash
# Installs onnxruntime (PyPI, pinned) into .venv-onnx for the ONNX export check
# (tests/export_onnx.rs, scripts/onnx_check.py); kept between runs, redone only when a pinned
# version is missing. Prints the venv's python.
set -euo pipefail
cd "$(dirname "$0")/.."
ONNXRUNTIME_VERSION=1.31.1
NUMPY_VERSION=2.4.6
PY=.venv-onnx/bin/python
if ! "$PY" -c "import onnxruntime, numpy, sys; sys.exit(onnxruntime.__version__ != '$ONNXRUNTIME_VERSION' or numpy.__version__ != '$NUMPY_VERSION')" 2>/dev/null; then
  echo "setup: installing onnxruntime $ONNXRUNTIME_VERSION into .venv-onnx" >&2
  python3 -m venv .venv-onnx
  "$PY" -m pip install --quiet --disable-pip-version-check "onnxruntime==$ONNXRUNTIME_VERSION" "numpy==$NUMPY_VERSION" >&2
fi
echo "$PWD/$PY"
