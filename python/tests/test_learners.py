"""The learners from Python: training runs in Rust, beats the untrained learner on the same seed,
and policies round-trip through the page's versioned policy files."""

import json

import pytest

from snakelab import Learner


def test_dqn_cartpole_beats_untrained_on_the_same_seed():
    config = json.dumps({"task": "cartpole", "preset": "cartpole", "seed": 2})
    untrained = Learner("deep", config)
    trained = Learner("deep", config)
    assert trained.train(20_000) > 0
    assert trained.evaluate(5, 100) > untrained.evaluate(5, 100) + 50


def test_q_learning_maze_learns_and_its_policy_file_round_trips():
    learner = Learner("maze", json.dumps({"seed": 3}))
    learner.train(20_000)
    returns = learner.episode_returns()
    assert len(returns) > 20
    assert sum(returns[-10:]) / 10 > sum(returns[:10]) / 10
    policy = learner.export_policy()
    header = json.loads(policy)
    assert (header["format"], header["version"], header["kind"]) == ("snakelab-policy", 1, "q-table")
    fresh = Learner("maze", json.dumps({"seed": 3}))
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


def test_light_snake_q_learning_trains():
    learner = Learner("light_snake", json.dumps({"seed": 5}))
    assert learner.train(400) > 0
    assert len(learner.episode_returns()) > 0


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
