"""Every registered environment passes Gymnasium's checker and replays the Rust golden
trajectories (tests/fixtures/py_trajectories, written by tests/determinism/py_trajectories.rs)
bit for bit, alone and as copy 0 of the vectorised variant."""

import json
import pathlib
import struct

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import snakelab

FIXTURES = pathlib.Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "py_trajectories"
GOLDENS = sorted(FIXTURES.glob("*.json"))


def f32_bits(values):
    return np.asarray(values, dtype=np.float32).view(np.uint32).tolist()


def obs_bits(obs):
    return int(obs) if np.isscalar(obs) else f32_bits(obs)


def action_from(golden):
    if isinstance(golden, int):
        return golden
    return np.array(golden, dtype=np.uint32).view(np.float32)


def reward_bits(reward):
    return struct.unpack("<Q", struct.pack("<d", float(reward)))[0]


def test_every_id_is_registered_and_has_a_golden():
    ids = snakelab.env_ids()
    assert len(ids) == 7 and all(env_id.startswith("snakelab/") for env_id in ids)
    assert all(env_id in gym.registry for env_id in ids)
    assert sorted(json.loads(p.read_text())["id"] for p in GOLDENS) == sorted(ids)


@pytest.mark.parametrize("env_id", snakelab.env_ids())
def test_check_env(env_id):
    # check_env raises on a broken contract; its advice (an infinite bound, an action box
    # other than [-1, 1], as Gymnasium's own Pendulum gets) stays a warning.
    check_env(gym.make(env_id, render_mode="rgb_array").unwrapped)


def seeded_pictures(env_id, seed, steps):
    """The picture after a seeded reset and after each of `steps` seeded random actions."""
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset(seed=seed)
    env.action_space.seed(seed)
    pictures = [env.render()]
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        pictures.append(env.render())
        if terminated or truncated:
            break
    return pictures


@pytest.mark.parametrize("env_id", snakelab.env_ids())
def test_rgb_array_changes_as_the_robot_moves_and_follows_the_seed(env_id):
    pictures = seeded_pictures(env_id, seed=4, steps=12)
    first = pictures[0]
    assert first.dtype == np.uint8 and first.ndim == 3 and first.shape[2] == 3
    assert len(np.unique(first.reshape(-1, 3), axis=0)) > 2, "a blank picture"
    assert any(not np.array_equal(first, p) for p in pictures[1:]), "the picture never changed"
    again = seeded_pictures(env_id, seed=4, steps=12)
    assert len(again) == len(pictures)
    assert all(np.array_equal(a, b) for a, b in zip(pictures, again))


def test_render_without_a_mode_is_none_and_a_bad_mode_is_refused():
    assert gym.make("snakelab/Maze-v0").unwrapped.render() is None
    with pytest.raises(ValueError, match="render_mode"):
        snakelab.SnakelabEnv("snakelab/Maze-v0", render_mode="human")


@pytest.mark.parametrize("path", GOLDENS, ids=lambda p: p.stem)
def test_trajectory_matches_rust_golden(path):
    golden = json.loads(path.read_text())
    env = gym.make(golden["id"], seed=golden["options"]["seed"])
    obs, _ = env.reset(seed=golden["reset_seed"])
    for i, step in enumerate(golden["steps"]):
        assert obs_bits(obs) == step["obs"], f"step {i}: observation differs"
        obs, reward, terminated, truncated, _ = env.step(action_from(step["action"]))
        assert reward_bits(reward) == step["reward"], f"step {i}: reward differs"
        assert (terminated, truncated) == (step["terminated"], step["truncated"]), f"step {i}"
        if terminated or truncated:
            obs, _ = env.reset()


@pytest.mark.parametrize("path", GOLDENS, ids=lambda p: p.stem)
def test_vectorised_copy_zero_matches_rust_golden(path):
    golden = json.loads(path.read_text())
    envs = gym.make_vec(
        golden["id"], num_envs=3, vectorization_mode="vector_entry_point",
        seed=golden["options"]["seed"],
    )
    obs, _ = envs.reset(seed=golden["reset_seed"])
    for i, step in enumerate(golden["steps"]):
        assert obs_bits(obs[0]) == step["obs"], f"step {i}: observation differs"
        actions = np.stack([action_from(step["action"])] * 3)
        obs, rewards, terminated, truncated, _ = envs.step(actions)
        assert reward_bits(rewards[0]) == step["reward"], f"step {i}: reward differs"
        if terminated[0] or truncated[0]:
            break  # the copy resets on its next step (NEXT_STEP), the single env at once


def test_serpent_design_is_an_option():
    short = gym.make("snakelab/Serpent-v0", design=[0.0] * 8)
    long = gym.make("snakelab/Serpent-v0", design=[0.149] * 8)
    a, _ = short.reset(seed=1)
    b, _ = long.reset(seed=1)
    assert not np.array_equal(a, b)  # the observation carries the design
    with pytest.raises(ValueError, match="design"):
        gym.make("snakelab/Serpent-v0", design=[0.5] * 8)
    with pytest.raises(ValueError, match="design"):
        gym.make("snakelab/Crawler-v0", design=[0.05] * 8)


def test_bad_input_is_a_value_error_naming_it():
    env = gym.make("snakelab/Pendulum-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.zeros(3, dtype=np.float32))
    with pytest.raises(ValueError, match="max_steps"):
        gym.make("snakelab/Maze-v0", max_steps=0)
    with pytest.raises(ValueError, match="num_envs"):
        snakelab.SnakelabVecEnv("snakelab/Maze-v0", 0)
    with pytest.raises(ValueError, match="unknown environment"):
        snakelab.SnakelabEnv("snakelab/Nope-v0")
