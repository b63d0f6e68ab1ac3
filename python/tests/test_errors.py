"""Bad input raises the typed exception of its family: a ``ValueError`` (old ``except ValueError``
code keeps working) and a ``snakelab.SnakelabError`` whose ``kind`` and ``field`` are those of the
JS package's errors."""

import json
import pickle

import gymnasium as gym
import numpy as np
import pytest

import snakelab
from snakelab import Learner


def refused(call):
    with pytest.raises(snakelab.SnakelabError) as info:
        call()
    error = info.value
    assert isinstance(error, ValueError)
    return type(error), error.kind, error.field, str(error)


def test_a_nested_out_of_range_field_is_a_config_error_with_its_path():
    got = refused(lambda: Learner("deep", json.dumps({"sac": {"batch_size": 0}})))
    assert got[:3] == (snakelab.ConfigError, "config", "sac.batch_size")
    assert got[3].startswith("invalid config `sac.batch_size`: "), got[3]


def test_a_config_that_does_not_read_is_a_config_format_error():
    got = refused(lambda: Learner("maze", json.dumps({"learning": {"discount": "high"}})))
    assert got[:3] == (snakelab.ConfigError, "config-format", "learning.discount")
    whole = refused(lambda: Learner("maze", "42"))
    assert whole[:3] == (snakelab.ConfigError, "config-format", None)


def test_arguments_of_the_python_facade_are_argument_errors():
    assert refused(lambda: Learner("gecko"))[:3] == (snakelab.ArgumentError, "argument", "lab")
    got = refused(lambda: snakelab.SnakelabVecEnv("snakelab/Maze-v0", 0))
    assert got[:3] == (snakelab.ArgumentError, "argument", "num_envs")
    got = refused(lambda: snakelab.SnakelabEnv("snakelab/Maze-v0", render_mode="human"))
    assert got[:3] == (snakelab.ArgumentError, "argument", "render_mode")


def test_each_family_has_its_class():
    maze = refused(lambda: Learner("maze", json.dumps({"maze": "paper-printed"})))
    assert maze[:3] == (snakelab.MazeError, "maze", None)
    policy = refused(lambda: Learner("maze").import_policy("{}"))
    assert policy[:3] == (snakelab.PolicyFileError, "policy-file", None)
    design = refused(lambda: gym.make("snakelab/Serpent-v0", design=[0.5] * 8))
    assert design[:3] == (snakelab.CodesignError, "design", None)
    env = gym.make("snakelab/Maze-v0")
    env.reset(seed=0)
    action = refused(lambda: env.step(99))
    assert action[:3] == (snakelab.InputError, "action", None)
    # The wrong number of numbers is caught by the Python facade itself, naming its argument.
    pendulum = gym.make("snakelab/Pendulum-v0")
    pendulum.reset(seed=0)
    size = refused(lambda: pendulum.step(np.zeros(3, dtype=np.float32)))
    assert size[:3] == (snakelab.ArgumentError, "argument", "action")


def test_kind_and_field_survive_pickling():
    # Ray hands a task's exception to the driver pickled.
    with pytest.raises(snakelab.ConfigError) as info:
        Learner("deep", json.dumps({"sac": {"batch_size": 0}}))
    copy = pickle.loads(pickle.dumps(info.value))
    assert (type(copy), copy.kind, copy.field, str(copy)) == (
        snakelab.ConfigError,
        "config",
        "sac.batch_size",
        str(info.value),
    )
