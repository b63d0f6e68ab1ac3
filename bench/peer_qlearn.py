"""Runs the shared CPython Q-learning peer (shared/peers/qlearn.py, maze repaired at (13,11))
and prints its median plain-Python updates/s as one JSON line for bench/report.mjs."""
import json, pathlib, re, statistics, subprocess, sys

peer = pathlib.Path(__file__).resolve().parents[2] / "shared" / "peers" / "qlearn.py"
out = subprocess.run([sys.executable, str(peer), "13,11"], check=True, capture_output=True, text=True).stdout
rates = [float(m) for m in re.findall(r"'impl': 'python'.*?'upd_per_s': ([0-9.e+]+)", out) if m]
print(json.dumps({"bench": "maze q-learning updates/s", "target": "peer", "value": round(statistics.median(rates[:3]))}))
