"""``--help`` says each flag's default once, and only where it says something (issue 41)."""

from __future__ import annotations

import argparse
import re

import pytest

from harness import evaluate, train
from harness.cli.flags import HelpFormatter


def _help(parser: argparse.ArgumentParser, monkeypatch: pytest.MonkeyPatch) -> str:
    # One line per flag: argparse wraps at $COLUMNS.
    monkeypatch.setenv("COLUMNS", "1000")
    return parser.format_help()


def test_the_formatter_appends_a_default_once_and_never_none(monkeypatch: pytest.MonkeyPatch) -> None:
    p = argparse.ArgumentParser(formatter_class=HelpFormatter)
    p.add_argument("--count", type=int, default=500, help="how many")
    p.add_argument("--own", type=int, default=500, help="how many (default 500)")
    p.add_argument("--storage", default=None, help="where (default: SQLite in the log folder)")
    p.add_argument("--name", default=None, help="a name")
    p.add_argument("--folder", default="", help="a folder")
    p.add_argument("--tags", nargs="*", default=[], help="tags")
    p.add_argument("--switch", action="store_true", help="a switch")
    lines = {line.split()[0]: line for line in _help(p, monkeypatch).splitlines() if line.strip().startswith("--")}
    assert lines["--count"].endswith("how many (default: 500)")
    assert lines["--own"].endswith("how many (default 500)")
    assert lines["--storage"].endswith("where (default: SQLite in the log folder)")
    for flag, text in (("--name", "a name"), ("--folder", "a folder"), ("--tags", "tags"), ("--switch", "a switch")):
        assert lines[flag].endswith(text), lines[flag]


def test_train_help_has_no_repeated_or_empty_defaults(monkeypatch: pytest.MonkeyPatch) -> None:
    # Was: "trials of this process (default 500) (default: 500)", "(default: None)" on 15 flags.
    text = _help(train.build_parser(), monkeypatch)
    for line in text.splitlines():
        assert len(re.findall(r"\(default\b", line)) <= 1, line
        assert not re.search(r"\(default: (None|False|\[\])?\)", line), line
    assert "--n-trials N_TRIALS   trials of this process (default: 500)" in text
    assert "(default: 25000)" in text, "defaults that are values are still shown"


def test_evaluate_help_has_no_empty_defaults(monkeypatch: pytest.MonkeyPatch) -> None:
    text = _help(evaluate.build_parser(), monkeypatch)
    assert not re.search(r"\(default: (None|False|\[\])?\)", text)
    assert "seed of the first episode (default: 2000000)" in text


def test_every_other_cli_help_has_no_repeated_or_empty_defaults(monkeypatch: pytest.MonkeyPatch) -> None:
    from harness import push_to_hub, sweep
    from harness.report import cli as report_cli

    parser = sweep.build_parser()
    subparsers = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    parsers = [push_to_hub.build_parser(), report_cli.build_parser(), *subparsers.choices.values()]
    for p in parsers:
        for line in _help(p, monkeypatch).splitlines():
            assert len(re.findall(r"\(default\b", line)) <= 1, (p.prog, line)
            assert not re.search(r"\(default: (None|False|\[\])?\)", line), (p.prog, line)
