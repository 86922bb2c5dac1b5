"""The random and zero-action reference policies."""

from __future__ import annotations

import pytest

from harness.baselines import run_baseline
from harness.errors import ConfigError


def test_baselines_are_reproducible_and_differ() -> None:
    a = run_baseline("random", "reach_site_features", 2, seed=5, env_kwargs={"action_repeat": 5})
    b = run_baseline("random", "reach_site_features", 2, seed=5, env_kwargs={"action_repeat": 5})
    zero = run_baseline("zero", "reach_site_features", 2, seed=5, env_kwargs={"action_repeat": 5})
    assert a == b
    assert a.lengths == (50, 50)
    assert a.returns != zero.returns
    assert all(0 <= r <= 250 for r in a.returns + zero.returns)


def test_unknown_baseline() -> None:
    with pytest.raises(
        ConfigError,
        match=r"the baseline policy must be one of \['random', 'zero'\], got 'randm'\. Did you mean: 'random'",
    ):
        run_baseline("randm", "reach_site_features", 1, seed=0)


def test_demo_plays_an_episode(capsys: pytest.CaptureFixture[str]) -> None:
    from harness.demo import main

    assert main(["--skip-build-all", "--task", "reach_site_features"]) == 0
    assert "reach_site_features: random policy, seed 0: return" in capsys.readouterr().out
    assert main(["--skip-build-all", "--task", "reach_sit"]) == 2
    assert "Did you mean: 'reach_site'" in capsys.readouterr().err
