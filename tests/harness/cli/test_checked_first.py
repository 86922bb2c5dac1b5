"""Every CLI checks its flags before anything else, whatever there is to do (issue 25, point 4).

Each case gives one bad flag where the command would otherwise have little or nothing to do (an
empty or missing folder, a finished sweep, a run of 10 steps): the flag's error must come first,
as one ``error:`` line with exit code 2, and nothing may be written.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from harness import evaluate, push_to_hub, sweep, train
from harness.report import cli as report

SWEEP = str(Path(__file__).resolve().parents[3] / "benchmarks" / "sweeps" / "cpu_features.yml")

CASES: list[tuple[str, Callable[[list[str]], int], list[str], str]] = [
    ("report", report.main, ["-f", "{empty}", "-o", "{out}", "--baseline-episodes", "-1"],
     "--baseline-episodes must be an integer >= 0, got -1"),
    ("report", report.main, ["-f", "{missing}", "-o", "{out}", "--baseline-seed", "-3"],
     "--baseline-seed must be an integer in [0, "),
    ("report", report.main, ["-f", "{empty}", "-o", "{out}", "--iqm-tasks", "reach_sit"],
     "unknown task 'reach_sit'. Did you mean: 'reach_site'"),
    ("report", report.main, ["-f", "{empty}", "-o", "{out}", "--paper-csv", "{missing}.csv"],
     "--paper-csv"),
    ("sweep plan", sweep.main, ["plan", SWEEP, "--device", "gpu"],
     "--device must be one of ['cpu', 'cuda'], got 'gpu'"),
    ("sweep collect", sweep.main, ["collect", SWEEP, "-f", "{missing}", "--to", "{out}"], "does not exist"),
    ("sweep run", sweep.main, ["run", SWEEP, "-f", "{empty}", "--workers", "0", "--dry-run"],
     "--workers must be an integer >= 1, got 0"),
    ("train", train.main, ["--algo", "sac", "--env", "reach_site_features", "-n", "10", "-f", "{out}",
                           "--log-interval", "0"], "--log-interval (or -1: default, -2: none) must be an integer >= 1"),
    ("train", train.main, ["--algo", "sac", "--env", "reach_site_features", "-n", "10", "-f", "{out}",
                           "--verbose", "3"], "--verbose must be 0, 1 or 2, got 3"),
    ("train", train.main, ["--algo", "sac", "--env", "reach_site_features", "-n", "10", "-f", "{out}",
                           "--num-threads", "-2"], "--num-threads must be an integer >= -1, got -2"),
    ("evaluate", evaluate.main, ["--algo", "random", "--env", "reach_site_features", "-n", "1", "--fps", "0"],
     "--fps must be an integer >= 1, got 0"),
    ("push_to_hub", push_to_hub.main, ["--algo", "sac", "--env", "reach_site_features", "-f", "{empty}",
                                       "--repo-id", "a/b", "--video-length", "-1"],
     "--video-length must be an integer >= 0, got -1"),
]  # fmt: skip


@pytest.mark.parametrize(("name", "main", "argv", "message"), CASES, ids=[f"{c[0]}:{c[3][:24]}" for c in CASES])
def test_a_bad_flag_is_refused_first(
    name: str,
    main: Callable[[list[str]], int],
    argv: list[str],
    message: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    (tmp_path / "empty").mkdir()
    names = {"empty": tmp_path / "empty", "missing": tmp_path / "missing", "out": tmp_path / "out"}
    assert main([a.format(**names) for a in argv]) == 2, name
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and message in err[0], err
    assert not (tmp_path / "out").exists(), "nothing written"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty"]
