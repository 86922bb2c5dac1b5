"""One declaration per flag: a CLI's frozen arguments dataclass is its parser (CleanRL's ``Args``).

Each CLI declares a ``@dataclass(frozen=True)`` whose fields are its flags, each field made by
:func:`flag` (its option strings, help text and argparse extras such as ``choices``); the field's
annotation gives the type and its default the default. :func:`add_flags` turns the fields into
``argparse`` arguments, in field order and grouped as declared, and :func:`parse_args` parses a
command line into the dataclass, whose ``__post_init__`` checks the values. Nothing is written
twice: there is no parser to keep in step with the dataclass.
"""

from __future__ import annotations

import argparse
import dataclasses
import re
import types
import typing
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

    ArgsT = TypeVar("ArgsT", bound=DataclassInstance)
else:
    ArgsT = TypeVar("ArgsT")


#: A help text that states its flag's default itself: "(default: SQLite in the log folder)".
_OWN_DEFAULT = re.compile(r"\(default\b|\bdefault:")
#: The metadata key under which a field keeps its :class:`Flag`.
_KEY = "harness.flag"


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


@dataclass(frozen=True)
class Flag:
    """How one dataclass field appears on the command line.

    :param names: option strings (``("-n", "--n-timesteps")``); empty for a positional argument.
    :param help: the help text, or a function returning it (for texts that list registered
        names: those are read when the parser is built, not when the module is imported).
    :param group: the title of the argument group the flag is listed under (``None``: options).
    :param exclusive: the name of a mutually exclusive group the flag belongs to.
    :param exclusive_required: one flag of that group must be given.
    :param extra: further ``add_argument`` keywords (``choices``, ``action``, ``nargs``, ``metavar``).
    """

    names: tuple[str, ...]
    help: str | Callable[[], str] | None
    group: str | None
    exclusive: str | None
    exclusive_required: bool
    extra: dict[str, Any]


def flag(
    *names: str,
    default: Any = dataclasses.MISSING,
    help: str | Callable[[], str] | None = None,
    group: str | None = None,
    exclusive: str | None = None,
    exclusive_required: bool = False,
    **extra: Any,
) -> Any:
    """A dataclass field that is a command-line flag; no ``names``: a positional argument.

    Without ``default`` the flag is required (an option) or positional. The field's type sets
    argparse's: ``bool`` a switch (``store_true``), ``int``/``float`` their ``type``, ``list[...]``
    ``nargs="+"``; ``extra`` overrides any of these.
    """
    spec = Flag(tuple(names), help, group, exclusive, exclusive_required, dict(extra))
    metadata = {_KEY: spec}
    if isinstance(default, list):
        copy = list(default)
        return dataclasses.field(default_factory=lambda: list(copy), metadata=metadata)
    return dataclasses.field(default=default, metadata=metadata)


def _default(f: dataclasses.Field[Any]) -> Any:
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return dataclasses.MISSING


def _base_type(hint: Any) -> Any:
    # int | None -> int; list[str] | None -> list[str]
    if isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union:
        others = [a for a in typing.get_args(hint) if a is not type(None)]
        return others[0] if len(others) == 1 else hint
    return hint


def _argparse_kwargs(f: dataclasses.Field[Any], hint: Any, spec: Flag) -> dict[str, Any]:
    base = _base_type(hint)
    default = _default(f)
    kwargs: dict[str, Any] = {}
    if "action" not in spec.extra:
        if base is bool:
            kwargs["action"] = "store_true"
        elif base in (int, float):
            kwargs["type"] = base
        elif typing.get_origin(base) is list:
            kwargs["nargs"] = "+"
            (item,) = typing.get_args(base)
            if item in (int, float):
                kwargs["type"] = item
    if spec.names:
        kwargs["dest"] = f.name
        if default is dataclasses.MISSING:
            kwargs["required"] = True
    if default is not dataclasses.MISSING:
        kwargs["default"] = default
    text = spec.help() if callable(spec.help) else spec.help
    if text is not None:
        kwargs["help"] = text
    return {**kwargs, **spec.extra}


def flags_of(cls: type[Any]) -> list[tuple[dataclasses.Field[Any], Flag]]:
    """The fields of the arguments dataclass ``cls`` that are flags, in declaration order."""
    return [(f, f.metadata[_KEY]) for f in dataclasses.fields(cls) if _KEY in f.metadata]


def add_flags(parser: argparse.ArgumentParser, cls: type[Any]) -> argparse.ArgumentParser:
    """Add one argument per flag field of ``cls`` to ``parser`` (groups as the fields declare them)."""
    hints = typing.get_type_hints(cls)
    groups: dict[str, argparse._ArgumentGroup] = {}
    exclusives: dict[str, argparse._MutuallyExclusiveGroup] = {}
    for f, spec in flags_of(cls):
        container: Any = parser
        if spec.group is not None:
            container = groups.setdefault(spec.group, parser.add_argument_group(spec.group))
        if spec.exclusive is not None:
            if spec.exclusive not in exclusives:
                exclusives[spec.exclusive] = container.add_mutually_exclusive_group(required=spec.exclusive_required)
            container = exclusives[spec.exclusive]
        names = spec.names or (f.name,)
        container.add_argument(*names, **_argparse_kwargs(f, hints[f.name], spec))
    return parser


def build_parser(cls: type[Any], prog: str | None, description: str) -> argparse.ArgumentParser:
    """The parser of the arguments dataclass ``cls``, with :class:`HelpFormatter`."""
    parser = argparse.ArgumentParser(prog=prog, description=description, formatter_class=HelpFormatter)
    return add_flags(parser, cls)


def to_argv(args: DataclassInstance) -> list[str]:
    """The command-line arguments that parse back to ``args`` (the flags off their defaults)."""
    argv: list[str] = []
    for f, spec in flags_of(type(args)):
        value = getattr(args, f.name)
        if not spec.names:
            argv.append(str(value))
            continue
        if value == _default(f):
            continue
        name = spec.names[0]
        if value is True:
            argv.append(name)
        elif isinstance(value, list):
            argv += [name, *map(str, value)]
        else:
            argv += [name, str(value)]
    return argv


def from_namespace(cls: type[ArgsT], namespace: argparse.Namespace, exclude: Iterable[str] = ()) -> ArgsT:
    """Build the arguments dataclass ``cls`` from ``namespace``; its ``__post_init__`` checks the values.

    :param cls: a dataclass whose flag fields made the parser (:func:`add_flags`).
    :param namespace: what that parser's ``parse_args(argv)`` returned.
    :param exclude: namespace entries that are not fields of ``cls`` (a subcommand's name).
    :raises HarnessError: from ``cls``'s checks, for a bad value.
    """
    values = {k: v for k, v in vars(namespace).items() if k not in set(exclude)}
    return cls(**values)


def parse_args(cls: type[ArgsT], parser: argparse.ArgumentParser, argv: list[str] | None = None) -> ArgsT:
    """Parse ``argv`` (default: the command line) with ``parser`` and check it into ``cls``.

    :raises HarnessError: from ``cls``'s checks, for a bad value (argparse itself exits with code 2
        for a malformed command line).
    """
    return from_namespace(cls, parser.parse_args(argv))
