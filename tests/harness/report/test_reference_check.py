"""harness.report's comparison with the published DrQ-v2 curve, by the rule cpu_drqv2_pixels.yml declares."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from harness.report import build, reference_check, reference_curves
from harness.report.runs import group, load_runs
from harness.report.stats import Cell
from tests.harness.report.test_report import make_run

CURVE = reference_curves.CURVES[0]
#: The reference's ten seeds at 300k frames (curves/dmc_reach_duplo.csv): mean 87.5, range 40.4-134.7.
REF_300K_MEAN = 87.5


def _baselines(random_high: float = 13.6) -> dict[str, Cell]:
    # Cells whose 95% t-interval's upper end is about random_high (random) and 0 (zero).
    n = 30
    half = random_high - 6.5
    from scipy import stats

    std = half / float(stats.t.ppf(0.975, n - 1)) * np.sqrt(n) * np.sqrt((n - 1) / n)
    return {"random": Cell(6.5, float(std), n, unit="episodes"), "zero": Cell(0.0, 0.0, n, unit="episodes")}


def _run(logs: Path, seed: int, episodes: list[float], **config_changes: Any) -> Path:
    # Evaluations every 10k agent steps up to 150k (300k frames at action repeat 2): the first
    # fourteen score 1.0 on every episode, the last one the given episodes.
    evals = [(step, [1.0] * len(episodes)) for step in range(10_000, 150_000, 10_000)]
    evals.append((150_000, episodes))
    folder = make_run(logs, "drqv2", "reach_duplo", seed, [(1.0, 125)] * 8, evals=evals)
    config: dict[str, Any] = {"policy": "CnnPolicy", "policy_kwargs": {}}
    for key, value in reference_curves.REFERENCE_SETTINGS.items():
        _, _, inner = key.partition(".")
        config["policy_kwargs" if inner else key] = {**config["policy_kwargs"], inner: value} if inner else value
    config.update(config_changes)
    (folder / "reach_duplo" / "config.yml").write_text(yaml.safe_dump(config))
    record = yaml.safe_load((folder / "reach_duplo" / "run.yml").read_text())
    record["env"].update(reference_curves.REFERENCE_ENV)
    record["num_timesteps"] = 150_000
    (folder / "reach_duplo" / "run.yml").write_text(yaml.safe_dump(record))
    return folder


def _compare(
    logs: Path, window: int = 1, baselines: dict[str, Cell] | None = None
) -> reference_check.ReferenceComparison:
    grouped = group(load_runs(logs)[0])
    return reference_check.compare(
        "reach_duplo",
        grouped["reach_duplo"]["drqv2"],
        CURVE,
        150_000,
        window,
        _baselines() if baselines is None else baselines,
    )


def test_seeds_inside_the_references_range_and_above_both_baselines_reproduce_it(tmp_path: Path) -> None:
    for seed, centre in enumerate((80.0, 90.0, 100.0)):
        _run(tmp_path, seed, [centre - 5, centre + 5] * 5)
    c = _compare(tmp_path)
    assert c.frame == 300_000 and c.reference_frames == (300_000,)
    assert len(c.reference) == 10 and np.mean(c.reference) == pytest.approx(REF_300K_MEAN, abs=0.06)
    assert min(c.reference) == pytest.approx(40.4, abs=0.06) and max(c.reference) == pytest.approx(134.7, abs=0.06)
    assert c.mean == pytest.approx(90.0) and c.within
    assert c.baseline_high["random"] == pytest.approx(13.6, abs=1e-6) and c.baseline_high["zero"] == 0.0
    assert all(c.beats(s) for s in c.seeds) and c.verdict == "reproduces"
    text = reference_check.markdown([c])
    assert (
        "**reproduces**" in text and "| ours | 3 | 90.0 [" in text and "| reference | 10 | 87.5 [64.6, 110.5]" in text
    )


def test_a_mean_below_the_references_range_fails_a_and_low_seeds_fail_b(tmp_path: Path) -> None:
    for seed, centre in enumerate((10.0, 12.0, 14.0)):
        _run(tmp_path, seed, [centre - 1, centre + 1] * 5)
    c = _compare(tmp_path)
    assert not c.within
    # 10 +- 1 and 12 +- 1 lie below random's 13.6; 14 +- 1 over 10 episodes: [13.25, 14.75], not wholly above
    assert [c.beats(s) for s in c.seeds] == [False, False, False]
    assert c.verdict == "does not ((a) and (b) fails)"


def test_one_seed_whose_episodes_straddle_a_baseline_fails_b_alone(tmp_path: Path) -> None:
    _run(tmp_path, 0, [85.0, 95.0] * 5)
    _run(tmp_path, 1, [0.0] * 7 + [300.0] * 3)  # mean 90, but its episodes' interval reaches below 13.6
    _run(tmp_path, 2, [95.0, 105.0] * 5)
    c = _compare(tmp_path)
    assert c.within and [c.beats(s) for s in c.seeds] == [True, False, True]
    assert c.verdict == "does not ((b) fails)"


def test_a_window_averages_the_same_number_of_points_on_both_sides(tmp_path: Path) -> None:
    for seed in range(3):
        _run(tmp_path, seed, [91.0] * 10)
    c = _compare(tmp_path, window=3)
    assert c.reference_frames == (260_000, 280_000, 300_000)
    # the reference's means there: 56.5, 68.2, 87.5; ours: (1 + 1 + 91) / 3 = 31
    assert np.mean(c.reference) == pytest.approx((56.5 + 68.2 + 87.5) / 3, abs=0.1)
    assert c.mean == pytest.approx(31.0) and len(c.seeds[0].episodes) == 30


def test_without_baselines_the_rule_is_not_decided(tmp_path: Path) -> None:
    for seed in range(3):
        _run(tmp_path, seed, [90.0] * 10)
    assert _compare(tmp_path, baselines={}).verdict == "not decided (no baselines played)"


def test_the_report_writes_the_verdict_into_final_md_and_draws_reference_png(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    logs = tmp_path / "logs"
    for seed, centre in enumerate((80.0, 90.0, 100.0)):
        _run(logs, seed, [centre - 5, centre + 5] * 5)
    monkeypatch.setattr(build, "baseline_cells", lambda grouped, n, seed: ({"reach_duplo": _baselines()}, []))
    build.build_report(logs, tmp_path / "out", baseline_episodes=30)
    final = (tmp_path / "out" / "final.md").read_text()
    assert "## Against the published reference curve" in final and "300000 frames: **reproduces**" in final
    assert (tmp_path / "out" / "reference.png").stat().st_size > 10_000
    assert "reference.png" in (tmp_path / "out" / "report.md").read_text()
    # Runs at another learning rate are not compared (no band, no verdict, no figure).
    other = tmp_path / "other"
    for seed in range(3):
        _run(other, seed, [90.0] * 10, learning_rate=3.0e-4)
    build.build_report(other, tmp_path / "out2", baseline_episodes=30)
    assert "published reference" not in (tmp_path / "out2" / "final.md").read_text()
    assert not (tmp_path / "out2" / "reference.png").exists()
