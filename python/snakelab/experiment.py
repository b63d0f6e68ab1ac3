"""Experiments: one lab's config trained on several seeds (and optionally one setting swept over
a few values), summarised by the crate's own statistics (mean, median and interquartile mean
with seeded 95 % stratified bootstrap intervals, finals, steps to a threshold, a sweep's
settings compared by the interval of their difference and a permutation test's p).

    from snakelab import Experiment

    experiment = Experiment("maze", {"max_steps": 400}, seeds=[1, 2, 3], metric="steps")
    experiment.advance(5_000)          # the runs on native threads, the GIL released
    summary = experiment.summary()     # a dict: the same numbers as the npm package's

`run_on_ray` trains the same experiment with one Ray task per run and summarises their records
in the driver, by the same Rust function: the same summary, number for number.
"""

import json
import numbers

from . import _core
from .errors import ArgumentError


def _config(lab, config, seeds, options):
    """The Rust `ExperimentConfig` as JSON: `lab`, its `config`, the `seeds` and the rest of
    its fields (`sweep`, `metric`, `final_records`, `threshold`, `resamples`, `permutations`,
    `curve_every`, `seed`) as keyword arguments."""
    if not isinstance(lab, str):
        raise ArgumentError(f"lab: must be a lab's name, got {type(lab).__name__}", "argument", "lab")
    if config is not None and not isinstance(config, dict):
        raise ArgumentError(
            f"config: must be a dict of the lab's settings, got {type(config).__name__}",
            "argument",
            "config",
        )
    if isinstance(seeds, (str, bytes)) or not hasattr(seeds, "__iter__"):
        raise ArgumentError(f"seeds: must be a list of seeds, got {type(seeds).__name__}", "argument", "seeds")
    full = {"lab": lab, "config": config if config is not None else {}, "seeds": list(seeds), **options}
    try:
        return json.dumps(full, allow_nan=False)
    except (TypeError, ValueError) as e:
        raise ArgumentError(f"config: does not convert to JSON: {e}", "argument", "config") from None


#: Most steps one `advance` takes (the integers JS numbers hold exactly, as in the npm package).
MAX_STEPS = 2**53 - 1


def _steps(steps):
    if isinstance(steps, bool) or not isinstance(steps, numbers.Integral) or not 0 <= steps <= MAX_STEPS:
        raise ArgumentError(f"steps: must be an integer in [0, 2^53 - 1], got {steps!r}", "argument", "steps")
    return int(steps)


def _run_dict(run):
    setting, seed, steps, fields, first, values = run
    return {"setting": setting, "seed": seed, "steps": steps, "fields": fields, "first": first, "values": values}


def _run_tuple(run):
    return (run["setting"], run["seed"], run["steps"], run["fields"], run["first"], run["values"])


class Experiment:
    """Seeds × settings runs of `lab` (`"maze"`, `"light-snake"`, `"deep"`, `"snake-game"`) on
    its `config` (a dict, without `seed`): `seeds` one run each; the other keyword arguments are
    the Rust `ExperimentConfig`'s fields. `threads` (default: the machine's cores) spreads the
    runs; the numbers do not depend on it. Raises `ConfigError` naming a bad field."""

    def __init__(self, lab, config=None, *, seeds, threads=None, **options):
        self._inner = _core.Experiment(_config(lab, config, seeds, options))
        if threads is not None:
            if isinstance(threads, bool) or not isinstance(threads, numbers.Integral) or threads < 1:
                raise ArgumentError(f"threads: must be an integer of 1 or more, got {threads!r}", "argument", "threads")
            self._inner.set_threads(int(threads))

    def advance(self, steps):
        """Trains every run `steps` more learner steps (the runs on native threads)."""
        self._inner.advance(_steps(steps))

    @property
    def steps(self):
        """Learner steps every run has taken."""
        return self._inner.steps()

    @property
    def run_count(self):
        """Runs: seeds × settings."""
        return self._inner.run_count()

    def summary(self):
        """The statistics of the runs as they stand, as a dict (the Rust `ExperimentSummary`)."""
        return json.loads(self._inner.summary())

    def history_csv(self):
        """Every kept record of every run as CSV: `setting,value,seed,<record>,<fields...>`."""
        return self._inner.history_csv()

    def recorded(self):
        """Every run's records as `summarize_runs` reads them: dicts of `setting`, `seed`,
        `steps`, `fields`, `first`, `values`."""
        return [_run_dict(run) for run in self._inner.recorded()]


def summarize_runs(lab, config=None, *, seeds, runs, **options):
    """What `Experiment(lab, config, seeds=seeds, **options).summary()` gives for runs trained
    elsewhere: `runs` holds one record dict per seed per setting (as `Experiment.recorded`
    gives them), in any order."""
    plan = _core.ExperimentPlan(_config(lab, config, seeds, options))
    try:
        return json.loads(plan.summarise([_run_tuple(run) for run in runs]))
    except (KeyError, TypeError, OverflowError) as e:
        # A run that is not such a dict, or whose numbers are not numbers (pyo3's TypeError).
        raise ArgumentError(f"runs: each run must be a dict of setting, seed, steps, fields, first, values ({e})",
                            "argument", "runs") from None


def _remote_run():
    import ray

    @ray.remote
    def run_experiment_run(config, setting, advance):
        """One run: a one-seed experiment of the setting's own lab config, trained by the same
        `advance` calls; its records, labelled with its setting."""
        experiment = _core.Experiment(config)
        experiment.set_threads(1)
        for steps in advance:
            experiment.advance(steps)
        (_, seed, steps, fields, first, values), = experiment.recorded()
        return (setting, seed, steps, fields, first, values)

    return run_experiment_run


def run_on_ray(lab, config=None, *, seeds, advance, **options):
    """The experiment trained on the Ray cluster `ray.init` connected to, one task per run (a
    one-seed experiment of its setting's config, trained by the `advance` calls, a list of step
    counts), and its summary (a dict) computed in the driver from the tasks' records: equal to
    `Experiment(...)` advanced by the same calls."""
    import ray

    full = _config(lab, config, seeds, options)
    plan = _core.ExperimentPlan(full)
    advance = [_steps(steps) for steps in advance]
    remote = _remote_run()
    checked = json.loads(plan.config())
    tasks = []
    for setting, setting_config in enumerate(plan.setting_configs()):
        for seed in checked["seeds"]:
            one = dict(checked, config=json.loads(setting_config), seeds=[seed], sweep=None)
            tasks.append(remote.remote(json.dumps(one), setting, advance))
    return json.loads(plan.summarise(ray.get(tasks)))
