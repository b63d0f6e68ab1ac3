"""The learners from Python: training runs in Rust, beats the untrained learner on the same seed,
and policies round-trip through the page's versioned policy files."""

import json
import pathlib
import struct

import gymnasium as gym
import numpy as np
import pytest

from snakelab import Learner

# What the trained greedy return must beat the untrained one's by. Measured: the maze's untrained
# table spins until the 1000-step limit (-1000), the trained one arrives in 30 actions (71), so
# 900 means it arrives; the light snake's untrained mean is -100, the trained one's 900.
MAZE_MARGIN = 900
LIGHT_SNAKE_MARGIN = 500


def test_dqn_cartpole_beats_untrained_on_the_same_seed():
    config = json.dumps({"task": "cartpole", "preset": "cartpole", "seed": 2})
    untrained = Learner("deep", config)
    trained = Learner("deep", config)
    assert trained.train(20_000) > 0
    assert trained.evaluate(5, 100) > untrained.evaluate(5, 100) + 50


def greedy_returns(policy, env_id, seeds, config=None):
    """The return of the greedy policy of a policy file's Q-table (ties to the first action) on
    the Gymnasium env `env_id`, one episode per seed: the same episodes for any table."""
    table = json.loads(policy)["data"]
    values = np.array(table["values"]).reshape(table["states"], table["actions"])
    env = gym.make(env_id, config=config)
    returns = []
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(int(np.argmax(values[obs])))
            total += reward
            done = terminated or truncated
        returns.append(total)
    return returns


def test_q_learning_maze_beats_untrained_on_the_same_seed_and_its_policy_file_round_trips():
    # Position states, as tests/maze_learning.rs's shortest-route test (on the paper's 8 aliased
    # sensor states a greedy policy loops on many seeds).
    env = {"encoding": "position"}
    config = json.dumps({"seed": 3, "env": env, "learning": {
        "learning_rate": 0.2, "epsilon": {"start": 1.0, "decay": 0.9, "min": 0.0}}})
    untrained = Learner("maze", config)
    learner = Learner("maze", config)
    learner.train(50_000)
    assert len(learner.episode_returns()) > 20
    # The maze has one start: one greedy episode says it all.
    (before,) = greedy_returns(untrained.export_policy(), "snakelab/Maze-v0", [0], {"env": env})
    (after,) = greedy_returns(learner.export_policy(), "snakelab/Maze-v0", [0], {"env": env})
    print(f"maze greedy return: untrained {before}, trained {after}")
    assert after > before + MAZE_MARGIN, f"trained {after} vs untrained {before}"
    policy = learner.export_policy()
    header = json.loads(policy)
    assert (header["format"], header["version"], header["kind"]) == ("snakelab-policy", 1, "q-table")
    fresh = Learner("maze", config)
    assert fresh.export_policy() != policy
    fresh.import_policy(policy)
    assert fresh.export_policy() == policy


def test_sac_crawler_policy_file_round_trips_and_refuses_another_task():
    crawler = Learner("deep", json.dumps({"task": "crawler", "seed": 1}))
    crawler.train(300)
    policy = crawler.export_policy()
    fresh = Learner("deep", json.dumps({"task": "crawler", "seed": 9}))
    fresh.import_policy(policy)
    assert fresh.export_policy() == policy
    pendulum = Learner("deep", json.dumps({"task": "pendulum"}))
    with pytest.raises(ValueError, match="task"):
        pendulum.import_policy(policy)


def test_light_snake_q_learning_beats_untrained_on_the_same_seeds():
    config = json.dumps({"seed": 1})
    untrained = Learner("light_snake", config)
    learner = Learner("light_snake", config)
    trials = learner.train(1_000)  # decisions: at least 50 trials (of at most 20 decisions)
    assert trials >= 50
    seeds = range(100, 105)
    before = greedy_returns(untrained.export_policy(), "snakelab/LightSnake-v0", seeds)
    after = greedy_returns(learner.export_policy(), "snakelab/LightSnake-v0", seeds)
    print(f"light snake, {trials} trials: greedy returns untrained {before}, trained {after}")
    assert sum(after) / 5 > sum(before) / 5 + LIGHT_SNAKE_MARGIN, (
        f"trained {after} vs untrained {before}"
    )


def test_bad_config_names_the_field():
    with pytest.raises(ValueError, match="preset"):
        Learner("deep", json.dumps({"preset": "nope"}))
    with pytest.raises(ValueError, match="lab"):
        Learner("gecko")


def test_snake_game_tabular_q_beats_untrained_on_the_same_seed():
    config = json.dumps({"seed": 4, "map": {"board": {"rows": 8, "cols": 8}}})
    untrained = Learner("snake_game", config)
    trained = Learner("snake_game", config)
    assert trained.train(30_000) > 0
    assert len(trained.episode_returns()) > 0
    assert trained.evaluate(50, 1_000_000) > untrained.evaluate(50, 1_000_000) + 8


def test_snake_game_dqn_trains_and_its_policy_file_round_trips():
    config = json.dumps({"seed": 1, "racers": ["dqn"]})
    dqn = Learner("snake_game", config, learner="dqn")
    assert dqn.train(1_500) > 0
    policy = dqn.export_policy()
    fresh = Learner("snake_game", json.dumps({"seed": 8, "racers": ["dqn"]}), learner="dqn")
    assert fresh.export_policy() != policy
    fresh.import_policy(policy)
    assert fresh.export_policy() == policy
    with pytest.raises(ValueError, match="dqn"):
        Learner("snake_game", "{}", learner="dqn")  # DQN is built only when it races
    with pytest.raises(ValueError, match="learner"):
        Learner("maze", "{}", learner="dqn")


CROSSQ_GOLDEN = (pathlib.Path(__file__).resolve().parents[2] / "tests" / "fixtures"
                 / "crossq_pendulum_seed3.txt")


def test_crossq_from_python_trains_the_native_golden_run_bit_for_bit():
    # tests/determinism/learners.rs's CrossQ run (past the renormalisation warm-up): its episode
    # returns, as the golden file writes them (an f64's bits in hex), from the Python Learner.
    crossq = {"actor_hidden": [64, 64], "critic_hidden": [128, 128], "batch_size": 64,
              "renorm_warmup": 300}
    learner = Learner("deep", json.dumps({"task": "pendulum", "algo": "crossq", "crossq": crossq,
                                          "seed": 3}))
    learner.train(800)
    got = [f"episode {i + 1} 200 {struct.pack('>d', r).hex()}"
           for i, r in enumerate(learner.episode_returns())]
    want = [line for line in CROSSQ_GOLDEN.read_text().splitlines() if line.startswith("episode")]
    assert got == want
