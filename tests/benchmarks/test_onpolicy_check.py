"""benchmarks/onpolicy_check.py on synthetic sweep folders whose measures are known by hand."""

from __future__ import annotations

from pathlib import Path

import pytest

from harness.cli.errors import ConfigError
from tests.benchmarks.test_device_tools import benchmark
from tests.harness.report.test_report import make_run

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
    assert (
        "- ppo on reach_site_features: tuned (20.1) above current (10.1) on last-3 over seeds 100, 101; intervals apart"
        in text
    )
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
    assert "tuned (5.0) above current (4.5) on last-3 over seeds 0, 1; intervals overlap" in check.check(
        [tuned, current], 3, 0, 0
    )
    with pytest.raises(ConfigError, match="3 evaluations, --last 4 needs at least 4"):
        check.check([tuned, current], 4, 0, 0)
    assert check.main([str(tmp_path / "missing")]) == 2


def test_the_verdict_compares_only_the_seeds_both_entries_finished(tmp_path: Path) -> None:
    check = benchmark("onpolicy_check")
    # tuned's seed 1 would lift its mean to 25 but current has not run seed 1 yet: seed 0 alone
    # decides (2 against 4), and the line names the seed still to come.
    tuned = _entry(tmp_path, "tuned", {0: [2, 2, 2], 1: [48, 48, 48]})
    current = _entry(tmp_path, "current", {0: [4, 4, 4]})
    text = check.check([tuned, current], 3, 0, 0)
    assert (
        "- ppo on reach_site_features: current (4.0) above tuned (2.0) on last-3 over seed 0; one seed, "
        "no interval; seed 1 not finished by both yet" in text
    )
    only_other = _entry(tmp_path / "b", "current", {5: [4, 4, 4]})
    assert "no seed finished by both entries yet; seeds 0, 1, 5 not finished by both yet" in check.check(
        [tuned, only_other], 3, 0, 0
    )
