"""Typed exceptions of the harness, and how its command-line entry points report them.

Every message is one line that names the bad value, the allowed values and, where it helps,
the closest allowed value ("did you mean"); :func:`choice_error` and :func:`check_int` word the two
commonest kinds, once for the whole harness. CLIs print ``str(error)`` and exit non-zero.

``wrappers`` and ``drqv2`` have their own errors (``wrappers.errors``, ``drqv2.errors``): they
may not import the harness. :func:`run_cli` reports theirs as it reports the harness's, and
:func:`as_config_error` turns theirs into :class:`ConfigError` where a harness function promises one.
"""

from __future__ import annotations

import contextlib
import difflib
import sys
from collections.abc import Callable, Iterable, Iterator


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
    """Base class of every error the harness raises on purpose (``wrappers`` and ``drqv2`` have their own)."""


class ConfigError(HarnessError, ValueError):
    """A configuration value (env kwarg, hyperparameter, CLI flag) is invalid."""


def choice_error(
    what: str, value: object, choices: Iterable[str], error: type[HarnessError] = ConfigError
) -> HarnessError:
    """The error for a value that is not one of ``choices``: the one wording of every such message.

    ``"{what} must be one of [...], got 'x'. Did you mean: 'y'?"`` (the suggestion only when one
    is close). The caller raises it, so a type checker sees that the branch ends.

    :param what: names the flag or key (``"--sampler"``, ``"hyperparameter policy for sac"``).
    :param value: the value given (any type: a YAML file may hold a number where a name belongs).
    :param choices: the allowed values, listed in the order given.
    :param error: the exception class (:class:`ConfigError` by default).
    """
    allowed = list(choices)
    message = f"{what} must be one of {allowed}, got {value!r}.{did_you_mean(str(value), allowed)}"
    return error(message)


def check_int(what: str, value: object, minimum: int | None = 1, error: type[HarnessError] = ConfigError) -> int:
    """Return ``value`` when it is an integer (not a bool) of at least ``minimum``, else raise.

    :param what: names the flag or key.
    :param value: the value given.
    :param minimum: the smallest allowed value; ``None`` for any integer.
    :param error: the exception class (:class:`ConfigError` by default).
    :raises HarnessError: ``"{what} must be an integer >= {minimum}, got {value!r}"``, as ``error``.
    """
    # bool is an int subclass, but ``True`` for a count is a typo in a YAML file, not 1.
    if isinstance(value, bool) or not isinstance(value, int) or (minimum is not None and value < minimum):
        bound = "" if minimum is None else f" >= {minimum}"
        raise error(f"{what} must be an integer{bound}, got {value!r}")
    return value


#: The lower packages' error bases, by module: exceptions the user can fix, like HarnessError.
_LOWER_ERRORS = (("wrappers.errors", "WrappersError"), ("drqv2.errors", "DrQV2Error"))


def user_error_types() -> tuple[type[Exception], ...]:
    """The base classes of errors that mean bad input (the user can fix it), not a bug.

    :class:`HarnessError`, plus the bases of ``wrappers.errors`` and ``drqv2.errors`` when those
    are imported. They are looked up, not imported: importing ``wrappers`` picks a GL backend and
    loads torch, which CLIs such as ``harness.report`` never need, and an error of a package that
    was never imported cannot have been raised.
    """
    types: list[type[Exception]] = [HarnessError]
    for module_name, class_name in _LOWER_ERRORS:
        module = sys.modules.get(module_name)
        if module is not None:
            types.append(getattr(module, class_name))
    return tuple(types)


@contextlib.contextmanager
def as_config_error() -> Iterator[None]:
    """Re-raise a ``wrappers`` or ``drqv2`` configuration error as :class:`ConfigError`, message unchanged.

    For harness functions documented to raise ``ConfigError`` (callers such as the sweep loader
    catch it to say which run is wrong) that call checks of the lower packages.
    """
    try:
        yield
    except user_error_types() as exc:
        # Only bad values become ConfigError; a harness error or a missing GL library stays what it is.
        if isinstance(exc, HarnessError) or not isinstance(exc, ValueError):
            raise
        raise ConfigError(str(exc)) from None


def run_cli(body: Callable[[], object]) -> int:
    """Run a command-line entry point's body and return its exit code.

    An error of :func:`user_error_types` (bad input the user can fix, from the harness or from
    ``wrappers``/``drqv2``) becomes one ``error: ...`` line on stderr and exit code 2, with no
    traceback; anything else is a bug and propagates.
    """
    try:
        body()
    except user_error_types() as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0
