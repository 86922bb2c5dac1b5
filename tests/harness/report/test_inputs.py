"""Damaged inputs to harness.report are one line naming the file, never a traceback (issue 42.3)."""

from __future__ import annotations

from pathlib import Path

import pytest

from harness.report.cli import main
from harness.report.runs import read_monitor
from tests.harness.report.test_report import make_run

TASK = "reach_site_features"


def _one_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    return err[0]


def test_a_garbage_monitor_row_is_one_line_naming_file_and_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = make_run(tmp_path / "logs", "td3", TASK, 0, [(1.0, 125)] * 3, evals=[(375, [1.0])])
    monitor = folder / "0.monitor.csv"
    lines = monitor.read_text().splitlines()
    lines[3] = "garbage,,x"
    monitor.write_text("\n".join(lines) + "\n")
    assert main(["-f", str(tmp_path / "logs"), "-o", str(tmp_path / "out"), "--baseline-episodes", "0"]) == 2
    line = _one_line(capsys)
    assert "0.monitor.csv' line 4: not a monitor row" in line


def test_a_row_still_being_written_is_left_out(tmp_path: Path) -> None:
    folder = make_run(tmp_path / "logs", "td3", TASK, 0, [(1.0, 125)] * 3)
    monitor = folder / "0.monitor.csv"
    monitor.write_text(monitor.read_text() + "7.5,12")  # no newline yet: the run is writing it
    returns, ends = read_monitor(folder)
    assert list(returns) == [1.0, 1.0, 1.0] and list(ends) == [125, 250, 375]


def test_a_garbage_paper_csv_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    make_run(tmp_path / "logs", "td3", TASK, 0, [(1.0, 125)] * 3, evals=[(375, [1.0])])
    paper = tmp_path / "paper.csv"
    paper.write_text("task,algo,mer_mean,mer_std\nreach_site,sac,not-a-number,1\n")
    argv = ["-f", str(tmp_path / "logs"), "-o", str(tmp_path / "out"), "--baseline-episodes", "0"]
    assert main([*argv, "--paper-csv", str(paper)]) == 2
    assert "paper.csv' line 2: expected columns task, algo, mer_mean, mer_std" in _one_line(capsys)
