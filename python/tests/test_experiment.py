"""Experiments from Python: the shared experiment (tests/fixtures/experiment) gives, on native
threads and on a local Ray cluster (one task per run), the summary and history the native Rust
run wrote, number for number; the sweep's comparison is in the summary; bad input raises the
typed errors naming the field. `SNAKELAB_SKIP_RAY=1` skips the Ray test on purpose."""

import json
import os
import pathlib

import pytest

import snakelab
from snakelab import ArgumentError, ConfigError, Experiment, summarize_runs

FIXTURES = pathlib.Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "experiment"
SHARED = json.loads((FIXTURES / "config.json").read_text())
GOLDEN = json.loads((FIXTURES / "summary.json").read_text())


def shared_kwargs():
    config = dict(SHARED["experiment"])
    return config.pop("lab"), config.pop("config"), config


@pytest.mark.parametrize("threads", [1, 3])
def test_the_shared_experiment_gives_the_native_summary_and_history(threads):
    lab, config, options = shared_kwargs()
    experiment = Experiment(lab, config, threads=threads, **options)
    assert experiment.run_count == 6
    for steps in SHARED["advance"]:
        experiment.advance(steps)
    assert experiment.steps == 8000
    assert experiment.summary() == GOLDEN
    assert experiment.history_csv() == (FIXTURES / "history.csv").read_text()


def test_the_summary_compares_the_sweeps_settings():
    [comparison] = GOLDEN["comparisons"]
    assert [comparison["a_value"], comparison["b_value"]] == SHARED["experiment"]["sweep"]["values"]
    finals = [[r["final_value"] for r in s["runs"]] for s in GOLDEN["settings"]]
    mean = lambda v: sum(v) / len(v)  # noqa: E731
    c = comparison["finals"]
    assert c["difference"] == pytest.approx(mean(finals[0]) - mean(finals[1]), abs=1e-9)
    assert c["interval"]["low"] <= c["difference"] <= c["interval"]["high"]
    assert 0 < c["p"] <= 1


def test_summarize_runs_of_recorded_runs_equals_the_summary():
    experiment = Experiment("maze", {"max_steps": 200}, seeds=[4, 5, 6], metric="steps", resamples=50)
    experiment.advance(1500)
    runs = experiment.recorded()
    assert [(r["setting"], r["seed"]) for r in runs] == [(0, 4), (0, 5), (0, 6)]
    got = summarize_runs("maze", {"max_steps": 200}, seeds=[4, 5, 6], metric="steps", resamples=50,
                         runs=runs[::-1])
    assert got == experiment.summary()


@pytest.mark.skipif(os.environ.get("SNAKELAB_SKIP_RAY") == "1", reason="SNAKELAB_SKIP_RAY=1")
def test_the_shared_experiment_on_ray_gives_the_native_summary():
    import ray

    from snakelab.experiment import run_on_ray

    lab, config, options = shared_kwargs()
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        summary = run_on_ray(lab, config, advance=SHARED["advance"], **options)
    finally:
        ray.shutdown()
    assert summary == GOLDEN


def refused(error, call):
    with pytest.raises(error) as caught:
        call()
    return caught.value.kind, caught.value.field


def test_bad_experiments_are_refused_with_kind_and_field():
    maze = lambda **kw: lambda: Experiment("maze", {}, **{"seeds": [1, 2], **kw})  # noqa: E731
    assert refused(ConfigError, maze(seeds=[])) == ("config", "seeds")
    assert refused(ConfigError, maze(seeds=[1, 1])) == ("config", "seeds")
    assert refused(ConfigError, maze(seeds=[-1])) == ("config-format", "seeds[0]")
    assert refused(ConfigError, maze(metric="speed")) == ("config", "metric")
    assert refused(ConfigError, maze(sweep={"path": "learning.rate", "values": [1, 2]})) == ("config", "sweep.path")
    assert refused(ConfigError, maze(resamples=0)) == ("config", "resamples")
    assert refused(ConfigError, maze(colour="red")) == ("config-format", "colour")
    assert refused(ConfigError, lambda: Experiment("mace", seeds=[1])) == ("config-format", "lab")
    assert refused(ConfigError, lambda: Experiment("maze", {"learning": {"discount": 3}}, seeds=[1])) == (
        "config", "config.learning.discount")
    assert refused(ArgumentError, lambda: Experiment("maze", [1], seeds=[1])) == ("argument", "config")
    assert refused(ArgumentError, lambda: Experiment("maze", seeds=5)) == ("argument", "seeds")
    assert refused(ArgumentError, maze(threshold={"value": float("nan"), "goal": "at-most"})) == ("argument", "config")
    assert refused(ArgumentError, maze(threads=0)) == ("argument", "threads")
    experiment = maze()()
    for steps in (-1, 1.5, "many", True, 2**64):
        assert refused(ArgumentError, lambda: experiment.advance(steps)) == ("argument", "steps")
    experiment.advance(300)
    runs = experiment.recorded()

    def bad_runs(change):
        changed = [dict(r) for r in runs]
        return refused(snakelab.SnakelabError, lambda: summarize_runs("maze", {}, seeds=[1, 2], runs=change(changed)))

    assert bad_runs(lambda r: r[1:]) == ("config", "runs")
    assert bad_runs(lambda r: r + [r[0]]) == ("config", "runs[2].seed")
    assert bad_runs(lambda r: [dict(r[0], seed=9), r[1]]) == ("config", "runs[0].seed")
    assert bad_runs(lambda r: [dict(r[0], fields=["a"]), r[1]]) == ("config", "runs[0].fields")
    assert bad_runs(lambda r: [dict(r[0], values=r[0]["values"] + [1.0]), r[1]]) == ("config", "runs[0].values")
    assert bad_runs(lambda r: [{"seed": 1}, r[1]]) == ("argument", "runs")
    assert bad_runs(lambda r: [dict(r[0], values=["x"]), r[1]]) == ("argument", "runs")
    assert bad_runs(lambda r: [dict(r[0], seed=-1), r[1]]) == ("argument", "runs")
    # The experiment still works after every refusal.
    experiment.advance(10)
    assert experiment.steps == 310
