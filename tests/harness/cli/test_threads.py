"""``--num-threads``: one rule for every CLI (harness.cli.threads), shown in ``--help`` and recorded."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import torch
import yaml

from harness.cli import threads
from harness.cli.errors import ConfigError
from harness.train import build_parser
from harness.train import main as train_main


@pytest.mark.parametrize(
    ("value", "task", "expected"),
    [
        (0, "reach_site_features", 1),  # auto: small MLPs gain nothing from a second thread
        (0, "reach_site", None),  # auto: pixel runs keep torch's default (every core)
        (-1, "reach_site_features", None),  # torch's default, as rl-zoo's -1
        (3, "reach_site", 3),
    ],
)
def test_threads_for(value: int, task: str, expected: int | None) -> None:
    assert threads.threads_for(value, task) == expected


def test_a_value_below_minus_one_is_refused() -> None:
    with pytest.raises(ConfigError, match="--num-threads must be an integer >= -1"):
        threads.threads_for(-2, "reach_site")


@pytest.mark.parametrize("module", ["harness.train", "harness.evaluate", "harness.push_to_hub"])
def test_help_shows_the_defaults(module: str) -> None:
    import importlib

    text = importlib.import_module(module).build_parser().format_help()
    assert "0 = auto" in text and "(default: 0)" in " ".join(text.split())


def test_train_help_names_the_budget_and_seed_defaults() -> None:
    text = " ".join(build_parser().format_help().split())
    assert "(-1: the entry's n_timesteps) (default: -1)" in text
    assert "--eval-freq EVAL_FREQ evaluate every N steps (<= 0: never) (default: 25000)" in text


def test_a_drawn_seed_is_printed_and_recorded_and_auto_threads_is_one(tmp_path: Path, capsys: Any) -> None:
    before = torch.get_num_threads()
    args = ["--algo", "ppo", "--env", "reach_site_features", "-n", "64", "-f", str(tmp_path), "--verbose", "0"]
    args += ["--eval-freq", "-1", "-params", "n_steps:64", "batch_size:32", "n_epochs:1"]
    try:
        assert train_main(args) == 0
        assert torch.get_num_threads() == 1
    finally:
        torch.set_num_threads(before)
    record = yaml.safe_load(
        (tmp_path / "ppo" / "reach_site_features_1" / "reach_site_features" / "run.yml").read_text()
    )
    err = capsys.readouterr().err
    assert f"Seed {record['seed']} (drawn" in err
    assert record["machine"]["torch_threads"] == 1
