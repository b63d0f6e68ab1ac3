"""Our learners beside Stable-Baselines3's SAC and sb3-contrib's CrossQ at the same network
sizes, and our env's steps/s from Python beside MuJoCo's Swimmer-v5, all in one run (issue 30
item 2, issue 27 item 3). Not in CI: torch is large.

    python3 -m venv .venv-sb3
    .venv-sb3/bin/pip install -r python/requirements-sb3.txt
    (cd python && maturin build --profile learning -i ../.venv-sb3/bin/python --out ../target/wheels)
    .venv-sb3/bin/pip install target/wheels/snakelab-*.whl
    cargo build --profile learning --example peer_crossq
    nice -n 19 .venv-sb3/bin/python bench/sb3_side_by_side.py all [--rounds 5] [--seeds 0,1,2,3,4]

`all` runs every measurement in its own process, one at a time, interleaved (round by round for
updates/s: each learner once per round, the order rotated; seed by seed for the Pendulum curves),
so that every learner sees the same machine load. It writes one JSON line per measurement to
`docs/results/sb3/*.jsonl` and prints the summary tables. The sizes are ours everywhere:
SAC (64, 64) actor and critics (the `browser` and `crawler` presets), CrossQ actor (64, 64) and
critics (256, 256) (its `browser` defaults; on the crawler branch crossq2's `crawler` preset).
Our SAC runs through the Python package's `Learner`; our CrossQ is not in the Python package
yet, so it runs natively (`examples/peer_crossq.rs`, which also runs our SAC natively, as a
check on what the Python path costs). torch runs one thread, as our learners do.
"""

import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results" / "sb3"
NATIVE = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "learning" / "examples" / "peer_crossq"

LEVEL = -200.0          # the Pendulum return counted to
EVAL_EVERY = 500        # steps between greedy evaluations
EVAL_EPISODES = 10      # greedy episodes per evaluation, seeded 1000, 1001, ...
# Steps before the updates/s window: past learning_starts (the crawler's 1000, Pendulum's 100).
WARM = {"crawler": 1020, "pendulum": 120}
WINDOW = 100            # steps in the updates/s window, one update each: short, since SB3's
                        # CrossQ makes a few updates per wall second on the loaded shared machine
# Rates are per second of this process's CPU time (one thread everywhere) as well as per wall
# second: on a machine shared with other builds at higher priority, wall time mostly measures
# the others; CPU time is what the learner costs.

SAC_HIDDEN = [64, 64]
CROSSQ_ACTOR, CROSSQ_CRITIC = [64, 64], [256, 256]

# (implementation, learner) measured for updates/s and for the Pendulum curve.
RATE_RUNS = [("sb3", "sac"), ("snakelab-python", "sac"), ("snakelab-native", "sac"),
             ("sb3", "crossq"), ("snakelab-native", "crossq")]
CURVE_RUNS = [("sb3", "sac"), ("snakelab-python", "sac"), ("sb3", "crossq"),
              ("snakelab-native", "crossq")]


def gym_env(env_name):
    import gymnasium as gym
    if env_name == "crawler":
        import snakelab  # noqa: F401  (registers snakelab/*)
        return gym.make("snakelab/Crawler-v0")
    return gym.make("Pendulum-v1")


def sb3_model(learner, env_name, env, seed):
    """SB3 SAC or sb3-contrib CrossQ with our preset's settings (sizes first)."""
    import torch
    torch.set_num_threads(1)
    crawler = dict(buffer_size=100_000, learning_starts=1000, gamma=0.98, n_steps=4)
    if learner == "sac":
        from stable_baselines3 import SAC
        kw = dict(learning_rate=1e-3, policy_kwargs=dict(net_arch=SAC_HIDDEN))
        if env_name == "crawler":
            kw.update(crawler, tau=0.02)
        return SAC("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **kw)
    from sb3_contrib import CrossQ
    kw = dict(policy_kwargs=dict(net_arch=dict(pi=CROSSQ_ACTOR, qf=CROSSQ_CRITIC)))
    if env_name == "crawler":
        kw.update(crawler)
    return CrossQ("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **kw)


def our_learner(env_name, seed):
    import snakelab
    preset = "crawler" if env_name == "crawler" else "browser"
    return snakelab.Learner("deep", json.dumps({"task": env_name, "preset": preset, "seed": seed}))


def greedy_return(model, env, episodes=EVAL_EPISODES):
    total = 0.0
    for i in range(episodes):
        obs, _ = env.reset(seed=1000 + i)
        done = False
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action)
            total += reward
            done = terminated or truncated
    return total / episodes


def sb3_rate(learner, env_name, seed):
    from stable_baselines3.common.callbacks import BaseCallback

    class Window(BaseCallback):
        def _on_step(self):
            if self.num_timesteps == WARM[env_name]:
                self.t0, self.c0 = time.perf_counter(), time.process_time()
                self.u0 = self.model._n_updates
            if self.num_timesteps == WARM[env_name] + WINDOW:
                self.t1, self.c1 = time.perf_counter(), time.process_time()
                self.u1 = self.model._n_updates
            return True

    model = sb3_model(learner, env_name, gym_env(env_name), seed)
    window = Window()
    model.learn(total_timesteps=WARM[env_name] + WINDOW, callback=window)
    # CrossQ counts critic and actor steps apart; `_n_updates` is its critic (gradient) steps.
    return window.u1 - window.u0, window.t1 - window.t0, window.c1 - window.c0


def python_rate(env_name, seed):
    learner = our_learner(env_name, seed)
    learner.train(WARM[env_name])
    started, cpu = time.perf_counter(), time.process_time()
    learner.train(WINDOW)
    # Past learning_starts every step is one update (train_freq 1, gradient_steps 1).
    return WINDOW, time.perf_counter() - started, time.process_time() - cpu


def sb3_curve(learner, seed, budget):
    from stable_baselines3.common.callbacks import BaseCallback
    eval_env = gym_env("pendulum")
    evals = []

    class Evaluate(BaseCallback):
        def _on_step(self):
            if self.num_timesteps % EVAL_EVERY == 0:
                evals.append((self.num_timesteps, round(greedy_return(self.model, eval_env), 1)))
                print("eval", evals[-1], file=sys.stderr, flush=True)  # progress, for a long run
                return evals[-1][1] < LEVEL
            return True

    model = sb3_model(learner, "pendulum", gym_env("pendulum"), seed)
    model.learn(total_timesteps=budget, callback=Evaluate())
    return evals


def python_curve(seed, budget):
    learner = our_learner("pendulum", seed)
    evals = []
    for steps in range(EVAL_EVERY, budget + 1, EVAL_EVERY):
        learner.train(EVAL_EVERY)
        evals.append((steps, round(learner.evaluate(EVAL_EPISODES, 1000), 1)))
        if evals[-1][1] >= LEVEL:
            break
    return evals


def one(args):
    """One measurement in this process; one JSON line on stdout."""
    started = time.perf_counter()
    if args.what == "rate":
        if args.impl == "sb3":
            updates, secs, cpu = sb3_rate(args.learner, args.env, args.seed)
        else:
            updates, secs, cpu = python_rate(args.env, args.seed)
        row = dict(updates=updates, seconds=round(secs, 3), cpu_seconds=round(cpu, 3),
                   updates_per_s=round(updates / secs, 1), updates_per_cpu_s=round(updates / cpu, 1))
    else:
        evals = (sb3_curve(args.learner, args.seed, args.budget) if args.impl == "sb3"
                 else python_curve(args.seed, args.budget))
        reached = next((s for s, r in evals if r >= LEVEL), None)
        row = dict(budget=args.budget, steps_to_level=reached, evals=evals)
    row = dict(impl=args.impl, learner=args.learner, env=args.env, seed=args.seed, **row,
               wall_s=round(time.perf_counter() - started, 1),
               date=time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
               load=round(os.getloadavg()[0], 1))
    print(json.dumps(row), flush=True)


def spawn(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    lines = [line for line in out.stdout.splitlines() if line.startswith("{")]
    if out.returncode != 0 or not lines:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed:\n{out.stderr[-2000:]}")
    return json.loads(lines[-1])


def measure(impl, learner, what, env, seed, budget):
    if impl == "snakelab-native":
        if what == "rate":
            cmd = [NATIVE, "rate", env, learner, seed, WARM[env], WINDOW]
        else:
            cmd = [NATIVE, "curve", learner, seed, budget]
    else:
        cmd = [sys.executable, __file__, "one", what, impl, learner, env, seed, "--budget", budget]
    row = spawn([str(c) for c in cmd])
    row["impl"] = impl
    return row


def median_ci(values, resamples=2000, seed=0):
    """The median and its 95 % percentile-bootstrap interval (seeded, so reproducible)."""
    rng = random.Random(seed)
    meds = sorted(statistics.median(rng.choices(values, k=len(values))) for _ in range(resamples))
    return statistics.median(values), meds[int(0.025 * resamples)], meds[int(0.975 * resamples) - 1]


def summarise(rows, key, group):
    table = {}
    for row in rows:
        table.setdefault(tuple(row[g] for g in group), []).append(row[key])
    return table


def run_all(args):  # noqa: C901  (one loop per part, in the order they run)
    RESULTS.mkdir(parents=True, exist_ok=True)
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    print(f"# {stamp}, load {os.getloadavg()[0]:.1f}", flush=True)
    if "envs" in args.parts:
        row = spawn([sys.executable, str(Path(__file__).parent / "sb3_envs.py"), str(args.env_steps)])
        row.update(date=stamp, load=round(os.getloadavg()[0], 1))
        print(json.dumps(row), flush=True)
        with open(RESULTS / "envs.jsonl", "a") as f:
            f.write(json.dumps(row) + "\n")
    if "rate" in args.parts:
        rows = []
        for r in range(args.rounds):
            order = RATE_RUNS[r % len(RATE_RUNS):] + RATE_RUNS[:r % len(RATE_RUNS)]
            for env in args.rate_envs:
                for impl, learner in order:
                    row = measure(impl, learner, "rate", env, r, args.budget)
                    row.update(round=r, date=stamp, load=round(os.getloadavg()[0], 1))
                    rows.append(row)
                    print(json.dumps(row), flush=True)
        with open(RESULTS / "rate.jsonl", "a") as f:
            f.writelines(json.dumps(row) + "\n" for row in rows)
    if "curve" in args.parts:
        rows = []
        for seed in args.seeds:
            for impl, learner in args.curve_runs:
                row = measure(impl, learner, "curve", "pendulum", seed, args.budget)
                row.update(date=stamp, load=round(os.getloadavg()[0], 1))
                rows.append(row)
                print(json.dumps(row), flush=True)
        with open(RESULTS / "curve.jsonl", "a") as f:
            f.writelines(json.dumps(row) + "\n" for row in rows)
    summary()


def read(name):
    path = RESULTS / name
    return [json.loads(line) for line in path.read_text().splitlines()] if path.exists() else []


def summary():
    """The tables of everything measured so far (`docs/results/sb3/*.jsonl`)."""
    for row in read("envs.jsonl"):
        print(json.dumps(row))
    rows = read("rate.jsonl")
    if rows:
        print("\n| env | implementation | learner | updates per CPU second: median [95 % bootstrap "
              "CI] (min–max) | per wall second: median (min–max) | n |")
        print("|---|---|---|---|---|---:|")
        table = summarise(rows, "updates_per_cpu_s", ("env", "impl", "learner"))
        walls = summarise(rows, "updates_per_s", ("env", "impl", "learner"))
        for (env, impl, learner), vals in sorted(table.items()):
            med, lo, hi = median_ci(vals)
            wall = walls[(env, impl, learner)]
            print(f"| {env} | {impl} | {learner} | {med:,.0f} [{lo:,.0f}, {hi:,.0f}] "
                  f"({min(vals):,.0f}–{max(vals):,.0f}) | {statistics.median(wall):,.0f} "
                  f"({min(wall):,.0f}–{max(wall):,.0f}) | {len(vals)} |")
    rows = read("curve.jsonl")
    if rows:
        print(f"\n| implementation | learner | reached {LEVEL:.0f} | steps: median [95 % bootstrap CI] "
              "(min–max), of the runs that reached it | per seed (budget) |")
        print("|---|---|---:|---|---|")
        for (impl, learner), got_rows in sorted(group_rows(rows).items()):
            vals = [r["steps_to_level"] for r in got_rows]
            got = [v for v in vals if v is not None]
            per_seed = ", ".join(f"{r['seed']}: " + ("–" if r["steps_to_level"] is None
                                 else f"{r['steps_to_level']:,}") + f" ({r['budget']:,})"
                                 for r in got_rows)
            stats = "–"
            if got:
                med, lo, hi = median_ci(got)
                stats = f"{med:,.0f} [{lo:,.0f}, {hi:,.0f}] ({min(got):,}–{max(got):,})"
            print(f"| {impl} | {learner} | {len(got)} of {len(vals)} | {stats} | {per_seed} |")


def group_rows(rows):
    table = {}
    for row in rows:
        table.setdefault((row["impl"], row["learner"]), []).append(row)
    return table


def main():
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("one", help="one measurement in this process")
    p.add_argument("what", choices=["rate", "curve"])
    p.add_argument("impl", choices=["sb3", "snakelab-python"])
    p.add_argument("learner", choices=["sac", "crossq"])
    p.add_argument("env", choices=["crawler", "pendulum"])
    p.add_argument("seed", type=int)
    p.add_argument("--budget", type=int, default=10_000)
    sub.add_parser("summary", help="the tables of docs/results/sb3/*.jsonl")
    p = sub.add_parser("all", help="every measurement, interleaved, one process each")
    p.add_argument("--parts", default="envs,rate,curve")
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--seeds", type=lambda s: [int(x) for x in s.split(",")], default=[0, 1, 2, 3, 4])
    p.add_argument("--budget", type=int, default=10_000, help="Pendulum curve step budget")
    p.add_argument("--env-steps", type=int, default=20_000)
    p.add_argument("--rate-envs", type=lambda s: s.split(","), default=["crawler", "pendulum"])
    p.add_argument("--curve-runs", type=lambda s: [tuple(r.split(":")) for r in s.split(",")],
                   default=CURVE_RUNS, help="implementation:learner pairs, e.g. sb3:crossq")
    args = parser.parse_args()
    if args.cmd == "one":
        one(args)
    elif args.cmd == "summary":
        summary()
    else:
        args.parts = args.parts.split(",")
        run_all(args)


if __name__ == "__main__":
    main()
