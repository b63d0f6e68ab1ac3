"""Co-design on a local Ray cluster gives exactly the native run: the small schedule of
tests/determinism/codesign.rs equals its golden, resumed from saved results too, and a run
whose worker process is killed mid-job (Ray runs the task again) equals `run_to_end`. Ray is
pinned in python/requirements.txt, so a missing Ray fails; `SNAKELAB_SKIP_RAY=1` skips these
tests on purpose."""

import json
import os
import pathlib
import signal
import struct
import threading
import time

import pytest

if os.environ.get("SNAKELAB_SKIP_RAY") == "1":
    pytest.skip("SNAKELAB_SKIP_RAY=1: co-design on Ray is not tested", allow_module_level=True)

import ray  # noqa: E402

import snakelab.codesign  # noqa: E402
from snakelab import CodesignRun  # noqa: E402
from snakelab._core import run_job  # noqa: E402
from snakelab.codesign import JOB_RETRIES, TEST_CONFIG, main, run_on_ray  # noqa: E402

GOLDEN = pathlib.Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "codesign_fear_seed4.txt"


@pytest.fixture(scope="module", autouse=True)
def local_cluster():
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def fnv(text):
    h = 0xCBF29CE484222325
    for b in text.encode():
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def bits(x):
    return f"{struct.unpack('<Q', struct.pack('<d', x))[0]:016x}"


def golden_text(run):
    """The run in tests/determinism/codesign.rs's golden format."""
    lines = []
    for r in json.loads(run.designs()):
        design = " ".join(bits(x) for x in r["design"])
        returns = " ".join(bits(x) for x in r["returns"])
        lines.append(f"design {r['index']} {r['kind'].capitalize()} {design} returns {returns}")
    nets = run.population_nets()
    lines.append(f"population {len(nets.encode())} bytes fnv {fnv(nets):016x}")
    lines.append(f"surrogate {bits(run.surrogate([0.05] * 8))}")
    return "\n".join(lines) + "\n"


def test_ray_run_equals_native_golden():
    run = run_on_ray(TEST_CONFIG)
    assert golden_text(run) == GOLDEN.read_text()


def test_native_run_to_end_equals_golden_too():
    run = CodesignRun(json.dumps(TEST_CONFIG))
    run.run_to_end(2)
    assert golden_text(run) == GOLDEN.read_text()


def test_crossq_on_ray_equals_the_native_crossq_run():
    config = {k: v for k, v in TEST_CONFIG.items() if k != "sac"}
    config.update(learner="crossq", crossq={"actor_hidden": [16, 16], "critic_hidden": [16, 16],
                                             "batch_size": 16, "learning_starts": 10})
    native = CodesignRun(json.dumps(config))
    native.run_to_end(2)
    on_ray = run_on_ray(config)
    assert golden_text(on_ray) == golden_text(native)
    # CrossQ's population networks (no target networks), not SAC's.
    nets = json.loads(native.population_nets())
    assert "targets" not in nets and len(nets["critics"]) == 2
    assert golden_text(native) != GOLDEN.read_text()


def test_resumes_from_saved_results(tmp_path):
    first = run_on_ray(TEST_CONFIG, tmp_path)
    saved = sorted((tmp_path / "results").glob("job-*.json.gz"))
    assert len(saved) == first.total_designs() == 6
    # An interruption after four results: the last round is missing.
    for path in saved[4:]:
        path.unlink()
    log = []
    resumed = run_on_ray(TEST_CONFIG, tmp_path, log=log.append)
    assert len(log) == 2  # only the missing jobs ran
    assert golden_text(resumed) == GOLDEN.read_text()
    # A folder of another run is refused, not mixed in.
    with pytest.raises(ValueError, match="out:"):
        run_on_ray(dict(TEST_CONFIG, seed=5), tmp_path)


def test_command_line_runs_and_resumes(tmp_path, capsys):
    assert main(["--seeds", "4", "--config", "test", "--out", str(tmp_path)]) == 0
    report = json.loads((tmp_path / "seed-4" / "report.json").read_text())
    assert len(report["designs"]) == 6
    assert main(["--seeds", "4", "--config", "test", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.count(" done (") == 6  # the first run's six jobs; the second reused them all
    assert out.count("seed 4: 6 designs") == 2


def design_job_pids():
    """Ray worker processes running a design job (Ray titles them `ray::run_design_job`)."""
    pids = []
    for entry in pathlib.Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                cmdline = (entry / "cmdline").read_bytes()
            except OSError:
                continue
            if cmdline.startswith(b"ray::run_design_job"):
                pids.append(int(entry.name))
    return pids


def gated_job(gate):
    """A remote job like snakelab.codesign's (same name, so `ray::run_design_job`) that waits
    until the file `gate` exists before it runs: a job the test can catch running, for sure."""

    @ray.remote(max_retries=JOB_RETRIES)
    def run_design_job(spec):
        while not gate.exists():
            time.sleep(0.01)
        return run_job(spec)

    return lambda: run_design_job


def test_killed_worker_is_retried_and_the_run_is_unchanged(tmp_path, monkeypatch):
    gate = tmp_path / "go"
    monkeypatch.setattr(snakelab.codesign, "_remote_job", gated_job(gate))
    outcome = {}
    worker = threading.Thread(target=lambda: outcome.update(run=run_on_ray(TEST_CONFIG)))
    worker.start()
    # Every job waits at the gate, so the first one seen is running its job: kill it, then open
    # the gate (its retry and the others then run).
    deadline = time.time() + 120
    while not design_job_pids() and time.time() < deadline and worker.is_alive():
        time.sleep(0.05)
    pids = design_job_pids()
    assert pids, "no design job started"
    os.kill(pids[0], signal.SIGKILL)
    gate.touch()
    worker.join(timeout=600)
    assert "run" in outcome, "the Ray run did not finish"
    assert golden_text(outcome["run"]) == GOLDEN.read_text()
