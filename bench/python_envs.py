"""The Python package's benchmarks in one run (not in CI): environment steps per second from
Python for the crawler and the serpent, one env and vectorised, beside Gymnasium's MuJoCo
Swimmer-v5 when `mujoco` is installed; and co-design designs per hour on a local Ray cluster
against native threads, for the same schedule.

    scripts/setup.sh python && (cd python && VIRTUAL_ENV=$PWD/../.venv-py ../.venv-py/bin/maturin develop --profile learning)
    .venv-py/bin/pip install -r python/requirements-bench.txt   # MuJoCo's Swimmer-v5, to compare with
    .venv-py/bin/python bench/python_envs.py [--steps 20000] [--designs-episodes 3]
"""

import argparse
import json
import time

import gymnasium as gym
import numpy as np

import snakelab
from snakelab.codesign import config_for, run_on_ray

VEC_COPIES = 16


def single_steps_per_second(make, steps):
    env = make()
    env.reset(seed=0)
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(1000)]
    started = time.perf_counter()
    for i in range(steps):
        _, _, terminated, truncated, _ = env.step(actions[i % 1000])
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - started)


def vector_steps_per_second(env_id, steps):
    envs = snakelab.SnakelabVecEnv(env_id, VEC_COPIES)
    envs.reset(seed=0)
    envs.action_space.seed(0)
    actions = [envs.action_space.sample() for _ in range(100)]
    calls = max(1, steps // VEC_COPIES)
    started = time.perf_counter()
    for i in range(calls):
        envs.step(actions[i % 100])
    return calls * VEC_COPIES / (time.perf_counter() - started)


def designs_per_hour(config, threads):
    import ray

    started = time.perf_counter()
    native = snakelab.CodesignRun(json.dumps(config))
    native.run_to_end(threads)
    native_s = time.perf_counter() - started
    ray.init(address="local", num_cpus=threads, include_dashboard=False, log_to_driver=False)
    try:
        started = time.perf_counter()
        on_ray = run_on_ray(config)
        ray_s = time.perf_counter() - started
    finally:
        ray.shutdown()
    assert on_ray.designs() == native.designs(), "the Ray run differs from the native one"
    n = native.total_designs()
    return n, native_s, ray_s


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--designs-episodes", type=int, default=3,
                        help="episodes per design of the paper-sized co-design schedule measured")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--envs-only", action="store_true", help="skip the co-design figures")
    args = parser.parse_args()

    rows = []
    for env_id in ["snakelab/Crawler-v0", "snakelab/Serpent-v0"]:
        rows.append((f"{env_id} (one env)",
                     single_steps_per_second(lambda: gym.make(env_id), args.steps)))
        rows.append((f"{env_id} (vectorised, {VEC_COPIES} copies)",
                     vector_steps_per_second(env_id, args.steps)))
    try:
        rows.append(("Gymnasium MuJoCo Swimmer-v5 (one env)",
                     single_steps_per_second(lambda: gym.make("Swimmer-v5"), args.steps)))
    except ImportError as e:  # python/requirements-bench.txt installs mujoco and imageio
        rows.append((f"Gymnasium MuJoCo Swimmer-v5: not installed ({e})", float("nan")))
    for name, rate in rows:
        print(f"python env steps/s  {name:55s} {rate:12,.0f}")
    if args.envs_only:
        return

    # The paper's networks and episode length, 2 + 2 designs of a few episodes each.
    config = dict(config_for("paper", 0), initial_designs=2, designs=2,
                  episodes=args.designs_episodes)
    n, native_s, ray_s = designs_per_hour(config, args.threads)
    per_episode_native = native_s / (n * args.designs_episodes)
    print(f"codesign  {n} paper-sized designs x {args.designs_episodes} episodes on "
          f"{args.threads} CPUs: native threads {native_s:.1f} s ({3600 * n / native_s:.0f} "
          f"designs/h), local Ray {ray_s:.1f} s ({3600 * n / ray_s:.0f} designs/h)")
    print(f"codesign  paper-scale estimate (300 episodes a design, 60 designs, native): "
          f"{per_episode_native * 300:.0f} s a design, "
          f"{per_episode_native * 300 * 60 / 3600:.1f} h a repetition on {args.threads} CPUs")


if __name__ == "__main__":
    main()
