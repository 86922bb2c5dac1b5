"""One declaration per flag: every CLI's parser is generated from its arguments dataclass (issue 40)."""

from __future__ import annotations

import argparse
import dataclasses
from dataclasses import dataclass
from typing import Any

import pytest

from harness import demo, evaluate, push_to_hub, sweep
from harness.cli import flags
from harness.cli.flags import add_flags, build_parser, flag, flags_of, to_argv
from harness.report import cli as report_cli
from harness.run import args as train_args


@dataclass(frozen=True, kw_only=True)
class Example:
    """A dataclass with one flag of each kind the generator infers."""

    path: str = flag(help="a positional")
    name: str = flag("--name", help="required: no default")
    count: int = flag("-c", "--count", default=3, help="an int")
    rate: float = flag("--rate", default=0.5)
    maybe: int | None = flag("--maybe", default=None)
    switch: bool = flag("--switch", default=False)
    items: list[str] | None = flag("--items", default=None)
    tags: list[str] = flag("--tags", default=[], nargs="*", group="extra")
    pick: str = flag("--pick", default="a", choices=["a", "b"], group="extra")
    left: bool = flag("--left", default=False, exclusive="side")
    right: bool = flag("--right", default=False, exclusive="side")
    late: str = flag("--late", default="x", help=lambda: "computed when the parser is built")
    not_a_flag: int = 7


def _actions(parser: argparse.ArgumentParser) -> dict[str, argparse.Action]:
    return {a.dest: a for a in parser._actions if a.dest != "help"}


def test_the_field_types_and_defaults_make_the_arguments() -> None:
    actions = _actions(build_parser(Example, "prog", "an example"))
    assert set(actions) == {f.name for f, _ in flags_of(Example)}, "one argument per flag field, no other"
    assert actions["path"].option_strings == [] and actions["path"].required
    assert actions["name"].required and actions["name"].option_strings == ["--name"]
    assert actions["count"].type is int and actions["count"].default == 3
    assert actions["rate"].type is float
    assert actions["maybe"].type is int and actions["maybe"].default is None
    assert isinstance(actions["switch"], argparse._StoreTrueAction)
    assert actions["items"].nargs == "+" and actions["tags"].nargs == "*"
    assert actions["pick"].choices == ["a", "b"]
    assert actions["late"].help == "computed when the parser is built"


def test_parsing_fills_the_dataclass_and_to_argv_goes_back() -> None:
    parser = build_parser(Example, "prog", "an example")
    parsed = flags.parse_args(Example, parser, ["p", "--name", "n", "-c", "5", "--items", "a", "b", "--left"])
    assert parsed == Example(path="p", name="n", count=5, items=["a", "b"], left=True)
    assert to_argv(parsed) == ["p", "--name", "n", "-c", "5", "--items", "a", "b", "--left"]
    assert flags.parse_args(Example, parser, to_argv(parsed)) == parsed


def test_groups_and_exclusive_flags_are_kept(capsys: pytest.CaptureFixture[str]) -> None:
    parser = build_parser(Example, "prog", "an example")
    assert "extra" in [g.title for g in parser._action_groups]
    with pytest.raises(SystemExit):
        parser.parse_args(["p", "--name", "n", "--left", "--right"])
    assert "not allowed with argument" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        parser.parse_args(["p"])  # --name is required
    assert "--name" in capsys.readouterr().err


def _sweep_parsers() -> dict[str, argparse.ArgumentParser]:
    sub = next(a for a in sweep.build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


CLIS: list[tuple[str, type[Any], Any]] = [
    ("train", train_args.TrainArgs, train_args.build_parser),
    ("evaluate", evaluate.Args, evaluate.build_parser),
    ("push_to_hub", push_to_hub.Args, push_to_hub.build_parser),
    ("report", report_cli.Args, report_cli.build_parser),
    ("demo", demo.Args, demo.build_parser),
    *[
        (f"sweep {name}", cls, lambda name=name: _sweep_parsers()[name])
        for name, (cls, *_) in sweep.SUBCOMMANDS.items()
    ],
]


@pytest.mark.parametrize(("name", "cls", "make"), CLIS, ids=[c[0] for c in CLIS])
def test_every_cli_parser_is_its_dataclass(name: str, cls: type[Any], make: Any) -> None:
    # Every field of the arguments dataclass is a flag of the parser, with the field's default.
    actions = _actions(make())
    fields = {f.name: f for f in dataclasses.fields(cls)}
    assert set(actions) == set(fields), name
    for dest, action in actions.items():
        f = fields[dest]
        default = f.default_factory() if f.default_factory is not dataclasses.MISSING else f.default
        if default is not dataclasses.MISSING:
            assert action.default == default, (name, dest)


def test_a_new_field_is_a_new_flag_without_touching_a_parser() -> None:
    # The check above could fail: a field added without flag() is not on the command line.
    @dataclass(frozen=True)
    class Grown(Example):
        extra: int = flag("--extra", default=1)

    parser = argparse.ArgumentParser()
    add_flags(parser, Grown)
    assert "extra" in _actions(parser) and "not_a_flag" not in _actions(parser)
