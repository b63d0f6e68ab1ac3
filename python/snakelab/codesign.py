"""Co-design sweeps on Ray: each round's design jobs run as Ray tasks, the coordinator stays in
the driver, and results are applied in job order, so a run equals the native
`CodesignRun::run_to_end(threads)` whatever the cluster. Every result is saved as it arrives
(`OUT/seed-N/results/job-XXXX.json.gz`); a run started again on the same folder takes the saved
results instead of running their jobs again.

    python -m snakelab.codesign --seeds 0,1 --config paper --out runs/paper

runs on the cluster `RAY_ADDRESS` names, or on a local one (`--num-cpus`).
"""

import argparse
import gzip
import json
import os
import pathlib
import sys
import time

from ._core import CodesignRun, run_job

#: The small schedule of tests/determinism/codesign.rs (its golden
#: tests/fixtures/codesign_fear_seed4.txt): seconds on one core.
TEST_CONFIG = {
    "seed": 4,
    "proposer": "fear",
    "initial_designs": 2,
    "designs": 4,
    "episodes": 2,
    "env": {"episode_steps": 25},
    "sac": {"hidden": [16, 16], "batch_size": 16, "learning_starts": 10},
    "pso": {"particles": 8, "iterations": 5},
}

#: A Ray task that dies with its worker (killed, out of memory, node lost) is run again.
JOB_RETRIES = 5


def config_for(name, seed=None):
    """The config `name` gives as a dict: `paper` (`CodesignConfig::paper()`), `paper-schedule`
    (`CodesignConfig::paper_schedule()`: the paper's schedule with the page's SAC), `default` (the
    browser schedule), `test` (TEST_CONFIG), or a path to a JSON file; `seed` replaces its seed."""
    if name in ("paper", "paper-schedule"):
        config = json.loads(CodesignRun.preset(name))
    elif name == "default":
        config = {}
    elif name == "test":
        config = dict(TEST_CONFIG)
    else:
        config = json.loads(pathlib.Path(name).read_text())
    if seed is not None:
        config["seed"] = int(seed)
    return config


class ResultStore:
    """One run's saved job results in a folder, each written whole (temporary file, then rename)
    so an interrupted write never leaves a half result. The folder is tied to the run's
    fingerprint: results of another run are refused, not mixed in."""

    def __init__(self, folder, run):
        self.folder = pathlib.Path(folder)
        self.results = self.folder / "results"
        self.results.mkdir(parents=True, exist_ok=True)
        marker = self.folder / "run.json"
        header = {"fingerprint": run.fingerprint(), "config": json.loads(run.config())}
        if marker.exists():
            saved = json.loads(marker.read_text())
            if saved.get("fingerprint") != run.fingerprint():
                raise ValueError(
                    f"out: {self.folder} holds run {saved.get('fingerprint')}, not this run's "
                    f"{run.fingerprint()}: use another folder"
                )
        else:
            self._write(marker, json.dumps(header, indent=1).encode())

    def _path(self, job_id):
        return self.results / f"job-{job_id:04d}.json.gz"

    @staticmethod
    def _write(path, data):
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_bytes(data)
        os.replace(tmp, path)

    def load(self, job_id):
        path = self._path(job_id)
        return gzip.decompress(path.read_bytes()).decode() if path.exists() else None

    def save(self, job_id, result):
        self._write(self._path(job_id), gzip.compress(result.encode(), compresslevel=1))

    def count(self):
        return len(list(self.results.glob("job-*.json.gz")))


def _remote_job():
    import ray

    @ray.remote(max_retries=JOB_RETRIES)
    def run_design_job(spec):
        return run_job(spec)

    return run_design_job


def _job_id(spec):
    return json.loads(spec)["id"]


def run_on_ray(config, out=None, log=None):
    """Runs the co-design `config` (a dict) to the end with its jobs as Ray tasks on the cluster
    `ray.init` connected to; saves and reuses results in `out` when given. Returns the
    finished `CodesignRun`."""
    import ray

    run = CodesignRun(json.dumps(config))
    store = ResultStore(out, run) if out is not None else None
    remote = _remote_job()
    started, ran, reused = time.time(), 0, 0
    while True:
        specs = run.next_jobs()
        if not specs:
            break
        pending = {}
        for spec in specs:
            job_id = _job_id(spec)
            saved = store.load(job_id) if store else None
            if saved is not None:
                run.submit(saved)
                reused += 1
            else:
                pending[remote.remote(spec)] = job_id
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            job_id = pending.pop(done[0])
            result = ray.get(done[0])
            if store:
                store.save(job_id, result)
            run.submit(result)
            ran += 1
            if log:
                elapsed = time.time() - started
                log(f"design {job_id + 1}/{run.total_designs()} done ({ran} run, {reused} "
                    f"reused, {elapsed:.0f} s)")
    run.finish()
    if store:
        (store.folder / "report.json").write_text(run.report())
    return run


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m snakelab.codesign", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("--seeds", default="0", help="comma-separated seeds, e.g. 0,1,2,3,4")
    parser.add_argument("--config", default="paper", help="paper, paper-schedule, default, test or a JSON file")
    parser.add_argument("--out", required=True, help="folder for results (resumes from it)")
    parser.add_argument("--num-cpus", type=int, default=None,
                        help="CPUs of a local cluster (ignored with RAY_ADDRESS)")
    args = parser.parse_args(argv)
    import ray

    if ray.is_initialized():
        pass  # a caller (a test, a notebook) already chose the cluster
    elif os.environ.get("RAY_ADDRESS"):
        ray.init()
    else:
        # "local": a new cluster of its own, never one a stale address file points to
        ray.init(address="local", num_cpus=args.num_cpus)
    for seed in [int(s) for s in args.seeds.split(",") if s.strip()]:
        out = pathlib.Path(args.out) / f"seed-{seed}"
        started = time.time()
        run = run_on_ray(config_for(args.config, seed), out, log=lambda m: print(m, flush=True))
        summary = json.loads(run.report()).get("summary", {})
        print(f"seed {seed}: {run.total_designs()} designs in {time.time() - started:.0f} s; "
              f"summary {json.dumps(summary)}; report in {out / 'report.json'}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
