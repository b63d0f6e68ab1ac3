"""The exceptions snakelab raises: one class per family of the crate's errors, each a
``ValueError`` (code that catches ``ValueError`` keeps working) and a ``SnakelabError``, with the
message the JS package throws and two attributes:

- ``kind``: what went wrong, the same word as the JS errors' ``kind`` (``"config"``,
  ``"config-format"``, ``"too-large"``, ``"maze"``, ``"action"``, ``"not-finite"``, ``"shape"``,
  ``"episode-over"``, ``"policy-file"``, ``"design"``, ``"codesign"``, ``"argument"``,
  ``"internal"``: ``snakelab::error::ERROR_KINDS`` in Rust, where ``"snapshot"`` and
  ``"agent"`` (a page's own JS agent), which no Python call meets, are two more);
- ``field``: the config field's path (``"sac.batch_size"``) or the argument's name, or ``None``
  when the error is not about one field.

    try:
        snakelab.Learner("deep", '{"sac": {"batch_size": 0}}')
    except snakelab.ConfigError as e:
        print(e.kind, e.field)  # config sac.batch_size
"""


class SnakelabError(ValueError):
    """Any error snakelab raises (the base of the classes below)."""

    def __init__(self, message, kind="internal", field=None):
        super().__init__(message)
        self.kind = kind
        self.field = field

    # Ray hands a task's exception to the driver pickled; the default would rebuild it from the
    # message alone and lose `kind` and `field`.
    def __reduce__(self):
        return (type(self), (str(self), self.kind, self.field))


class ArgumentError(SnakelabError):
    """An argument of a call that is not what it must be; ``field`` names it."""


class ConfigError(SnakelabError):
    """A config that is refused: a value out of its range (``kind`` ``"config"``), a config that
    does not read as its type (wrong type, unknown field: ``"config-format"``) or one that needs
    more memory than a lab may have (``"too-large"``)."""


class MazeError(SnakelabError):
    """A maze that cannot be used: empty, ragged, or its goal out of the start's reach."""


class InputError(SnakelabError):
    """A value handed to an environment or a learner that does not fit: an action outside the
    action space (``"action"``), a NaN or infinite number (``"not-finite"``), a vector or table
    of the wrong size (``"shape"``; also a policy file made for another shape), or a step after
    the episode ended (``"episode-over"``)."""


class PolicyFileError(SnakelabError):
    """A saved policy that cannot be loaded here (another task, kind or version, or corrupt)."""


class CodesignError(SnakelabError):
    """A robot design that cannot be built (``"design"``), or a co-design call out of turn or
    with a result that does not fit (``"codesign"``)."""


_BY_KIND = {
    "argument": ArgumentError,
    "config": ConfigError,
    "config-format": ConfigError,
    "too-large": ConfigError,
    "maze": MazeError,
    "action": InputError,
    "not-finite": InputError,
    "shape": InputError,
    "episode-over": InputError,
    "policy-file": PolicyFileError,
    "design": CodesignError,
    "codesign": CodesignError,
}


def from_kind(message, kind, field=None):
    """The exception for an error of ``kind`` (the extension module builds its errors here)."""
    return _BY_KIND.get(kind, SnakelabError)(message, kind, field)
