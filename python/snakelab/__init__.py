"""snakelab from Python: the robots as Gymnasium environments, the learners at native speed,
experiments over many seeds (natively or on Ray) and co-design sweeps on Ray.

Importing the package registers every environment with Gymnasium::

    import gymnasium as gym
    import snakelab  # noqa: F401  (registers snakelab/*)

    env = gym.make("snakelab/Serpent-v0", design=[0.07] * 8)
"""

from ._core import CodesignRun, Learner, env_ids, run_job
from .errors import (
    ArgumentError,
    CodesignError,
    ConfigError,
    InputError,
    MazeError,
    PolicyFileError,
    SnakelabError,
)
from .envs import SnakelabEnv, SnakelabVecEnv, register_envs
from .experiment import Experiment, summarize_runs

register_envs()

__all__ = [
    "ArgumentError",
    "CodesignError",
    "CodesignRun",
    "ConfigError",
    "Experiment",
    "InputError",
    "Learner",
    "MazeError",
    "PolicyFileError",
    "SnakelabEnv",
    "SnakelabError",
    "SnakelabVecEnv",
    "env_ids",
    "register_envs",
    "run_job",
    "summarize_runs",
]
