"""argparse's result, once, as a typed frozen arguments object (CleanRL's ``Args`` dataclass).

Each CLI (``harness.evaluate``, ``harness.push_to_hub``, ``harness.report``, ``harness.sweep``)
keeps its ``build_parser`` (flags, defaults, help) and declares a ``@dataclass(frozen=True)``
with one typed field per flag, checked in its ``__post_init__``; :func:`from_namespace` joins
the two, and :func:`parse_args` is what each ``main`` calls. ``harness.train`` keeps its
``Namespace``: rl-zoo's ``ExperimentManager`` takes one.
"""

from __future__ import annotations

import argparse
import dataclasses
import re
from collections.abc import Iterable
from typing import TYPE_CHECKING, TypeVar

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

    ArgsT = TypeVar("ArgsT", bound=DataclassInstance)
else:
    ArgsT = TypeVar("ArgsT")


#: A help text that states its flag's default itself: "(default: SQLite in the log folder)".
_OWN_DEFAULT = re.compile(r"\(default\b|\bdefault:")


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """``ArgumentDefaultsHelpFormatter`` that appends a flag's default once, and only where it says something.

    argparse's appends ``(default: X)`` to every flag: after a help text that states its default
    already (``(default: <algo>-<task>) (default: None)``), as ``(default: None)`` or
    ``(default: )`` where leaving the flag out is the default, and ``(default: False)`` on
    switches. This one leaves those out and appends every other default as argparse does.
    """

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        unsaid = action.default is None or action.default == "" or action.default == [] or action.nargs == 0
        if unsaid or action.default is argparse.SUPPRESS or _OWN_DEFAULT.search(text):
            return action.help
        return super()._get_help_string(action)


def from_namespace(cls: type[ArgsT], namespace: argparse.Namespace, exclude: Iterable[str] = ()) -> ArgsT:
    """Build the arguments dataclass ``cls`` from ``namespace``; its ``__post_init__`` checks the values.

    :param cls: a dataclass with one field per flag, named as argparse names the flag's ``dest``.
    :param namespace: what ``build_parser().parse_args(argv)`` returned.
    :param exclude: namespace entries that are not flags of ``cls`` (a subcommand's name).
    :raises TypeError: when the parser and the dataclass disagree on the flags (a bug, not bad input).
    :raises HarnessError: from ``cls``'s checks, for a bad value.
    """
    values = {k: v for k, v in vars(namespace).items() if k not in set(exclude)}
    names = {f.name for f in dataclasses.fields(cls)}
    if set(values) != names:
        # Caught by the CLI tests: a flag added to the parser but not to the dataclass, or the reverse.
        raise TypeError(f"{cls.__name__} and its parser disagree: {sorted(set(values) ^ names)}")
    return cls(**values)


def parse_args(cls: type[ArgsT], parser: argparse.ArgumentParser, argv: list[str] | None = None) -> ArgsT:
    """Parse ``argv`` (default: the command line) with ``parser`` and check it into ``cls``.

    :raises HarnessError: from ``cls``'s checks, for a bad value (argparse itself exits with code 2
        for a malformed command line).
    """
    return from_namespace(cls, parser.parse_args(argv))
