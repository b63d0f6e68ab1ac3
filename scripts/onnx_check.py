"""Runs snakelab's ONNX exports in onnxruntime and compares them with Rust's outputs.

Usage: onnx_check.py DIR, where DIR holds manifest.json (written by tests/export_onnx.rs) and,
per policy, NAME.onnx, NAME.obs (float32 observations) and NAME.out (Rust's float32 outputs:
the scaled action for SAC, the Q-values for DQN). Exits non-zero on any mismatch.
"""
import json
import sys
from pathlib import Path

import numpy as np
import onnxruntime as ort

TOLERANCE = 1e-5


def check(directory: Path, case: dict) -> str:
    name, n = case["name"], case["count"]
    obs = np.fromfile(directory / f"{name}.obs", dtype="<f4").reshape(n, case["inputs"])
    rust = np.fromfile(directory / f"{name}.out", dtype="<f4").reshape(n, case["outputs"])
    session = ort.InferenceSession(str(directory / f"{name}.onnx"), providers=["CPUExecutionProvider"])
    inputs = [i.name for i in session.get_inputs()]
    outputs = [o.name for o in session.get_outputs()]
    assert inputs == ["observation"], f"{name}: inputs {inputs}"
    if case["head"] == "argmax":
        assert outputs == ["q_values", "action"], f"{name}: outputs {outputs}"
        q, action = session.run(None, {"observation": obs})
        values = q
        top2 = np.sort(rust, axis=1)[:, -2:]
        clear = (top2[:, 1] - top2[:, 0]) > TOLERANCE * np.maximum(1.0, np.abs(top2[:, 1]))
        wrong = np.flatnonzero(clear & (action != np.argmax(rust, axis=1)))
        if wrong.size:
            raise AssertionError(f"{name}: greedy action differs on observations {wrong[:10]}")
    else:
        assert outputs == ["action"], f"{name}: outputs {outputs}"
        (values,) = session.run(None, {"observation": obs})
    error = np.abs(values - rust)
    bound = TOLERANCE * np.maximum(1.0, np.abs(rust))
    if (error > bound).any():
        k = int(np.argmax(error - bound))
        raise AssertionError(f"{name}: observation {k}: onnxruntime {values[k]} vs Rust {rust[k]}")
    return f"{name}: {n} observations, max |onnxruntime - Rust| = {error.max():.2e}"


def main() -> None:
    directory = Path(sys.argv[1])
    manifest = json.loads((directory / "manifest.json").read_text())
    print(f"onnxruntime {ort.__version__}")
    for case in manifest:
        print(check(directory, case))


if __name__ == "__main__":
    main()
