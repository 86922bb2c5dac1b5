"""Typed exceptions of the env wrappers.

Every message is one line that names the bad value, the allowed values and, where it helps, the
closest allowed value ("did you mean"). They subclass the standard exceptions callers would
expect (``ValueError`` for a bad option, ``RuntimeError`` for a missing system library), as
Stable-Baselines3's own errors do, and share :class:`WrappersError` so a CLI can tell them from bugs.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


def did_you_mean(value: str, choices: Iterable[str], n: int = 3) -> str:
    """Return a ``" Did you mean: 'a', 'b'?"`` suffix, or ``""`` when nothing is close.

    Not shared with ``harness.cli.errors`` or ``drqv2.errors`` on purpose: ``wrappers`` may import
    neither package (``tests/repo/test_layers.py``), and these few lines of difflib are cheaper than a
    fourth package that all three would depend on.

    :param value: the value the user gave.
    :param choices: the allowed values.
    :param n: the most suggestions to list.
    :return: the suffix, starting with a space, or an empty string.
    """
    close = difflib.get_close_matches(value, list(choices), n=n, cutoff=0.6)
    return " Did you mean: " + ", ".join(repr(c) for c in close) + "?" if close else ""


class WrappersError(Exception):
    """Base class of every error the wrappers raise on purpose (bad input the user can fix)."""


class EnvConfigError(WrappersError, ValueError):
    """An env keyword argument (``env_kwargs``, ``--env-kwargs``, ``make_env``) is invalid."""


class UnknownTaskError(WrappersError, ValueError, LookupError):
    """A task name is not in the task registry.

    A ``LookupError`` (a failed lookup by name, like ``KeyError``, without ``KeyError``'s quoting
    of the message) and still a ``ValueError``, which it was before the wrappers had their own errors.
    """

    def __init__(self, name: str, known: Iterable[str]) -> None:
        known = sorted(known)
        super().__init__(f"unknown task {name!r}.{did_you_mean(name, known)} Known tasks: {', '.join(known)}")
        self.name = name


class RenderingUnavailableError(WrappersError, RuntimeError):
    """No headless OpenGL backend works, so pixel observations cannot be rendered."""


class PhysicsDivergenceWarning(UserWarning):
    """The simulation diverged (dm_control's ``PhysicsError``) and the adapter ended the episode.

    MuJoCo flags an invalid state (``mjWARN_BADQACC``: a non-finite acceleration) on rare
    action sequences; a learner should see a failed episode, not a crashed run.
    """
