"""Typed exceptions shared by the harness and the env wrappers.

Every message is one line that names the bad value, the allowed values and, where it helps,
the closest allowed value ("did you mean"). CLIs print ``str(error)`` and exit non-zero.
"""

from __future__ import annotations

import difflib
import sys
from collections.abc import Callable, Iterable


def did_you_mean(value: str, choices: Iterable[str], n: int = 3) -> str:
    """Return a ``" Did you mean: 'a', 'b'?"`` suffix, or ``""`` when nothing is close.

    :param value: the value the user gave.
    :param choices: the allowed values.
    :param n: the most suggestions to list.
    :return: the suffix, starting with a space, or an empty string.
    """
    close = difflib.get_close_matches(value, list(choices), n=n, cutoff=0.6)
    if not close:
        return ""
    return " Did you mean: " + ", ".join(repr(c) for c in close) + "?"


class HarnessError(Exception):
    """Base class of every error this project raises on purpose."""


class ConfigError(HarnessError, ValueError):
    """A configuration value (env kwarg, hyperparameter, CLI flag) is invalid."""


class UnknownTaskError(HarnessError, ValueError):
    """A task name is not in the task registry."""

    def __init__(self, name: str, known: Iterable[str]) -> None:
        known = sorted(known)
        super().__init__(f"unknown task {name!r}.{did_you_mean(name, known)} Known tasks: {', '.join(known)}")
        self.name = name


class RenderingUnavailableError(HarnessError, RuntimeError):
    """No headless OpenGL backend works, so pixel observations cannot be rendered."""


def run_cli(body: Callable[[], object]) -> int:
    """Run a command-line entry point's body and return its exit code.

    A :class:`HarnessError` (bad input the user can fix) becomes one ``error: ...`` line on
    stderr and exit code 2, with no traceback; anything else is a bug and propagates.
    """
    try:
        body()
    except HarnessError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0
