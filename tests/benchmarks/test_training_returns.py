"""benchmarks/training_returns.py on a synthetic sweep folder whose figures are known by hand."""

from __future__ import annotations

from pathlib import Path

import pytest

from harness.cli.errors import ConfigError
from tests.benchmarks.test_device_tools import benchmark
from tests.harness.report.test_report import make_run

TASK = "reach_site_features"


def test_first_and_last_episodes_and_the_evaluations_are_those_of_the_run(tmp_path: Path) -> None:
    tool = benchmark("training_returns")
    # 6 episodes: first 2 score 0 and 100 (mean 50, median 50, one above 60), last 2 score 10 and 70.
    episodes = [(0.0, 125), (100.0, 125), (5.0, 125), (5.0, 125), (10.0, 125), (70.0, 125)]
    evals = [(50_000, [2.0, 4.0]), (100_000, [9.0, 9.0]), (150_000, [0.0, 0.0]), (200_000, [6.0, 6.0])]
    make_run(tmp_path, "trpo", TASK, 3, episodes, evals=evals)
    make_run(tmp_path, "trpo", "reach_duplo_features", 3, episodes, evals=evals)
    text = tool.table(tmp_path, TASK, episodes=2, above=60)
    # best 9, last three (9 + 0 + 6) / 3 = 5, last 6; the reach_duplo run is not listed
    assert text.count("| TRPO |") == 1
    assert "| TRPO | 3 | 6 | 50.0 / 40.0 | 50.0 / 40.0 | 50% / 50% | 9.0 | 5.0 | 6.0 |" in text
    with pytest.raises(ConfigError, match="6 training episodes, fewer than 2 x --episodes 4"):
        tool.table(tmp_path, TASK, episodes=4, above=60)
    with pytest.raises(ConfigError, match="tasks there: reach_duplo_features, reach_site_features"):
        tool.table(tmp_path, "reach_sit", episodes=2, above=60)
    assert tool.main(["-f", str(tmp_path), "--task", TASK, "--episodes", "0"]) == 2


def test_per_steps_blocks_hold_the_episodes_that_ended_in_them(tmp_path: Path) -> None:
    tool = benchmark("training_returns")
    # episode ends at 125, 250, 375, 500, 625, 750: blocks of 250 hold (0, 100), (5, 5), (10, 70)
    episodes = [(0.0, 125), (100.0, 125), (5.0, 125), (5.0, 125), (10.0, 125), (70.0, 125)]
    make_run(tmp_path, "ppo", TASK, 0, episodes)
    # a longer run: ends at 400, 800, 1100 of 1100 steps; none ends in (500, 750], and the partial
    # block (1000, 1250] is left out: no fifth column, and its 3.0 is in no block
    make_run(tmp_path, "ppo", TASK, 1, [(8.0, 400), (2.0, 400), (3.0, 300)])
    text = tool.table(tmp_path, TASK, episodes=1, above=60, per_steps=250)
    assert "| algo | seed | 250 | 500 | 750 | 1k |" in text
    assert "| PPO | 0 | 50.0 | 5.0 | 40.0 | n/a |" in text
    assert "| PPO | 1 | n/a | 8.0 | n/a | 2.0 |" in text
    assert "each block" not in tool.table(tmp_path, TASK, episodes=1, above=60)
    assert tool.step_label(100_000) == "100k" and tool.step_label(1_000_000) == "1M"
    assert tool.step_label(1_500_000) == "1.5M"
    assert tool.main(["-f", str(tmp_path), "--task", TASK, "--episodes", "1", "--per-steps", "0"]) == 2
    with pytest.raises(ConfigError, match="--per-steps 2000 is longer than every run"):
        tool.table(tmp_path, TASK, episodes=1, above=60, per_steps=2000)
