"""Sweeps: sweep files, the CLI's bad-input cases, exact resume after kill -9, the local pool."""

from __future__ import annotations

import contextlib
import json
import os
import random
import shlex
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from harness.run.resume import latest_checkpoint, load_state
from harness.sweep import main
from harness.sweeps.spec import load_sweep, speed_digest
from tests.sweep_helpers import (
    ROOT,
    TINY_PARAMS,
    assert_same_run,
    assert_same_stats,
    run_sweep,
    sweep_cmd,
    write_sweep,
)

SWEEPS = ROOT / "benchmarks" / "sweeps"


# --------------------------------------------------------------------------- sweep files


def test_shipped_sweep_files_resolve_every_run() -> None:
    paper = load_sweep(SWEEPS / "paper.yml")
    assert len(paper.runs) == 7 * 9 * 5
    assert {r.protocol for r in paper.runs} == {"paper"}
    drq = next(r for r in paper.runs if r.algo == "drqv2")
    sac = next(r for r in paper.runs if r.algo == "sac")
    # The paper's budgets are matched in control steps: DrQ-v2 at action repeat 2.
    assert drq.n_timesteps * drq.action_repeat == sac.n_timesteps * sac.action_repeat == 400_000
    assert len(load_sweep(SWEEPS / "default.yml").runs) == 315
    cpu = load_sweep(SWEEPS / "cpu_features.yml")
    assert len(cpu.runs) == 6 * 3 * 3 and {r.n_timesteps for r in cpu.runs} == {100_000}
    assert {r.eval["freq"] for r in cpu.runs} == {10_000} and {r.eval["episodes"] for r in cpu.runs} == {10}
    smoke = load_sweep(SWEEPS / "smoke.yml")
    assert smoke.runs and all(r.n_timesteps <= 1000 for r in smoke.runs)
    # Launch order: every cell once (seed 0) before any second seed.
    assert [r.seed for r in cpu.runs[:18]] == [0] * 18


def test_run_folders_follow_rl_zoo_layout(tmp_path: Path) -> None:
    sweep = load_sweep(write_sweep(tmp_path))
    run = sweep.runs[1]
    assert run.folder(tmp_path / "tiny") == tmp_path / "tiny" / "ppo" / "reach_site_features_2"
    assert run.run_id == "ppo/reach_site_features/1"
    train_args = run.flags(tmp_path / "tiny").to_argv()
    assert train_args[:6] == ["--algo", "ppo", "--env", "reach_site_features", "-n", str(run.n_timesteps)]


def test_plan_uses_measured_speeds_and_says_what_is_not_measured(tmp_path: Path, capsys: Any) -> None:
    speeds = tmp_path / "speeds.yml"
    speeds.write_text("machine: test box\nspeeds:\n  cpu:\n    default: {features: {ppo: 100}}\n")
    sweep = write_sweep(tmp_path, algos=["ppo", "sac"], n_timesteps=36000)
    assert main(["plan", str(sweep), "--speeds", str(speeds)]) == 0
    out = capsys.readouterr().out
    assert "test box" in out
    ppo = next(line for line in out.splitlines() if line.startswith("ppo"))
    assert "72000" in ppo and "144000" in ppo and "0.2" in ppo  # 2 runs x 36000 steps at 100/s = 0.2 h
    assert "sac/features: not measured on cpu" in out and "0.2 run-hours" in out


def _plan_lines(sweep_file: Path, table: dict[str, Any], tmp_path: Path, capsys: Any) -> dict[tuple[str, ...], str]:
    # plan's output lines keyed by their first two words: (algo, task), ("total:", ...), ("measured", ...)
    speeds = tmp_path / f"speeds-{sweep_file.stem}.yml"
    speeds.write_text(yaml.safe_dump(table))
    assert main(["plan", str(sweep_file), "--speeds", str(speeds)]) == 0
    return {tuple(line.split()[:2]): line for line in capsys.readouterr().out.splitlines()}


def test_plan_prefers_the_task_s_own_speed_and_says_which_task_and_entry_each_estimate_measured(
    tmp_path: Path, capsys: Any
) -> None:
    from harness.config.entries import resolve_hyperparams

    tasks = ["reach_site_features", "reach_duplo_features"]
    sweep_file = write_sweep(tmp_path, algos=["ppo", "sac"], tasks=tasks, n_timesteps=36000)
    runs = {(r.algo, r.task): r for r in load_sweep(sweep_file).runs}
    # What sweep_speeds.py records for a row is the bundled entry's digest; with no params a
    # sweep run's digest is the same (the invariant plan's "this task and entry" rests on).
    plain = next(r for r in load_sweep(SWEEPS / "cpu_onpolicy_1m.yml").runs if r.task == "reach_duplo_features")
    duplo_bundled = speed_digest(resolve_hyperparams(plain.algo, plain.resolved.task, "default").hyperparams)
    assert speed_digest(plain.hyperparams) == duplo_bundled
    ppo_bundled = speed_digest(resolve_hyperparams("ppo", runs["ppo", tasks[1]].resolved.task, "default").hyperparams)
    table = {
        "machine": "test box",
        "speeds": {"cpu": {"default": {"features": {"ppo": 100, "sac": 50}, "reach_duplo_features": {"ppo": 25}}}},
        "sources": [
            {"device": "cpu", "rows": ["default/features/sac"]},  # measured before entries were recorded
            {
                "device": "cpu",
                "rows": ["default/features/ppo", "default/reach_duplo_features/ppo"],
                "entries": {
                    "default/features/ppo": {"task": "reach_site_features", "digest": "0123456789ab"},
                    "default/reach_duplo_features/ppo": {"task": "reach_duplo_features", "digest": ppo_bundled},
                },
            },
        ],
    }
    lines = _plan_lines(sweep_file, table, tmp_path, capsys)
    # 2 runs x 36000 agent steps: 0.2 h at 100/s, 0.8 h at the task's own 25/s, 0.4 h at 50/s
    assert lines["ppo", "reach_site_features"].endswith("100            0.2  reach_site_features, other entry")
    assert lines["ppo", "reach_duplo_features"].endswith(
        "25            0.8  this task, bundled entry (this sweep's params differ)"
    )
    for task in tasks:
        assert lines["sac", task].endswith("50            0.4  reach_site_features, entry not recorded")
    assert lines["total:", "1.8"].startswith("total: 1.8 run-hours")
    # reach_site_features is measured as the features row, which serves every features task; the
    # bundled entry's own row cannot be measured closer, so it is not asked for.
    assert lines["measured", "for"].endswith(
        "sweep_speeds.py --only default/features/ppo default/features/sac default/reach_duplo_features/sac"
    )

    # Rows that trained the same entry: on this task, then on another task.
    sac_sweep = write_sweep(tmp_path, name="sac", file_name="sac", algos=["sac"], tasks=tasks, n_timesteps=36000)
    sac_runs = {r.task: r for r in load_sweep(sac_sweep).runs}
    digest = speed_digest(sac_runs["reach_site_features"].hyperparams)
    assert speed_digest(sac_runs["reach_duplo_features"].hyperparams) == digest  # one entry for both tasks
    table = {
        "speeds": {"cuda": {"default": {"features": {"sac": 50}}}},
        "sources": [
            {
                "device": "cuda",
                "rows": ["default/features/sac"],
                "entries": {"default/features/sac": {"task": "reach_site_features", "digest": digest}},
            }
        ],
    }
    speeds = tmp_path / "speeds-cuda.yml"
    speeds.write_text(yaml.safe_dump(table))
    assert main(["plan", str(sac_sweep), "--speeds", str(speeds), "--device", "cuda"]) == 0
    out = capsys.readouterr().out
    lines = {tuple(line.split()[:2]): line for line in out.splitlines()}
    assert lines["sac", "reach_site_features"].endswith("this task and entry")
    assert lines["sac", "reach_duplo_features"].endswith("reach_site_features, same entry")
    assert lines["measured", "for"].endswith("sweep_speeds.py --device cuda --only default/reach_duplo_features/sac")
    # The budget does not change the digest; any other setting does.
    hyperparams = runs["ppo", "reach_site_features"].hyperparams
    assert speed_digest({**hyperparams, "n_timesteps": 1}) == speed_digest(hyperparams)
    assert speed_digest({**hyperparams, "target_kl": 0.015}) != speed_digest(hyperparams)


BAD_SWEEPS: list[tuple[dict[str, Any], str | tuple[str, ...]]] = [
    ({"algoz": ["ppo"]}, ("a key of tiny.yml must be one of ['name', ", "], got 'algoz'. Did you mean: 'algos'?")),
    ({"algos": ["ppoo"]}, ("tiny.yml: each of algos must be one of ['vpg', ", "], got 'ppoo'. Did you mean: 'ppo'?")),
    ({"tasks": ["reach_sight_features"]}, "unknown task 'reach_sight_features'. Did you mean: 'reach_site_features'"),
    ({"seeds": [0, 0]}, "tiny.yml: seeds lists 0 twice"),
    ({"seeds": [0, 1.5]}, "tiny.yml: seeds must be an integer >= 0, got 1.5"),
    ({"seeds": [-1]}, "tiny.yml: seeds must be an integer >= 0, got -1"),
    ({"tasks": ["reach_site_features", "rmbench/reach_site_features-v0"]}, "tasks lists 'reach_site_features' twice"),
    ({"n_timesteps": 0}, "tiny.yml: n_timesteps must be an integer >= 1, got 0"),
    ({"n_timesteps": {"sac": 100}}, "n_timesteps has no budget for 'ppo'"),
    (
        {"eval": {"freqq": 10}},
        "a key of tiny.yml: eval must be one of ['freq', 'episodes', 'n_envs'], got 'freqq'. Did you mean: 'freq'?",
    ),
    ({"eval": {"episodes": 0}}, "eval.episodes must be an integer >= 1, got 0"),
    ({"checkpoint_freq": "often"}, "checkpoint_freq must be an integer >= 1, got 'often'"),
    ({"protocol": "papr"}, "protocol must be one of ['default', 'paper'], got 'papr'. Did you mean: 'paper'?"),
    (
        {"params": {"learning_rat": 1e-3}},
        "tiny.yml: ppo on reach_site_features: unknown hyperparameter 'learning_rat' for ppo. "
        "Did you mean: 'learning_rate'? ppo takes: [",
    ),
    ({"env_kwargs": {"action_repeat": 0}}, "action_repeat must be an integer >= 1, got 0"),
    ({"name": "a/b"}, "name must be a folder name"),
    ({"algo_params": {"sac": {}}}, "each key of algo_params (one of algos) must be one of ['ppo'], got 'sac'"),
]


@pytest.mark.parametrize(("change", "message"), BAD_SWEEPS)
def test_bad_sweep_file_is_one_line_and_starts_nothing(
    change: dict[str, Any], message: str | tuple[str, ...], tmp_path: Path, capsys: Any
) -> None:
    sweep = write_sweep(tmp_path, **change)
    logs = tmp_path / "logs"
    assert main(["run", str(sweep), "-f", str(logs)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    # A tuple: the parts around a long list of allowed values.
    for part in (message,) if isinstance(message, str) else message:
        assert part in err[0]
    assert not logs.exists()


def test_status_says_when_the_folder_does_not_exist_and_keeps_a_slow_runs_speed(tmp_path: Path, capsys: Any) -> None:
    # A mistyped -f read as a sweep not started; a pixel run's 0.71 steps/s printed as "1".
    from harness.sweep import _status_row
    from harness.sweeps.state import RunState

    path = write_sweep(tmp_path)
    assert main(["status", str(path), "-f", str(tmp_path / "typo")]) == 0
    header = capsys.readouterr().out.splitlines()[0]
    assert header.endswith("tiny (not started there: no such folder)"), header
    (tmp_path / "logs" / "tiny").mkdir(parents=True)
    assert main(["status", str(path), "-f", str(tmp_path / "logs")]) == 0
    assert "not started" not in capsys.readouterr().out
    spec = load_sweep(path).runs[0]
    row = _status_row(RunState(spec, tmp_path, "running", steps=10, steps_per_s=0.714, eta_s=100.0))
    assert row.split()[3] == "0.714", row


def test_missing_required_key(tmp_path: Path, capsys: Any) -> None:
    path = tmp_path / "s.yml"
    path.write_text("name: s\nalgos: [ppo]\ntasks: [reach_site_features]\n")
    assert main(["status", str(path)]) == 2
    assert "s.yml lacks the required key 'seeds'" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--workers", "0"], "--workers must be an integer >= 1, got 0"),
        (["--threads-per-run", "0"], "--threads-per-run must be an integer >= 1, got 0"),
        (["--only", "algo"], "--only takes key=value items"),
        (
            ["--only", "algoo=ppo"],
            "an --only key must be one of ['algo', 'task', 'seed'], got 'algoo'. Did you mean: 'algo'?",
        ),
        (["--only", "algo=sac"], "matches no run of this sweep"),
        # Slurm's flags are checked before the run states (also when every run is done).
        (["--backend", "slurm", "--time", "0"], "--time must be an integer >= 1, got 0"),
        (["--backend", "slurm", "--gpus-per-job", "-1"], "--gpus-per-job must be an integer >= 0, got -1"),
    ],
)
def test_bad_flags(flags: list[str], message: str, tmp_path: Path, capsys: Any) -> None:
    logs = tmp_path / "logs"
    assert main(["run", str(write_sweep(tmp_path)), "-f", str(logs), *flags]) == 2
    assert message in capsys.readouterr().err
    assert not logs.exists()


def test_slurm_backend_needs_sbatch(tmp_path: Path, capsys: Any, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    assert main(["run", str(write_sweep(tmp_path)), "-f", str(tmp_path / "logs"), "--backend", "slurm"]) == 2
    assert "--backend slurm needs Slurm's sbatch on PATH" in capsys.readouterr().err
    assert not (tmp_path / "logs").exists()


def test_more_threads_than_cores_warns_but_runs(tmp_path: Path, capsys: Any) -> None:
    workers = str((os.cpu_count() or 1) + 1)
    with pytest.warns(UserWarning, match="runs will slow each other down"):
        code = main(
            ["run", str(write_sweep(tmp_path)), "-f", str(tmp_path / "logs"), "--workers", workers, "--dry-run"]
        )
    assert code == 0
    assert "would train ppo/reach_site_features/0" in capsys.readouterr().out


def test_a_setting_pinned_at_its_default_matches_a_run_made_without_it(tmp_path: Path) -> None:
    # An entry changed after its runs: the sweep file pins the old values, some at their
    # defaults (ent_coef 0.0 is PPO's, n_envs 1 and normalize false the harness's "not set").
    from harness.sweeps.spec import SweepError
    from harness.sweeps.state import FINGERPRINT, check_fingerprints

    pinned = {**TINY_PARAMS["ppo"], "ent_coef": 0.0, "normalize": False}
    spec = load_sweep(write_sweep(tmp_path, seeds=[0], algo_params={"ppo": pinned})).runs[0]
    root = tmp_path / "logs" / "tiny"
    made = spec.fingerprint()
    made["hyperparams"] = {k: v for k, v in made["hyperparams"].items() if k not in ("ent_coef", "normalize", "n_envs")}
    spec.folder(root).mkdir(parents=True)
    (spec.folder(root) / FINGERPRINT).write_text(yaml.safe_dump({"fingerprint": made}))
    check_fingerprints([spec], root)
    made["hyperparams"]["ent_coef"] = 0.01  # not the default: another setting
    (spec.folder(root) / FINGERPRINT).write_text(yaml.safe_dump({"fingerprint": made}))
    with pytest.raises(SweepError, match=r"ent_coef was 0.01, now 0.0\)"):
        check_fingerprints([spec], root)


def test_changed_settings_are_refused_unless_force_new(tmp_path: Path, capsys: Any) -> None:
    logs = tmp_path / "logs"
    sweep = write_sweep(tmp_path, seeds=[0], algo_params={"ppo": {**TINY_PARAMS["ppo"], "learning_rate": 3e-4}})
    run_sweep("run", str(sweep), "-f", str(logs))
    folder = logs / "tiny" / "ppo" / "reach_site_features_1"
    before = {p: p.read_bytes() for p in folder.rglob("*") if p.is_file() and p.name != "lock"}
    changed = write_sweep(tmp_path, seeds=[0], algo_params={"ppo": {**TINY_PARAMS["ppo"], "learning_rate": 1e-3}})
    assert main(["run", str(changed), "-f", str(logs)]) == 2
    err = capsys.readouterr().err
    assert "was made with other settings (hyperparams differ: hyperparams.learning_rate was 0.0003, now 0.001)" in err
    assert before == {p: p.read_bytes() for p in folder.rglob("*") if p.is_file() and p.name != "lock"}
    assert main(["run", str(changed), "-f", str(logs), "--force-new", "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert f"new sweep folder {logs / 'tiny-2'}" in out and "1 to train" in out


def test_collect_copies_small_files_and_the_models_when_asked(tmp_path: Path, capsys: Any) -> None:
    logs, results = tmp_path / "logs", tmp_path / "results"
    sweep = write_sweep(tmp_path, seeds=[0])
    run_sweep("run", str(sweep), "-f", str(logs))
    collect = ["collect", str(sweep), "-f", str(logs), "--to", str(results)]
    assert main(collect) == 0
    run = results / "tiny" / "ppo" / "reach_site_features_1"
    assert {"done.yml", "evaluations.npz", "0.monitor.csv", "sweep_run.yml", "segments.yml"} <= {
        p.name for p in run.iterdir()
    }
    assert (run / "reach_site_features" / "run.yml").is_file()
    assert not list(run.rglob("*.zip")) and not (run / "lock").exists() and not (run / "console.log").exists()
    assert main(collect) == 0  # nothing new
    assert "copied 0 finished runs" in capsys.readouterr().out.splitlines()[-1]
    # The models asked for after the records were collected still come.
    assert main([*collect, "--keep-models"]) == 0
    assert "copied 1 finished runs" in capsys.readouterr().out
    assert (run / "reach_site_features.zip").is_file()
    # A copy inside the sweep folder would be read as a second seed of it: refused.
    assert main(["collect", str(sweep), "-f", str(logs), "--to", str(logs / "tiny" / "copy")]) == 2
    assert "is inside the sweep folder" in capsys.readouterr().err
    assert not (logs / "tiny" / "copy").exists()


def test_collect_copies_an_unfinished_runs_evaluations_only_when_asked(tmp_path: Path, capsys: Any) -> None:
    logs, results = tmp_path / "logs", tmp_path / "results"
    sweep = write_sweep(tmp_path, seeds=[0])
    run_sweep("run", str(sweep), "-f", str(logs))
    source = logs / "tiny" / "ppo" / "reach_site_features_1"
    # The run as a stopped one looks: no done.yml, its progress so far (interrupted).
    (source / "done.yml").unlink()
    (source / "progress.yml").write_text("num_timesteps: 128\n")
    collect = ["collect", str(sweep), "-f", str(logs), "--to", str(results)]
    assert main(collect) == 0
    assert "copied 0 finished runs to" in capsys.readouterr().out
    run = results / "tiny" / "ppo" / "reach_site_features_1"
    assert not run.exists()
    assert main([*collect, "--include-unfinished"]) == 0
    assert "copied 0 finished runs and 1 unfinished to" in capsys.readouterr().out
    assert (run / "evaluations.npz").read_bytes() == (source / "evaluations.npz").read_bytes()
    assert not (run / "progress.yml").exists() and not list(run.rglob("*.zip"))


# --------------------------------------------------------------------------- runs and resume


def _worker(sweep: Path, run: str, root: Path) -> subprocess.Popen[bytes]:
    cmd = sweep_cmd("worker", str(sweep), "--run", run, "--sweep-root", str(root), "--threads", "1")
    return subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _kill_after_checkpoint(proc: subprocess.Popen[bytes], folder: Path, delay: float, timeout: float = 300) -> bool:
    """Kill -9 ``proc`` ``delay`` s after its first checkpoint; False if it finished first."""
    deadline = time.time() + timeout
    while not (folder / "resume" / "latest.yml").is_file():
        if proc.poll() is not None:
            return False
        if time.time() > deadline:
            proc.kill()
            raise AssertionError("no checkpoint appeared")
        time.sleep(0.02)
    time.sleep(delay)
    if proc.poll() is not None:
        return False
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    return True


RESUME_CASES = {
    "ppo": {"tasks": ["reach_site_features"], "n_timesteps": 400},
    "sac": {"tasks": ["reach_site_features"], "n_timesteps": 300},
    # Gaussian action noise drawn from numpy's global stream.
    "td3": {"tasks": ["reach_site_features"], "n_timesteps": 300},
    # Pixels: fast render profile, action repeat 4 (63-step episodes), 3 stacked frames.
    "drqv2": {
        "tasks": ["reach_site"],
        "n_timesteps": 160,
        "env_kwargs": {"render_quality": "fast", "action_repeat": 4},
        "checkpoint_freq": 60,
        "eval": {"freq": 80, "episodes": 1, "n_envs": 1},
    },
}
# rl-zoo's normalize: VecNormalize's running statistics and returns cross the checkpoint.
RESUME_CASES["ppo-normalize"] = {
    **RESUME_CASES["ppo"],
    "algos": ["ppo"],
    "algo_params": {"ppo": {**TINY_PARAMS["ppo"], "normalize": True}},
}
# VPG's second optimizer (the value function's) is saved and restored with the model.
RESUME_CASES["vpg"] = {"tasks": ["reach_site_features"], "n_timesteps": 400}
# The background batch draw (drqv2.prefetch): its waiting batch crosses the checkpoint.
RESUME_CASES["drqv2-prefetch"] = {
    **RESUME_CASES["drqv2"],
    "algos": ["drqv2"],
    "algo_params": {"drqv2": {**TINY_PARAMS["drqv2"], "prefetch": True}},
}


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(RESUME_CASES))
def test_killed_and_resumed_run_equals_uninterrupted_run(case: str, tmp_path: Path) -> None:
    settings = {"algos": [case], **RESUME_CASES[case]}
    algo = settings["algos"][0]
    sweep = write_sweep(tmp_path, seeds=[0], **settings)
    task = settings["tasks"][0]
    run = f"{algo}/{task}/0"
    reference, resumed = tmp_path / "reference", tmp_path / "resumed"
    assert _worker(sweep, run, reference).wait(timeout=600) == 0
    folder = resumed / algo / f"{task}_1"
    proc = _worker(sweep, run, resumed)
    assert _kill_after_checkpoint(proc, folder, delay=0.3), "the run ended before it could be killed"
    checkpoint = latest_checkpoint(folder)
    assert checkpoint is not None and not (folder / "done.yml").exists()
    assert _worker(sweep, run, resumed).wait(timeout=600) == 0
    assert_same_run(reference / algo / f"{task}_1", folder, task)
    if settings.get("algo_params", {}).get(algo, {}).get("normalize"):
        for name in ("vecnormalize.pkl", "vecnormalize_best.pkl"):
            assert_same_stats(reference / algo / f"{task}_1" / task / name, folder / task / name)
    segments = yaml.safe_load((folder / "segments.yml").read_text())["segments"]
    assert len(segments) == 2 and segments[1]["from_step"] > 0
    assert all(len(segment["commit"] or "x" * 40) == 40 for segment in segments)
    record = yaml.safe_load((folder / task / "run.yml").read_text())
    assert record["status"] == "finished" and record["n_timesteps"] == settings["n_timesteps"]
    assert record["sweep"]["file"].endswith("tiny.yml") and not Path(record["hyperparams_file"]).is_absolute()
    assert not (folder / "resume").exists(), "a finished run keeps no checkpoint"


def _checkpoints_loadable(root: Path) -> None:
    for folder in root.glob("*/*_*"):
        checkpoint = latest_checkpoint(folder)
        if checkpoint is None:
            continue
        state = load_state(checkpoint)
        assert state["num_timesteps"] > 0
        with zipfile.ZipFile(checkpoint / "model.zip") as archive:
            assert archive.testzip() is None


def _checkpoint_marks(root: Path) -> dict[Path, float]:
    return {p: p.stat().st_mtime for p in root.glob("*/*/resume/latest.yml")}


@pytest.mark.slow
def test_kill_minus_9_at_random_instants_loses_and_repeats_nothing(tmp_path: Path) -> None:
    """4 kill -9s of workers while they train (a checkpoint every 50 steps: some land mid-write).

    Each trial starts the sweep, waits until a worker writes a new checkpoint (so it is past its
    start-up and training), then kills a random worker 0-300 ms later, and stops the rest with
    SIGINT or SIGKILL. Afterwards every checkpoint loads, no finished run was trained again, and
    the completed runs equal uninterrupted ones exactly.
    """
    sweep = write_sweep(
        tmp_path, algos=["ppo"], seeds=[0, 1, 2], n_timesteps=3000, checkpoint_freq=50,
        eval={"freq": 1000, "episodes": 1, "n_envs": 1},
    )  # fmt: skip
    logs, reference = tmp_path / "logs", tmp_path / "reference"
    references = [_worker(sweep, f"ppo/reach_site_features/{seed}", reference) for seed in range(3)]
    assert [proc.wait(timeout=600) for proc in references] == [0, 0, 0]
    rng = random.Random(0)
    done_records: dict[Path, bytes] = {}
    kills = trials = 0
    # 4 kills, not more: each costs a sweep's and a worker's start-up (~20 s here, ~35 s under
    # make test's load), and a write torn at a chosen byte is tested on its own
    # (test_a_torn_newest_checkpoint_...); about half of them also kill the parent.
    while kills < 4 and trials < 12 and len(done_records) < 3:
        trials += 1
        before = _checkpoint_marks(logs / "tiny")
        parent = subprocess.Popen(
            sweep_cmd("run", str(sweep), "-f", str(logs), "--workers", "2"),
            cwd=ROOT,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        deadline = time.time() + 120
        while _checkpoint_marks(logs / "tiny") == before and parent.poll() is None and time.time() < deadline:
            time.sleep(0.01)
        time.sleep(rng.uniform(0.0, 0.3))
        workers = _workers_of(sweep)
        if workers:
            _kill(rng.choice(workers))
            kills += 1
        if rng.random() < 0.5:
            # The parent too: its workers (own sessions) would go on, so they die with it.
            parent.send_signal(signal.SIGKILL)
            for pid in _workers_of(sweep):
                _kill(pid)
        else:
            parent.send_signal(signal.SIGINT)
        parent.wait(timeout=300)
        _wait_unlocked(logs / "tiny")
        _checkpoints_loadable(logs / "tiny")
        for record in (logs / "tiny").glob("*/*/done.yml"):
            data = record.read_bytes()
            assert done_records.setdefault(record, data) == data, "a finished run was trained again"
    assert kills >= 4, f"only {kills} kills in {trials} trials: the runs ended too soon"
    run_sweep("run", str(sweep), "-f", str(logs), "--workers", "2")
    for seed in range(3):
        name = f"reach_site_features_{seed + 1}"
        assert_same_run(reference / "ppo" / name, logs / "tiny" / "ppo" / name, "reach_site_features")
    status = json.loads(run_sweep("status", str(sweep), "-f", str(logs), "--json").stdout)
    assert status["totals"] == {"done": 3}
    # The report reads the sweep folder as any run folders, episodes in order across resumes.
    from harness.report.runs import load_runs

    runs, skipped = load_runs(logs / "tiny")
    assert sorted(r.seed for r in runs) == [0, 1, 2] and not skipped
    assert all(len(r.returns) == 24 and (r.episode_end == np.arange(125, 3001, 125)).all() for r in runs)


def _workers_of(sweep: Path) -> list[int]:
    # Only this test's workers (its sweep file is in a fresh tmp folder), never other sweeps'.
    out = subprocess.run(["pgrep", "-f", f"harness.sweep worker {sweep}"], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def _kill(pid: int) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.kill(pid, signal.SIGKILL)


def _wait_unlocked(root: Path, timeout: float = 120) -> None:
    from harness.sweeps.state import is_locked

    deadline = time.time() + timeout
    while any(is_locked(f) for f in root.glob("*/*_*")):
        if time.time() > deadline:
            raise AssertionError("a worker still holds a run")
        time.sleep(0.2)


@pytest.mark.slow
def test_failed_run_keeps_its_traceback_and_the_sweep_goes_on(tmp_path: Path) -> None:
    sweep = write_sweep(tmp_path, seeds=[0, 1], n_timesteps=400)
    logs = tmp_path / "logs"
    folder = logs / "tiny" / "ppo" / "reach_site_features_1"
    proc = _worker(sweep, "ppo/reach_site_features/0", logs / "tiny")
    assert _kill_after_checkpoint(proc, folder, delay=0.0)
    checkpoint = latest_checkpoint(folder)
    assert checkpoint is not None
    (checkpoint / "state.pkl").write_bytes(b"not a pickle")
    result = run_sweep("run", str(sweep), "-f", str(logs), "--workers", "2", check=False)
    assert result.returncode == 1
    assert "ppo/reach_site_features/0: failed" in result.stdout
    assert (logs / "tiny" / "ppo" / "reach_site_features_2" / "done.yml").is_file()
    status = run_sweep("status", str(sweep), "-f", str(logs)).stdout
    failed = next(line for line in status.splitlines() if line.startswith("ppo/reach_site_features/0"))
    assert "failed" in failed and "no usable checkpoint" in failed and "state.pkl has 12 bytes" in failed
    assert "Traceback" in (folder / "error.txt").read_text()
    # The report command status prints works as printed (the finished run's report).
    hint = next(line for line in status.splitlines() if line.startswith("report: "))
    command = shlex.split(hint.removeprefix("report: "))
    assert command[:3] == ["python", "-m", "harness.report"]
    result = subprocess.run(
        [sys.executable, *command[1:], "--baseline-episodes", "2"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert (logs / "tiny" / "report" / "report.md").is_file()
    # Not retried unless asked.
    assert "0 to train" in run_sweep("run", str(sweep), "-f", str(logs)).stdout


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["sac", "ppo"])
def test_ctrl_c_stops_runs_resumably(algo: str, tmp_path: Path) -> None:
    # A clean stop checkpoints where it stops (on-policy runs: after the current rollout and its
    # update, not back at the last periodic checkpoint); console, status and segments.yml name
    # the same step, and `sweep run` exits 130 as a shell does for Ctrl-C.
    sweep = write_sweep(tmp_path, algos=[algo], seeds=[0], n_timesteps=1200, checkpoint_freq=1000)
    logs = tmp_path / "logs"
    folder = logs / "tiny" / algo / "reach_site_features_1"
    parent = subprocess.Popen(
        sweep_cmd("run", str(sweep), "-f", str(logs)), cwd=ROOT, stdout=subprocess.PIPE, text=True
    )
    deadline = time.time() + 300
    monitor = folder / "0.monitor.csv"
    while not monitor.is_file() or len(monitor.read_text().splitlines()) < 4:  # two 125-step episodes
        assert time.time() < deadline and parent.poll() is None
        time.sleep(0.05)
    parent.send_signal(signal.SIGINT)
    out, _ = parent.communicate(timeout=120)
    assert parent.returncode == 130 and "stopped, resumable" in out
    at = yaml.safe_load((folder / "resume" / "latest.yml").read_text())["num_timesteps"]
    assert 250 <= at < 1000, "checkpointed where it stopped, not at the periodic checkpoint (1000)"
    assert f"stopped; resumes at step {at} " in (folder / "console.log").read_text()
    status = run_sweep("status", str(sweep), "-f", str(logs)).stdout
    assert "interrupted" in status and f"resumes at step {at}" in status
    run_sweep("run", str(sweep), "-f", str(logs))
    assert yaml.safe_load((folder / "segments.yml").read_text())["segments"][1]["from_step"] == at
    assert (folder / "done.yml").is_file()
    assert len(yaml.safe_load((folder / "segments.yml").read_text())["segments"]) == 2


@pytest.mark.slow
def test_a_supervisor_killed_alone_leaves_no_orphan_and_its_runs_resume(tmp_path: Path) -> None:
    # kill -9 of the supervisor only (its workers run in their own sessions, so nothing else
    # reaches them): each worker sees its parent gone, stops at its next safe point with a
    # checkpoint, and the next `sweep run` resumes it instead of finding it "running".
    sweep = write_sweep(tmp_path, algos=["ppo"], seeds=[0], n_timesteps=1500, checkpoint_freq=1000)
    logs = tmp_path / "logs"
    folder = logs / "tiny" / "ppo" / "reach_site_features_1"
    parent = subprocess.Popen(sweep_cmd("run", str(sweep), "-f", str(logs)), cwd=ROOT, stdout=subprocess.DEVNULL)
    deadline = time.time() + 300
    while not (folder / "progress.yml").is_file():
        assert time.time() < deadline and parent.poll() is None
        time.sleep(0.05)
    worker = int(yaml.safe_load((folder / "progress.yml").read_text())["pid"])
    parent.send_signal(signal.SIGKILL)
    parent.wait()
    deadline = time.time() + 120
    while _alive(worker):
        assert time.time() < deadline, "the worker went on training without its supervisor"
        time.sleep(0.1)
    console = (folder / "console.log").read_text()
    assert "is gone: stopping at the next safe point" in console and "stopped; resumes at step" in console
    status = run_sweep("status", str(sweep), "-f", str(logs)).stdout
    assert "interrupted" in status
    run_sweep("run", str(sweep), "-f", str(logs))
    assert (folder / "done.yml").is_file()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie is dead, only not yet reaped (its parent was the killed supervisor).
    state = Path(f"/proc/{pid}/stat")
    return not (state.is_file() and state.read_text().split(") ", 1)[-1].startswith("Z"))


@pytest.mark.slow
def test_a_torn_newest_checkpoint_resumes_from_the_previous_one_exactly(tmp_path: Path) -> None:
    # A disk error cuts the newest state.pkl short after the run was killed: the resume notices
    # (sizes recorded in latest.yml), takes the previous checkpoint, and still ends equal to an
    # uninterrupted run; with no good checkpoint at all it stops with the reason, never from step 0.
    sweep = write_sweep(tmp_path, seeds=[0], **{k: v for k, v in RESUME_CASES["ppo"].items() if k != "tasks"})
    run, task = "ppo/reach_site_features/0", "reach_site_features"
    reference, resumed = tmp_path / "reference", tmp_path / "resumed"
    assert _worker(sweep, run, reference).wait(timeout=600) == 0
    folder = resumed / "ppo" / f"{task}_1"
    proc = _worker(sweep, run, resumed)
    pointer = folder / "resume" / "latest.yml"
    deadline = time.time() + 300
    while not (pointer.is_file() and "previous" in (yaml.safe_load(pointer.read_text()) or {})):
        assert proc.poll() is None and time.time() < deadline, "no second checkpoint before the run ended"
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    record = yaml.safe_load(pointer.read_text())
    newest = folder / "resume" / record["checkpoint"] / "state.pkl"
    newest.write_bytes(newest.read_bytes()[: newest.stat().st_size // 2])
    cmd = sweep_cmd("worker", str(sweep), "--run", run, "--sweep-root", str(resumed), "--threads", "1")
    result = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600, check=False)
    assert result.returncode == 0, result.stderr
    assert f"resuming from the previous one, {record['previous']}" in result.stderr
    assert_same_run(reference / "ppo" / f"{task}_1", folder, task)


def test_no_usable_checkpoint_is_an_error_not_a_fresh_start(tmp_path: Path) -> None:
    from harness.records.run_record import write_yaml
    from harness.run.resume import ResumeError, usable_checkpoint

    folder = tmp_path / "run"
    only = folder / "resume" / "ckpt-000000000100"
    only.mkdir(parents=True)
    (only / "model.zip").write_bytes(b"not a zip")
    (only / "state.pkl").write_bytes(b"not a pickle")
    write_yaml(folder / "resume" / "latest.yml", {"checkpoint": only.name, "num_timesteps": 100})
    with pytest.raises(ResumeError, match=r"no usable checkpoint .*ckpt-000000000100 is damaged"):
        usable_checkpoint(folder)
    assert usable_checkpoint(tmp_path / "fresh") is None


def test_a_checkpoint_half_written_when_killed_is_ignored_and_cleaned(tmp_path: Path) -> None:
    from harness.records.run_record import write_yaml
    from harness.run.resume import clean_stale_checkpoints

    folder = tmp_path / "run"
    complete = folder / "resume" / "ckpt-000000000100"
    complete.mkdir(parents=True)
    (complete / "model.zip").write_bytes(b"zip")
    (complete / "state.pkl").write_bytes(b"pkl")
    write_yaml(folder / "resume" / "latest.yml", {"checkpoint": complete.name, "num_timesteps": 100})
    # A kill -9 during the next checkpoint: a folder without state.pkl, a temporary pointer.
    partial = folder / "resume" / "ckpt-000000000200"
    partial.mkdir()
    (partial / "model.zip").write_bytes(b"half")
    (folder / "resume" / ".latest.yml.tmp123").write_text("checkpoint: ckpt-000000000200\n")
    assert latest_checkpoint(folder) == complete
    clean_stale_checkpoints(folder)
    assert sorted(p.name for p in (folder / "resume").iterdir()) == ["ckpt-000000000100", "latest.yml"]


NICE_PROBE = """
import os, sys, types
from pathlib import Path
from harness.sweeps import backends
os.nice(7)
backends.worker_command = lambda *args, **kwargs: ["sh", "-c", "sleep 1; cat /proc/self/autogroup"]
folder = Path(sys.argv[1])
run = types.SimpleNamespace(run_id="probe", folder=lambda root: folder)
code = backends.Launcher(Path("sweep.yml"), folder, threads=1).run(run)
sys.exit(code)
"""


def _in_an_autogroup() -> bool:
    """Whether this process is scheduled by autogroup.

    The file is absent without autogroup in the kernel, and empty where the process sits in a
    cgroup of its own (containers), where nice values count anyway.
    """
    path = Path("/proc/self/autogroup")
    return path.exists() and bool(path.read_text().split())


@pytest.mark.skipif(not _in_an_autogroup(), reason="this process is not scheduled by autogroup")
def test_a_niced_sweep_lowers_its_workers_sessions_too(tmp_path: Path) -> None:
    # Each worker starts its own session; under autogroup its inherited nice value alone would not count.
    done = subprocess.run([sys.executable, "-c", NICE_PROBE, str(tmp_path)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    mine = Path("/proc/self/autogroup").read_text().split()[0]
    group, _, nice = (tmp_path / "console.log").read_text().split()
    assert group != mine  # the worker ran in a session of its own
    assert int(nice) == min(os.nice(0) + 7, 19)  # 7 over this process's (pytest may run niced)


def test_sweep_speeds_keys_name_a_kind_or_a_task_and_a_bad_key_is_a_one_line_error() -> None:
    from harness.cli.errors import ConfigError
    from tests.benchmarks.test_device_tools import benchmark

    tool = benchmark("sweep_speeds")
    assert tool.rows(["default/features/ppo", "paper/reach_duplo_vision/ppo"]) == [
        ("default", "features", "ppo"),
        ("paper", "reach_duplo", "ppo"),  # any of a task's names, made canonical
    ]
    assert tool._task_of("features") == "reach_site_features" and tool._task_of("reach_duplo") == "reach_duplo"
    with pytest.raises(ConfigError, match="protocol/kind-or-task/algo keys, got 'default/ppo'"):
        tool.rows(["default/ppo"])
    with pytest.raises(ConfigError, match=r"got 'defalt'\. Did you mean: 'default'"):
        tool.rows(["defalt/features/ppo"])
    with pytest.raises(ConfigError, match="drqv2 learns from pixels only"):
        tool.rows(["default/reach_duplo_features/drqv2"])
    with pytest.raises(ValueError, match="Did you mean: 'reach_duplo_features'"):
        tool.rows(["default/reach_dupl_features/ppo"])
