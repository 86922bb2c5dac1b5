"""benchmarks/drqv2_vs_reference.py: our updates grouped into the reference logger's episode rows."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from tests.benchmarks.test_device_tools import benchmark


def _write(path: Path, rows: list[dict[str, float]]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def test_updates_are_averaged_per_episode_and_seed_phase_episodes_are_left_out(tmp_path: Path) -> None:
    tool = benchmark("drqv2_vs_reference")
    ours = tmp_path / "ours" / "drqv2" / "reach_duplo_1"
    # Three 125-step episodes; updates at steps 200 and 250 (episode 2), 252 (episode 3).
    monitor = ours / "0.monitor.csv"
    monitor.parent.mkdir(parents=True)
    monitor.write_text('#{"t_start": 0}\nr,l,t\n1.0,125,1\n2.0,125,2\n3.0,125,3\n')
    keys = ("batch_reward", "critic_target_q", "critic_q1", "critic_loss", "actor_loss", "stddev")
    updates = [{"step": s, **dict.fromkeys(keys, v)} for s, v in ((200, 1.0), (250, 3.0), (252, 10.0))]
    _write(ours / "updates.csv", updates)
    rows = tool._ours_episodes(tmp_path / "ours")
    assert [r["frame"] for r in rows] == [500.0, 750.0]  # the first episode had no update
    assert [r["episode_reward"] for r in rows] == [2.0, 3.0]
    assert [r["critic_q1"] for r in rows] == [2.0, 10.0]


def test_reference_rows_get_the_schedules_std_at_the_episodes_middle(tmp_path: Path) -> None:
    tool = benchmark("drqv2_vs_reference")
    row = {"frame": 4250.0, "episode_reward": 1.5, **dict.fromkeys(tool.COLUMNS[1:-1], 0.5)}
    _write(tmp_path / "train.csv", [row])
    (out,) = tool._reference_episodes(tmp_path)
    assert out["episode_reward"] == 1.5
    assert out["stddev"] == pytest.approx(1.0 - 0.9 * (2125 - 62.5) / 500_000)


def test_a_budget_inside_the_seed_phase_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    tool = benchmark("drqv2_vs_reference")
    with pytest.raises(SystemExit) as refused:
        tool.main(["ours", "--frames", "4000", "--out", "x"])
    assert refused.value.code == 2 and "seed phase" in capsys.readouterr().err
