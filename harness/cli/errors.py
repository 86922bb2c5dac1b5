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
import importlib
import importlib.metadata
import importlib.util
import os
import sys
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path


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


#: The largest seed an env's reset takes (gymnasium's seeding, and NumPy's below it: 2^32 - 1).
MAX_EPISODE_SEED = 2**32 - 1


def check_episode_seeds(what: str, seed: object, n_episodes: int) -> int:
    """Return ``seed`` when episodes ``seed .. seed + n_episodes - 1`` all have valid env seeds, else raise.

    :param what: names the flag (``--seed``).
    :raises ConfigError: naming the allowed range for this many episodes.
    """
    top = MAX_EPISODE_SEED - max(n_episodes - 1, 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= top:
        raise ConfigError(
            f"{what} must be an integer in [0, {top}] for {n_episodes} episodes "
            f"(episode i is reset with {what} + i, at most 2^32 - 1), got {seed!r}"
        )
    return seed


def check_output_file(what: str, path: str | Path, error: type[HarnessError] = ConfigError) -> Path:
    """Return ``path`` as a :class:`~pathlib.Path` when a file can be written there, else raise.

    For an output flag checked before the work whose result it receives (an evaluation's
    ``--json``): a path that is a folder, that has a file among its parents, or whose nearest
    existing folder (or the file itself) may not be written would otherwise fail only at the end.

    :param what: names the flag (``"--json"``).
    :raises HarnessError: one line naming the path and what is wrong, as ``error``.
    """
    target = Path(path)
    if target.is_dir():
        raise error(f"{what} {str(target)!r} is a folder; give a file name")
    _check_nearest_folder(what, target, target.parent, error)
    if target.exists() and not os.access(target, os.W_OK):
        raise error(f"{what} {str(target)!r} is not writable")
    return target


def check_output_folder(what: str, path: str | Path, error: type[HarnessError] = ConfigError) -> Path:
    """Return ``path`` as a :class:`~pathlib.Path` when it is, or can be made, a writable folder, else raise.

    For an output folder checked before anything is written into it (``-f``, ``-tb``): a file
    at the path or among its parents, or a nearest existing folder that may not be written,
    would otherwise fail only after a run folder was made.

    :param what: names the flag (``"-tb"``).
    :raises HarnessError: one line naming the path and what is wrong, as ``error``.
    """
    target = Path(path)
    _check_nearest_folder(what, target, target, error)
    return target


def _check_nearest_folder(what: str, target: Path, folder: Path, error: type[HarnessError]) -> None:
    """Raise unless the nearest existing one of ``folder`` and its parents is a writable folder.

    That folder receives ``target`` (or the folders made on the way to it).
    """
    existing = next(p for p in (folder, *folder.parents) if p.exists() or p == p.parent)
    if not existing.is_dir():
        where = "" if existing == target else f": {str(existing)!r}"
        raise error(f"{what} {str(target)!r}{where} is a file where a folder is expected")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise error(f"{what} {str(target)!r}: {str(existing)!r} is not writable")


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


def _one_line(text: str) -> str:
    return " ".join(text.split())


def os_error_line(exc: OSError) -> str:
    """One line for a file-system error: the path, and what is wrong with it.

    ``"'/ro/result.json': Permission denied"``; where a path's parent is a file
    (``NotADirectoryError``, or ``FileExistsError`` from making a folder) the line names that file:
    ``"'/x/out.json': '/x' is a file where a folder is expected"``. An error that names no path
    (a full disk on ``write``) says so by its class and reason alone.
    """
    reason = exc.strerror or _one_line(str(exc)) or type(exc).__name__
    paths = [p for p in (exc.filename, exc.filename2) if isinstance(p, str | bytes | Path)]
    if not paths:
        return f"{type(exc).__name__}: {reason}"
    path = Path(os.fsdecode(paths[0]))
    if isinstance(exc, NotADirectoryError | FileExistsError):
        # The first file among the path and its parents is what stands where a folder should be.
        blocking = next((p for p in (path, *path.parents) if p.exists() and not p.is_dir()), None)
        if blocking == path:
            return f"{str(path)!r} is a file where a folder is expected"
        if blocking is not None:
            return f"{str(path)!r}: {str(blocking)!r} is a file where a folder is expected"
    if isinstance(exc, IsADirectoryError):
        return f"{str(path)!r} is a folder where a file is expected"
    shown = " -> ".join(repr(os.fsdecode(p)) for p in paths)
    return f"{shown}: {reason}"


#: Entry-point groups of this project's plug-ins (``harness.algorithms.registry``) all start with this.
PLUGIN_GROUP_PREFIX = "rmbench."


def plugin_error_line(exc: BaseException) -> str | None:
    """One line naming the distribution and entry point whose import raised ``exc``, or ``None``.

    A plug-in's module may raise anything while it is imported (``RuntimeError``,
    ``SyntaxError``, ...), not only the ``ImportError`` the registry turns into its own error.
    The traceback tells which module was being imported: each ``importlib.import_module`` call
    on the way (the registry's and ``EntryPoint.load``'s) holds the module's name; the entry
    points of :data:`PLUGIN_GROUP_PREFIX` groups that name that module are the culprits.
    """
    importing: list[str] = []
    tb = exc.__traceback__
    while tb is not None:
        frame = tb.tb_frame
        if frame.f_code is importlib.import_module.__code__:
            name, package = frame.f_locals.get("name"), frame.f_locals.get("package")
            if isinstance(name, str):
                with contextlib.suppress(ImportError, ValueError):
                    importing.append(importlib.util.resolve_name(name, package) if name.startswith(".") else name)
        tb = tb.tb_next
    if not importing:
        return None
    found = [
        ep
        for dist in importlib.metadata.distributions()
        for ep in dist.entry_points
        if ep.group.startswith(PLUGIN_GROUP_PREFIX) and ep.module in importing
    ]
    if not found:
        return None
    entries = ", ".join(f"{ep.name!r} ({ep.group})" for ep in found)
    dist = found[0].dist
    source = f"{dist.name} {dist.version}" if dist is not None else "an unknown distribution"
    return (
        f"plug-in entry point {entries} of {source} failed to load {found[0].value} "
        f"({type(exc).__name__}: {_one_line(str(exc))}); fix or uninstall {dist.name if dist else 'it'}"
    )


def run_cli(body: Callable[[], object]) -> int:
    """Run a command-line entry point's body and return its exit code: the CLIs' one boundary.

    Three kinds of failure become one ``error: ...`` line on stderr and exit code 2, with no
    traceback: an error of :func:`user_error_types` (bad input the user can fix, from the harness
    or from ``wrappers``/``drqv2``); any exception raised while a plug-in's module is imported
    (:func:`plugin_error_line`, naming its distribution and entry point, whatever it raised);
    and an ``OSError`` (:func:`os_error_line`, naming the path: an unwritable output, a file
    where a folder is expected). Anything else is a bug and propagates.
    """
    try:
        body()
    except Exception as exc:
        # The plug-in first: an OSError or a harness error raised inside its import is its fault.
        line = plugin_error_line(exc)
        if line is None and isinstance(exc, user_error_types()):
            line = str(exc)
        if line is None and isinstance(exc, OSError):
            line = os_error_line(exc)
        if line is None:
            raise
        print(f"error: {line}", file=sys.stderr)
        return 2
    return 0
