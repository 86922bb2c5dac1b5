"""Typed exceptions of the DrQ-v2 package.

Every message is one line that names the bad value, the allowed values and, where it helps, the
closest allowed value ("did you mean"). :class:`DrQV2ConfigError` is a ``ValueError``, as
Stable-Baselines3 raises for bad constructor arguments, and all share :class:`DrQV2Error` so a
CLI can tell them from bugs.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


def did_you_mean(value: str, choices: Iterable[str], n: int = 3) -> str:
    """Return a ``" Did you mean: 'a', 'b'?"`` suffix, or ``""`` when nothing is close.

    Not shared with ``harness.cli.errors`` or ``wrappers.errors`` on purpose: ``drqv2`` may import
    neither package (``tests/repo/test_layers.py``), and these few lines of difflib are cheaper than a
    fourth package that all three would depend on.

    :param value: the value the user gave.
    :param choices: the allowed values.
    :param n: the most suggestions to list.
    :return: the suffix, starting with a space, or an empty string.
    """
    close = difflib.get_close_matches(value, list(choices), n=n, cutoff=0.6)
    return " Did you mean: " + ", ".join(repr(c) for c in close) + "?" if close else ""


def check_int(what: str, value: object, minimum: int | None = 1) -> int:
    """Return ``value`` as an int when it is an integer (numpy's too, never a bool) >= ``minimum``.

    The package's one integer check (``harness.cli.errors.check_int`` is the harness's; ``drqv2``
    may not import it).

    :param what: names the setting in the message.
    :param minimum: the smallest allowed value; ``None`` for any integer.
    :raises DrQV2ConfigError: ``"{what} must be an integer >= {minimum}, got {value!r}"``.
    """
    import numbers

    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or (minimum is not None and value < minimum):
        bound = "" if minimum is None else f" >= {minimum}"
        raise DrQV2ConfigError(f"{what} must be an integer{bound}, got {value!r}")
    return int(value)


class DrQV2Error(Exception):
    """Base class of every error the DrQ-v2 package raises on purpose (bad input the user can fix)."""


class DrQV2ConfigError(DrQV2Error, ValueError):
    """A DrQ-v2 setting (constructor argument, policy or replay buffer keyword) is invalid."""
