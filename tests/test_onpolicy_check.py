"""benchmarks/onpolicy_check.py on synthetic sweep folders whose measures are known by hand."""

from __future__ import annotations

from pathlib import Path

import pytest

from harness.errors import ConfigError
from tests.test_device_tools import benchmark
from tests.test_report import make_run

TASK = "reach_site_features"
EPISODES = [(1.0, 125)]


def _entry(root: Path, name: str, per_seed: dict[int, list[float]]) -> Path:
    folder = root / name
    for seed, evals in per_seed.items():
        make_run(folder, "ppo", TASK, seed, EPISODES, evals=[(50_000 * (i + 1), [v, v]) for i, v in enumerate(evals)])
    return folder


def test_the_verdict_takes_the_mean_of_the_last_evaluations_not_the_final_one(tmp_path: Path) -> None:
    check = benchmark("onpolicy_check")
    # tuned: final 0 but last-3 means 20, 20.2; current: final 30 but last-3 means 10, 10.2.
    tuned = _entry(tmp_path, "tuned", {100: [0, 30, 30, 0], 101: [0, 30.6, 30, 0]})
    current = _entry(tmp_path, "current", {100: [0, 0, 0, 30], 101: [0, 0, 0.6, 30]})
    text = check.check([current, tuned], last=3, baseline_episodes=0, baseline_seed=0)
    assert (
        "| tuned | ppo | reach_site_features | 101 | 50k: 0.0, 100k: 30.6, 150k: 30.0, 200k: 0.0 | 0.0 | 20.2 |" in text
    )
    assert "- ppo on reach_site_features: tuned (20.1) above current (10.1) on last-3; intervals apart" in text
    # the final evaluation alone ranks them the other way
    assert (
        check.check([current, tuned], last=1, baseline_episodes=0, baseline_seed=0).count(
            "current (30.0) above tuned (0.0)"
        )
        == 1
    )


def test_overlapping_intervals_are_said_and_too_few_evaluations_refused(tmp_path: Path) -> None:
    check = benchmark("onpolicy_check")
    tuned = _entry(tmp_path, "tuned", {0: [10, 10, 10], 1: [0, 0, 0]})
    current = _entry(tmp_path, "current", {0: [4, 4, 4], 1: [5, 5, 5]})
    assert "tuned (5.0) above current (4.5) on last-3; intervals overlap" in check.check([tuned, current], 3, 0, 0)
    with pytest.raises(ConfigError, match="3 evaluations, --last 4 needs at least 4"):
        check.check([tuned, current], 4, 0, 0)
    assert check.main([str(tmp_path / "missing")]) == 2
