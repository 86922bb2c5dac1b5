"""Seeds, W&B settings and devices are checked before anything starts, in train and in sweeps (issue 42.4)."""

from __future__ import annotations

import shutil
import signal
from pathlib import Path

import pytest
import torch

from harness import sweep, train
from tests.sweep_helpers import write_sweep

TASK = "reach_site_features"


def _one_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    return err[0]


def test_train_refuses_a_seed_beyond_the_range_in_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["--algo", "td3", "--env", TASK, "-f", str(tmp_path / "logs"), "--seed", str(2**32)]
    assert train.main(argv) == 2
    assert "--seed must be at most 2147483647" in _one_line(capsys)
    assert not (tmp_path / "logs").exists()


def test_train_refuses_a_wandb_mode_or_project_wandb_would_refuse(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("wandb")
    argv = ["--algo", "td3", "--env", TASK, "-f", str(tmp_path / "logs"), "--track"]
    monkeypatch.setenv("WANDB_MODE", "ofline")
    assert train.main(argv) == 2
    line = _one_line(capsys)
    assert "WANDB_MODE must be one of" in line and "Did you mean: 'offline'" in line
    monkeypatch.setenv("WANDB_MODE", "offline")
    assert train.main([*argv, "--wandb-project-name", "team/project"]) == 2
    assert "'team/project': W&B refuses it (it contains /)" in _one_line(capsys)
    assert not (tmp_path / "logs").exists()


def test_a_sweep_file_is_checked_for_seeds_and_project_before_any_worker(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    big = write_sweep(tmp_path, file_name="big", seeds=[0, 2**31])
    for command in (["plan", str(big)], ["run", str(big), "-f", str(tmp_path / "logs"), "--dry-run"]):
        assert sweep.main(command) == 2
        assert "a seed is at most 2147483647 (2^31 - 1), got 2147483648" in _one_line(capsys)
    slash = write_sweep(tmp_path, file_name="slash", track={"project": "a:b"})
    assert sweep.main(["plan", str(slash)]) == 2
    assert "track.project 'a:b': W&B refuses it (it contains :)" in _one_line(capsys)
    assert not (tmp_path / "logs").exists()


@pytest.mark.skipif(torch.cuda.is_available(), reason="checks a machine without CUDA")
def test_a_local_sweep_on_cuda_without_one_is_refused_before_any_worker(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_sweep(tmp_path, device="cuda")
    assert sweep.main(["run", str(path), "-f", str(tmp_path / "logs"), "--dry-run"]) == 2
    assert "device cuda: CUDA is not available here" in _one_line(capsys)
    assert not (tmp_path / "logs").exists()


def test_a_batch_larger_than_the_replay_buffer_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = [
        "--algo",
        "sac",
        "--env",
        TASK,
        "-f",
        str(tmp_path / "logs"),
        "-params",
        "buffer_size:100",
        "batch_size:512",
    ]
    assert train.main(argv) == 2
    assert "sac: batch_size 512 is larger than buffer_size 100" in _one_line(capsys)
    # SAC's own default batch (256) against a small buffer, too.
    assert train.main([*argv[:-1]]) == 2
    assert "batch_size 256 is larger than buffer_size 100" in _one_line(capsys)
    assert not (tmp_path / "logs").exists()


def test_summarising_a_study_that_does_not_exist_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # Issue 42: --n-trials 0 with a mistyped journal path created an empty study and exited 0.
    typo = tmp_path / "studies" / "sac-reach.log"
    argv = ["--algo", "sac", "--env", TASK, "-optimize", "-n", "300", "--n-trials", "0", "-f", str(tmp_path / "logs")]
    assert train.main([*argv, "--storage", str(typo)]) == 2
    assert f"--storage {str(typo)!r}: no such journal file" in _one_line(capsys)
    assert not typo.exists()
    # An existing storage without that study: named, nothing created in it.
    import optuna

    other = tmp_path / "other.db"
    optuna.create_study(storage=f"sqlite:///{other}", study_name="something-else")
    assert train.main([*argv, "--storage", f"sqlite:///{other}"]) == 2
    assert "--n-trials 0: no study 'sac-reach_site_features' in" in _one_line(capsys)
    assert [s.study_name for s in optuna.get_all_study_summaries(f"sqlite:///{other}")] == ["something-else"]


def test_continuing_a_model_of_another_task_is_one_line_and_leaves_no_run_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Issue 42: SB3's "Observation spaces do not match" traceback, and a run folder left behind
    # (0.monitor.csv) that took the next run number.
    root = Path(__file__).resolve().parents[3]
    model = root / "results" / "cpu_features" / "hub" / "td3-reach_site_features" / "td3-reach_site_features.zip"
    logs = tmp_path / "logs"
    argv = ["--algo", "td3", "--env", "lift_brick_features", "-n", "10", "-f", str(logs)]
    assert train.main([*argv, "-i", str(model)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    # Its record names its task: refused by name before anything is built.
    assert err[-1].startswith("error: -i ") and "its run trained on reach_site_features" in err[-1], err
    # A bare zip (no record beside it): refused by its observation space once the env exists.
    bare = tmp_path / "bare.zip"
    shutil.copy(model, bare)
    assert train.main([*argv, "-i", str(bare)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("error: -i ") and "does not fit lift_brick_features" in err[-1], err
    assert "Traceback" not in "\n".join(err)
    assert not list(logs.glob("td3/lift_brick_features_*"))


@pytest.mark.parametrize("flag", ["-tb", "-f"])
def test_an_output_folder_under_a_file_is_one_line_and_leaves_no_run_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], flag: str
) -> None:
    # Issue 42: -tb under a file failed once the run folder existed, leaving run.yml at "running".
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    logs = tmp_path / "logs"
    folders = {"-tb": [str(blocker / "tb"), "-f", str(logs)], "-f": [str(blocker / "logs")]}
    argv = ["--algo", "ppo", "--env", TASK, "-n", "64", "--seed", "0", flag, *folders[flag]]
    assert train.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith(f"error: {flag}") and "is a file where a folder is expected" in err[-1], err
    assert not logs.exists() and not (blocker.parent / "logs").exists()


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_a_worker_signalled_while_starting_stops_cleanly(tmp_path: Path, signum: int) -> None:
    # Issue 42.5: a stop signal during a worker's first seconds (its imports) killed it (exit -15,
    # "killed or crashed") or raised a traceback; it must exit as stopped (3), resumable.
    import subprocess
    import time

    from tests.sweep_helpers import ROOT, sweep_cmd

    sweep_file = write_sweep(tmp_path, seeds=[0])
    root = tmp_path / "logs" / "tiny"
    cmd = sweep_cmd("worker", str(sweep_file), "--run", "ppo/reach_site_features/0", "--sweep-root", str(root))
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # As soon as the process catches SIGTERM (Python catches SIGINT from its start on; the early
    # handlers take all four at once, in the module's first lines), while its imports still run.
    deadline = time.time() + 30
    while time.time() < deadline and proc.poll() is None:
        caught = next(line for line in Path(f"/proc/{proc.pid}/status").read_text().splitlines() if "SigCgt" in line)
        if int(caught.split()[1], 16) >> (signal.SIGTERM - 1) & 1:
            break
        time.sleep(0.005)
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 3, (proc.returncode, err[-2000:])
    assert "while starting" in err and "Traceback" not in err
    assert not (root / "ppo" / "reach_site_features_1" / "0.monitor.csv").exists()
