"""The random and zero-action reference policies."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from harness.agents import baselines
from harness.agents.baselines import run_baseline
from harness.cli.errors import ConfigError
from wrappers.errors import EnvConfigError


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


#: reach_site episodes with large baseline returns (results/cpu_features/hub/index.yml): zero's
#: episode seeded 2000023 returns 119.8, random's seeded 2000001 6.5.
LARGE_RETURNS = (("zero", 2_000_023), ("random", 2_000_001))


@pytest.mark.parametrize(("policy", "seed"), LARGE_RETURNS)
def test_a_pixel_tasks_baseline_is_its_features_twins_return_for_return(policy: str, seed: int) -> None:
    # Why the estimate plays a pixel task's baselines without rendering (baselines.played_as): the
    # actions ignore the observation, and the observation changes no physics, reward or start.
    pixels = {"observation": "pixels", "frame_stack": 3, "action_repeat": 2, "render_quality": "fast"}
    rendered = run_baseline(policy, "reach_site", 1, seed, pixels)
    assert rendered.returns[0] > 5, "an episode where a difference would show"
    assert run_baseline(policy, "reach_site_features", 1, seed, {"action_repeat": 2}) == rendered


def test_the_estimate_plays_a_pixel_task_on_its_twin(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(baselines.CACHE_ENV, str(tmp_path))
    played: list[tuple[Any, ...]] = []

    def recording(*args: Any) -> baselines.EpisodeStats:
        played.append(args)
        return baselines.EpisodeStats((1.0,), (125,))

    monkeypatch.setattr(baselines, "run_baseline", recording)
    pixels = {"observation": "pixels", "frame_stack": 3, "action_repeat": 2}
    baselines.cached_baseline("zero", "reach_duplo", 1, 7, pixels)
    assert played == [("zero", "reach_duplo_features", 1, 7, {"action_repeat": 2})]
    # The twin's own estimate with the same action repeat is the same entry: nothing plays.
    baselines.cached_baseline("zero", "reach_duplo_features", 1, 7, {"action_repeat": 2, "frame_stack": 1})
    assert len(played) == 1
    # Settings the pixel task refuses are refused, not dropped with the rest.
    with pytest.raises(EnvConfigError, match="frame_stack"):
        baselines.cached_baseline("zero", "reach_duplo", 1, 7, {"frame_stack": 0})
