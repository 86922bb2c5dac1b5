"""python -m harness.report --run: one run's curves and evaluations, finished or not, in seconds."""

from __future__ import annotations

from pathlib import Path

import pytest

from harness.report.cli import main
from tests.harness.report.test_reference_check import _run
from tests.harness.report.test_report import make_run


def test_one_unfinished_run_gets_its_evaluation_table_and_figure(tmp_path: Path) -> None:
    folder = make_run(
        tmp_path / "logs", "td3", "reach_site_features", 0, [(1.0, 125), (3.0, 125)],
        evals=[(100, [2.0, 4.0]), (200, [5.0, 7.0])], status="running",
    )  # fmt: skip
    assert main(["--run", str(folder), "-o", str(tmp_path / "out")]) == 0
    text = (tmp_path / "out" / "run.md").read_text()
    # make_run records action repeat 2: frames are twice the agent steps
    assert "status: running" in text and "| 100 | 200 | 3.00 | 2 | 2.00 | 4.00 |" in text
    assert "| 200 | 400 | 6.00 | 2 | 5.00 | 7.00 |" in text
    assert "baseline" not in text and "reference" not in text  # none asked for, none that applies
    assert (tmp_path / "out" / "run.png").stat().st_size > 10_000


def test_a_drqv2_run_at_the_references_settings_is_placed_against_its_seeds(tmp_path: Path) -> None:
    folder = _run(tmp_path / "logs", 0, [50.0] * 10)
    assert main(["--run", str(folder), "-o", str(tmp_path / "out")]) == 0
    text = (tmp_path / "out" / "run.md").read_text()
    # 1.0 at 20k frames: inside the reference's range there (0.0 to 9.6 or so); 50 at 300k: inside 40.4-134.7
    assert "| 10000 | 20000 | 1.0 |" in text and "| 150000 | 300000 | 50.0 | 87.5 | 40.4 to 134.7 | inside |" in text
    # under 1, three decimals: the lowest reference seed at 120k frames is 0.031, not "0.0"
    assert "| 60000 | 120000 | 1.0 | 24.4 | 0.031 to 61.8 | inside |" in text


def test_a_return_under_1_keeps_the_digits_its_comparison_needs(tmp_path: Path) -> None:
    # 0.026 at 300k frames, below the reference's range there: one decimal would print "0.0"
    folder = _run(tmp_path / "logs", 0, [0.026] * 10)
    assert main(["--run", str(folder), "-o", str(tmp_path / "out")]) == 0
    text = (tmp_path / "out" / "run.md").read_text()
    assert "| 150000 | 300000 | 0.026 | 87.5 | 40.4 to 134.7 | below the range |" in text


def test_bad_run_arguments_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "empty").mkdir()
    assert main(["--run", str(tmp_path / "empty"), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert "not a run folder" in err and "\n" not in err and "Traceback" not in err
    assert main(["--run", str(tmp_path / "missing"), "-o", str(tmp_path / "out")]) == 2
    assert "does not exist" in capsys.readouterr().err
    with pytest.raises(SystemExit) as both:
        main(["--run", str(tmp_path / "empty"), "-f", str(tmp_path), "-o", str(tmp_path / "out")])
    assert both.value.code == 2
