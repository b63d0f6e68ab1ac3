"""Gymnasium wrappers of the Rust environments (`snakelab._core.RustEnv` / `RustVecEnv`).

The Rust side owns every environment, its defaults and its time limit (`snakelab::env::registry`,
the same named environments as the JS `Env`); these classes only turn its spaces into Gymnasium
spaces, its bytes into numpy arrays and its render data into pictures (`render.py`).
"""

import json

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ._core import RustEnv, RustVecEnv, env_ids
from .errors import ArgumentError
from .render import Renderer

#: Frames per second a recording plays at: about one robot decision a frame.
RENDER_FPS = 10


def _space(space):
    """A Gymnasium space from the Rust side's `(n, None, None)` or `(None, low, high)`."""
    n, low, high = space
    if n is not None:
        return gym.spaces.Discrete(n)
    return gym.spaces.Box(
        low=np.array(low, dtype=np.float32), high=np.array(high, dtype=np.float32),
        dtype=np.float32,
    )


def _config_json(config, max_steps, design):
    """The robot's config (the JS `Env`'s for the same robot) with the keyword arguments laid
    over it, as JSON."""
    config = dict(config or {})
    if max_steps is not None:
        config["max_steps"] = int(max_steps)
    if design is not None:
        config["design"] = [float(x) for x in design]
    return json.dumps(config)


def _obs(raw, space):
    """An observation from its bytes: an int for a discrete space, a float32 array for a box."""
    if isinstance(space, gym.spaces.Discrete):
        return int(np.frombuffer(raw, dtype=np.int64)[0])
    return np.frombuffer(raw, dtype=np.float32)


def _action_bytes(action, space, count=None):
    """An action (or a batch of `count`) as the bytes the Rust side reads."""
    if isinstance(space, gym.spaces.Discrete):
        return np.asarray(action, dtype=np.int64).tobytes()
    return np.asarray(action, dtype=np.float32).tobytes()


class SnakelabEnv(gym.Env):
    """One snakelab robot as a Gymnasium environment.

    `config` is the robot's config as a dict, the same fields as the JS `Env`'s for this robot
    (missing fields default), `design` the serpent's eight variable lengths (m), `max_steps` the
    time limit (default: the lab's). `render_mode="rgb_array"` makes `render()` return the
    picture of what the JS view draws, an H x W x 3 uint8 array.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": RENDER_FPS}

    def __init__(self, env_id, config=None, design=None, max_steps=None, seed=0, render_mode=None):
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ArgumentError(
                f"render_mode: must be one of {self.metadata['render_modes']}, got {render_mode!r}",
                "argument",
                "render_mode",
            )
        self.env_id = env_id
        self.render_mode = render_mode
        self._env = RustEnv(env_id, _config_json(config, max_steps, design), int(seed))
        self._renderer = Renderer(self._env)
        self.observation_space = _space(self._env.observation_space())
        self.action_space = _space(self._env.action_space())

    def reset(self, *, seed=None, options=None):
        """Starts an episode; returns `(obs, {})`. `seed` seeds the Rust environment's
        generator (None goes on from it); `options` is not read."""
        super().reset(seed=seed)
        return _obs(self._env.reset(seed), self.observation_space), {}

    def step(self, action):
        """One step: `(obs, reward, terminated, truncated, {})`. Before the first `reset`, or
        after an episode ended, it raises `InputError` until the next `reset`."""
        raw, reward, terminated, truncated = self._env.step(
            _action_bytes(action, self.action_space)
        )
        return _obs(raw, self.observation_space), reward, terminated, truncated, {}

    def render(self):
        """The picture of the robot now (`render_mode="rgb_array"`); None without a mode."""
        if self.render_mode == "rgb_array":
            return self._renderer.rgb_array()
        return None


class SnakelabVecEnv(VectorEnv):
    """`num_envs` copies of one robot stepped together in Rust with the GIL released (copy i
    built and seeded with seed + i); an ended copy resets on its next step (`NEXT_STEP`)."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, env_id, num_envs, config=None, design=None, max_steps=None, seed=0):
        self.env_id = env_id
        self.num_envs = num_envs
        self._env = RustVecEnv(
            env_id, num_envs, _config_json(config, max_steps, design), int(seed)
        )
        self.single_observation_space = _space(self._env.observation_space())
        self.single_action_space = _space(self._env.action_space())
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._discrete_obs = isinstance(self.single_observation_space, gym.spaces.Discrete)

    def _batch(self, raw):
        if self._discrete_obs:
            return np.frombuffer(raw, dtype=np.int64)
        return np.frombuffer(raw, dtype=np.float32).reshape(self.num_envs, -1)

    def reset(self, *, seed=None, options=None):
        """Starts every copy's episode (copy i seeded with `seed + i` when `seed` is given);
        returns `(obs, {})` with one row per copy. `options` is not read."""
        return self._batch(self._env.reset(seed)), {}

    def step(self, actions):
        """Steps every copy: `(obs, rewards, terminated, truncated, {})`, one row or entry per
        copy; a copy that ended on the previous step resets on this one (`NEXT_STEP`)."""
        obs, rewards, terminated, truncated = self._env.step(
            _action_bytes(actions, self.single_action_space)
        )
        return (
            self._batch(obs),
            np.frombuffer(rewards, dtype=np.float64),
            np.frombuffer(terminated, dtype=np.uint8).astype(bool),
            np.frombuffer(truncated, dtype=np.uint8).astype(bool),
            {},
        )


def register_envs():
    """Registers every id (`snakelab/Maze-v0`, ...) with Gymnasium, with a vector entry point."""
    for env_id in env_ids():
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point=SnakelabEnv,
            vector_entry_point=SnakelabVecEnv,
            kwargs={"env_id": env_id},
            disable_env_checker=True,
        )
