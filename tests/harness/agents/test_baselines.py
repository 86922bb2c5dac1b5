"""The random and zero-action reference policies."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from harness.agents import baselines
from harness.agents.baselines import run_baseline
from harness.cli.errors import ConfigError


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


def test_cached_baselines_play_once_per_inputs_and_code(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(baselines.CACHE_ENV, str(tmp_path))
    played: list[tuple[Any, ...]] = []
    real = baselines.run_baseline

    def counting(*args: Any) -> baselines.EpisodeStats:
        played.append(args)
        return real(*args)

    monkeypatch.setattr(baselines, "run_baseline", counting)
    kwargs = {"action_repeat": 5}
    first = baselines.cached_baseline("random", "reach_site_features", 2, 5, kwargs)
    assert first == real("random", "reach_site_features", 2, 5, kwargs) and len(played) == 1
    # The same inputs again: read back, nothing played.
    assert baselines.cached_baseline("random", "reach_site_features", 2, 5, dict(kwargs)) == first
    assert len(played) == 1
    # Another episode count, seed, env setting or policy plays again.
    assert len(baselines.cached_baseline("random", "reach_site_features", 3, 5, kwargs).returns) == 3
    baselines.cached_baseline("random", "reach_site_features", 2, 6, kwargs)
    baselines.cached_baseline("random", "reach_site_features", 2, 5, {"action_repeat": 2})
    baselines.cached_baseline("zero", "reach_site_features", 2, 5, kwargs)
    assert len(played) == 5
    # A change of the env code (its digest) plays again; so does an unreadable file.
    monkeypatch.setattr(baselines, "code_digest", lambda: "another version")
    baselines.cached_baseline("random", "reach_site_features", 2, 5, kwargs)
    assert len(played) == 6
    for path in (tmp_path / "baselines").glob("*.json"):
        path.write_text("{torn")
    assert baselines.cached_baseline("random", "reach_site_features", 2, 5, kwargs) == first
    assert len(played) == 7
    assert baselines.cached_baseline("random", "reach_site_features", 2, 5, kwargs) == first
    assert len(played) == 7


def test_the_code_digest_follows_the_env_code() -> None:
    digest = baselines.code_digest()
    assert digest == baselines.code_digest() and len(digest) == 64
