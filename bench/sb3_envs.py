"""Our crawler from Python beside MuJoCo's Swimmer-v5, in one process, interleaved (three
repetitions each, random actions drawn beforehand), and what `gymnasium.vector` makes of our
envs: `SyncVectorEnv` over `gymnasium.make`, the package's own vector entry point, the autoreset
mode each declares and whether the step after an episode's end behaves as that mode says
(exits non-zero if not; a SAME_STEP `SyncVectorEnv` is run as the check's control, which fails it).
Prints one JSON line. Part of `bench/sb3_side_by_side.py all`; alone:

    nice -n 19 .venv-sb3/bin/python bench/sb3_envs.py [STEPS]
"""

import json
import statistics
import sys
import time

import gymnasium as gym
import numpy as np

import snakelab  # noqa: F401  (registers snakelab/*)

CRAWLER = "snakelab/Crawler-v0"
COPIES = 8


def steps_per_second(env, steps, rep):
    env.reset(seed=rep)
    env.action_space.seed(rep)
    actions = [env.action_space.sample() for _ in range(1000)]
    started = time.perf_counter()
    for i in range(steps):
        _, _, terminated, truncated, _ = env.step(actions[i % 1000])
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - started)


def vector_steps_per_second(envs, steps):
    envs.reset(seed=0)
    envs.action_space.seed(0)
    actions = [envs.action_space.sample() for _ in range(100)]
    calls = max(1, steps // envs.num_envs)
    started = time.perf_counter()
    for i in range(calls):
        envs.step(actions[i % 100])
    return calls * envs.num_envs / (time.perf_counter() - started)


def next_step_autoreset(envs):
    """Steps every copy past its first episode's end (the crawler's 200-step limit): under
    NEXT_STEP the step after the end returns the reset observation, reward 0, no flags."""
    first, _ = envs.reset(seed=0)
    # A moving action, so that a real step after the end (SAME_STEP's) earns a reward and moves.
    action = (0.8 * envs.action_space.high).astype(envs.action_space.dtype)
    ended_at = None
    for t in range(1, 1000):
        obs, reward, terminated, truncated, _ = envs.step(action)
        if ended_at is None and (terminated | truncated).all():
            ended_at = t
        elif ended_at is not None:
            return dict(episode_end_step=ended_at, next_reward=float(np.abs(reward).max()),
                        next_flags=bool((terminated | truncated).any()),
                        next_obs_is_reset=bool(np.array_equal(obs, first)),
                        behaves_as_next_step=bool(np.abs(reward).max() == 0.0
                                                  and not (terminated | truncated).any()
                                                  and np.array_equal(obs, first)))
    return dict(episode_end_step=None)


def main():
    steps = int(sys.argv[1]) if len(sys.argv) > 1 else 20_000
    crawler, swimmer = gym.make(CRAWLER), gym.make("Swimmer-v5")
    rates = {"crawler": [], "swimmer": []}
    for rep in range(3):
        rates["crawler"].append(steps_per_second(crawler, steps, rep))
        rates["swimmer"].append(steps_per_second(swimmer, steps, rep))
    sync = gym.vector.SyncVectorEnv([lambda: gym.make(CRAWLER) for _ in range(COPIES)])
    ours = gym.make_vec(CRAWLER, num_envs=COPIES, vectorization_mode="vector_entry_point")
    swim = gym.vector.SyncVectorEnv([lambda: gym.make("Swimmer-v5") for _ in range(COPIES)])
    row = dict(
        steps=steps,
        crawler_steps_per_s=[round(r) for r in rates["crawler"]],
        swimmer_steps_per_s=[round(r) for r in rates["swimmer"]],
        crawler_median=round(statistics.median(rates["crawler"])),
        swimmer_median=round(statistics.median(rates["swimmer"])),
        vector_copies=COPIES,
        crawler_sync_vector_steps_per_s=round(vector_steps_per_second(sync, steps)),
        crawler_vector_entry_point_steps_per_s=round(vector_steps_per_second(ours, steps)),
        swimmer_sync_vector_steps_per_s=round(vector_steps_per_second(swim, steps)),
        single_env_metadata_autoreset=str(crawler.metadata.get("autoreset_mode")),
        sync_vector_autoreset=str(sync.metadata.get("autoreset_mode")),
        vector_entry_point_class=type(ours.unwrapped if hasattr(ours, "unwrapped") else ours).__name__,
        vector_entry_point_autoreset=str(ours.metadata.get("autoreset_mode")),
        sync_autoreset_check=next_step_autoreset(sync),
        # The check's control: a SAME_STEP vector env must fail it, or the check cannot fail.
        same_step_control=next_step_autoreset(gym.vector.SyncVectorEnv(
            [lambda: gym.make(CRAWLER) for _ in range(2)],
            autoreset_mode=gym.vector.AutoresetMode.SAME_STEP)),
        vector_entry_point_autoreset_check=next_step_autoreset(ours),
        versions=dict(gymnasium=gym.__version__, mujoco=__import__("mujoco").__version__),
    )
    print(json.dumps(row), flush=True)
    for check in ("sync_autoreset_check", "vector_entry_point_autoreset_check"):
        if not row[check].get("behaves_as_next_step"):
            raise SystemExit(f"{check}: the step after an episode's end is not NEXT_STEP's")
    if row["same_step_control"].get("behaves_as_next_step"):
        raise SystemExit("same_step_control: a SAME_STEP env passed the NEXT_STEP check")


if __name__ == "__main__":
    main()
