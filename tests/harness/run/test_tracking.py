"""Tracking: W&B (offline: no account, no network), TensorBoard events, rl-zoo's own tools.

W&B runs offline (``WANDB_MODE=offline``) and the test reads back what the offline run
directory holds: W&B's transaction log ``run-<id>.wandb`` is LevelDB's log format (32 KiB
blocks of CRC-framed chunks after a 7-byte ``:W&B`` header) of ``wandb_internal_pb2.Record``
messages, parsed here with W&B's own protobuf classes. TensorBoard events are read with
TensorBoard's own ``EventAccumulator``.
"""

from __future__ import annotations

import json
import os
import struct
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml

from tests.cli_run import module_output, run_module
from tests.sweep_helpers import write_sweep

pytest.importorskip("wandb", reason="the [track] extra (make setup installs it)")

TASK = "reach_site_features"
PPO = ["-params", "n_envs:1", "n_steps:128", "batch_size:64", "n_epochs:1", "policy_kwargs:{net_arch: [8]}"]


def offline_env() -> dict[str, str]:
    """The environment of a W&B user without network or account."""
    return {**os.environ, "WANDB_MODE": "offline", "WANDB_SILENT": "true", "OMP_NUM_THREADS": "1"}


def run(module: str, *args: str, env: dict[str, str] | None = None, timeout: float = 600) -> str:
    """``python -m module args``'s stdout, offline unless ``env`` says otherwise; fails unless it exits 0."""
    return module_output(module, *args, env=env or offline_env(), timeout=timeout)


# --------------------------------------------------------------------------- W&B's offline files


def _chunks(path: Path) -> Iterator[bytes]:
    data = path.read_bytes()
    assert data[:4] == b":W&B", "a W&B transaction log"
    pos, block, pending = 7, 32768, b""
    while pos + 7 <= len(data):
        left = block - pos % block
        if left < 7:  # a block's tail too short for a header is padding
            pos += left
            continue
        _crc, length, kind = struct.unpack("<IHB", data[pos : pos + 7])
        if kind == 0 and length == 0:
            pos += left
            continue
        chunk, pos = data[pos + 7 : pos + 7 + length], pos + 7 + length
        if kind == 1:  # full
            yield chunk
        elif kind == 2:  # first
            pending = chunk
        elif kind == 3:  # middle
            pending += chunk
        elif kind == 4:  # last
            yield pending + chunk


def offline_run(folder: Path) -> dict[str, Any]:
    """What one offline run directory holds: its run, config, history rows and summary."""
    from wandb.proto import wandb_internal_pb2 as pb

    (log,) = folder.glob("run-*.wandb")
    out: dict[str, Any] = {"config": {}, "history": [], "summary": {}}
    for raw in _chunks(log):
        record = pb.Record()
        record.ParseFromString(raw)
        kind = record.WhichOneof("record_type")
        if kind == "run":
            r = record.run
            out["run"] = {"id": r.run_id, "group": r.run_group, "name": r.display_name, "project": r.project}
            out["tags"] = list(r.tags)
            out["config"].update({u.key: json.loads(u.value_json) for u in r.config.update})
        elif kind == "config":
            out["config"].update({u.key: json.loads(u.value_json) for u in record.config.update})
        elif kind == "history":
            out["history"].append(
                {i.key or "/".join(i.nested_key): json.loads(i.value_json) for i in record.history.item}
            )
        elif kind == "summary":
            out["summary"].update(
                {u.key or "/".join(u.nested_key): json.loads(u.value_json) for u in record.summary.update}
            )
    return out


def _value(entry: Any) -> Any:
    # W&B stores each config key as {"value": ...} in its transaction log.
    return entry["value"] if isinstance(entry, dict) and "value" in entry and set(entry) <= {"value", "desc"} else entry


# --------------------------------------------------------------------------- harness.train --track


def test_a_tracked_run_holds_its_config_and_metrics_offline(tmp_path: Path) -> None:
    run("harness.train", "--algo", "ppo", "--env", TASK, "-n", "512", "-f", str(tmp_path), "--eval-freq", "256",
        "--eval-episodes", "1", "--num-threads", "1", "--seed", "3", "--verbose", "0", "--track",
        "--wandb-project-name", "proj", "--wandb-group", "grp", "-tags", "first", "second", *PPO)  # fmt: skip
    folder = tmp_path / "ppo" / f"{TASK}_1"
    (offline,) = (folder / "wandb").glob("offline-run-*")
    data = offline_run(offline)
    run_id = (folder / TASK / "wandb_run_id.txt").read_text().strip()
    assert data["run"] == {"id": run_id, "group": "grp", "name": f"ppo-{TASK}-3", "project": "proj"}
    assert data["tags"] == ["first", "second"]
    config = {k: _value(v) for k, v in data["config"].items()}
    assert config["hyperparams"]["n_steps"] == 128 and config["env_kwargs"] == {"action_repeat": 2}
    assert config["run"]["status"] == "finished" and config["run"]["seed"] == 3, "the run record, at its end"
    steps = [row["global_step"] for row in data["history"] if "eval/mean_reward" in row]
    assert steps == [256, 512], "evaluations at agent steps, through TensorBoard's sync"
    assert any("train/value_loss" in row for row in data["history"])
    assert list((folder / "tensorboard" / TASK).glob("PPO_1/events.out.tfevents.*")), "its TensorBoard events"


def test_track_without_wandb_is_one_line_and_starts_nothing(tmp_path: Path) -> None:
    fake = tmp_path / "site" / "wandb"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text("raise ImportError(\"No module named 'wandb'\")\n")
    env = {**offline_env(), "PYTHONPATH": str(tmp_path / "site")}
    proc = run_module(
        "harness.train", "--algo", "ppo", "--env", TASK, "-n", "64", "-f", str(tmp_path / "l"), "--track",
        env=env, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 2, proc.stderr[-2000:]
    assert proc.stderr.strip().splitlines() == [
        "error: --track needs the wandb package (No module named 'wandb'): pip install '.[track]'"
    ]
    assert not (tmp_path / "l").exists()


# --------------------------------------------------------------------------- sweeps


@pytest.mark.slow
def test_a_tracked_sweep_run_killed_and_resumed_is_one_wandb_run(tmp_path: Path) -> None:
    from tests.harness.sweeps.test_sweep import _kill_after_checkpoint, _worker

    sweep = write_sweep(
        tmp_path, name="tracked", algos=["ppo"], seeds=[0], n_timesteps=400, track={"project": "bench", "tags": ["t"]}
    )
    folder = tmp_path / "logs" / "tracked" / "ppo" / f"{TASK}_1"
    env = offline_env()
    os.environ.update({k: env[k] for k in ("WANDB_MODE", "WANDB_SILENT")})  # _worker's child inherits these
    try:
        proc = _worker(sweep, f"ppo/{TASK}/0", tmp_path / "logs" / "tracked")
        assert _kill_after_checkpoint(proc, folder, delay=0.3), "the run ended before it could be killed"
        assert _worker(sweep, f"ppo/{TASK}/0", tmp_path / "logs" / "tracked").wait(timeout=600) == 0
    finally:
        for key in ("WANDB_MODE", "WANDB_SILENT"):
            os.environ.pop(key, None)
    run_id = (folder / TASK / "wandb_run_id.txt").read_text().strip()
    segments = sorted((folder / "wandb").glob("offline-run-*"))
    assert len(segments) == 2 and all(s.name.endswith(f"-{run_id}") for s in segments), "one W&B run, two segments"
    last = offline_run(segments[-1])
    assert last["run"]["group"] == "tracked" and last["run"]["name"] == f"ppo-{TASK}-0"
    assert last["run"]["project"] == "bench" and last["tags"] == ["t"]
    resumed_steps = [row["global_step"] for row in last["history"] if "global_step" in row]
    assert resumed_steps and min(resumed_steps) > 0, "the resumed segment continues the step count"
    assert yaml.safe_load((folder / "done.yml").read_text())["num_timesteps"] >= 400


def test_sweep_file_tracking_keys_are_checked(tmp_path: Path) -> None:
    from harness.sweeps.spec import SweepError, load_sweep

    for value, message in [
        ({"projet": "x"}, "a key of tiny.yml: track must be one of ['project', 'entity', 'tags']"),
        ({"tags": "one"}, "track.tags must be a list of strings"),
        ("yes", "track must be a mapping"),
    ]:
        with pytest.raises(SweepError, match=message.replace("[", r"\[").replace("]", r"\]")):
            load_sweep(write_sweep(tmp_path, track=value))
    with pytest.raises(SweepError, match="tensorboard must be true or false"):
        load_sweep(write_sweep(tmp_path, tensorboard="yes"))
    tracked = load_sweep(write_sweep(tmp_path, track=True)).runs[0]
    plain = load_sweep(write_sweep(tmp_path)).runs[0]
    assert tracked.fingerprint() == plain.fingerprint(), "tracking changes nothing a run computes"
    flags = tracked.flags(tmp_path)
    assert flags.track and flags.wandb_group == tracked.sweep
    assert flags.tensorboard_log == str(tracked.folder(tmp_path) / "tensorboard")


# --------------------------------------------------------------------------- tuning


def test_tuning_tracks_each_trial_in_the_study_group(tmp_path: Path) -> None:
    run("harness.train", "--algo", "ppo", "--env", TASK, "-optimize", "-n", "256", "--n-trials", "2",
        "--n-evaluations", "2", "--eval-episodes", "1", "--pruner", "none", "--seed", "0", "-f", str(tmp_path),
        "--num-threads", "1", "--track", "-tb", str(tmp_path / "tb"), *PPO)  # fmt: skip
    runs = [offline_run(p) for p in sorted((tmp_path / "ppo" / "wandb").glob("offline-run-*"))]
    assert sorted(r["run"]["name"] for r in runs) == [f"ppo-{TASK}-trial-0", f"ppo-{TASK}-trial-1"]
    for r in runs:
        assert r["run"]["group"] == f"ppo-{TASK}"
        config = {k: _value(v) for k, v in r["config"].items()}
        assert config["params"] and config["hyperparams"]["n_steps"] == 128
        assert [row["_step"] for row in r["history"] if "eval/mean_reward" in row] == [128, 256]
        assert r["summary"]["trial_state"] == "complete"


# --------------------------------------------------------------------------- TensorBoard


def _scalars(folder: Path) -> dict[str, list[int]]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(folder))
    acc.Reload()
    return {tag: [e.step for e in acc.Scalars(tag)] for tag in acc.Tags()["scalars"]}


@pytest.mark.slow
def test_tensorboard_events_of_train_sweep_and_tuning_read_back(tmp_path: Path) -> None:
    from harness.sweep import main as sweep_main
    from harness.train import main as train_main

    assert train_main(["--algo", "ppo", "--env", TASK, "-n", "512", "-f", str(tmp_path / "train"), "--eval-freq", "256",
                       "--eval-episodes", "1", "--num-threads", "1", "-tb", str(tmp_path / "tb"), "--verbose", "0",
                       *PPO]) == 0  # fmt: skip
    scalars = _scalars(tmp_path / "tb" / TASK / "PPO_1")
    assert scalars["eval/mean_reward"] == [256, 512], "steps are agent steps"
    assert scalars["time/fps"] and max(scalars["time/fps"]) <= 512

    sweep = write_sweep(tmp_path, name="tb", algos=["sac"], seeds=[0], tensorboard=True)
    assert sweep_main(["run", str(sweep), "-f", str(tmp_path / "logs"), "--workers", "1"]) == 0
    scalars = _scalars(tmp_path / "logs" / "tb" / "sac" / f"{TASK}_1" / "tensorboard" / TASK / "SAC_1")
    assert scalars["eval/mean_reward"] == [150, 300]

    assert train_main(["--algo", "ppo", "--env", TASK, "-optimize", "-n", "256", "--n-trials", "1",
                       "--n-evaluations", "2", "--eval-episodes", "1", "--pruner", "none", "-f", str(tmp_path / "tune"),
                       "--num-threads", "1", "-tb", str(tmp_path / "tunetb"), *PPO]) == 0  # fmt: skip
    scalars = _scalars(tmp_path / "tunetb" / f"ppo-{TASK}" / "trial_0_seed_0")
    assert scalars["eval/mean_reward"] == [128, 256]


# --------------------------------------------------------------------------- rl-zoo's tools


@pytest.mark.slow
def test_rl_zoo_enjoy_plays_a_run_folder_of_ours(tmp_path: Path) -> None:
    run("harness.train", "--algo", "ppo", "--env", TASK, "-n", "256", "-f", str(tmp_path), "--eval-freq", "0",
        "--num-threads", "1", "--verbose", "0", *PPO)  # fmt: skip
    args = yaml.safe_load((tmp_path / "ppo" / f"{TASK}_1" / TASK / "args.yml").read_text())
    assert args["env_kwargs"] == {"action_repeat": 2}, "rl-zoo rebuilds the env from this mapping"
    out = run("rl_zoo3.enjoy", "--algo", "ppo", "--env", TASK, "-f", str(tmp_path), "--gym-packages", "wrappers",
              "-n", "130", "--no-render")  # fmt: skip
    assert "Episode Length 125" in out, "the run's action repeat 2: 125 agent steps per episode"
    run("harness.train", "--algo", "vpg", "--env", TASK, "-n", "256", "-f", str(tmp_path), "--eval-freq", "0",
        "--num-threads", "1", "--verbose", "0", "-params", "n_steps:128", "policy_kwargs:{net_arch: [8]}")  # fmt: skip
    out = run("harness.zoo", "enjoy", "--algo", "vpg", "--env", TASK, "-f", str(tmp_path), "-n", "130", "--no-render")
    assert "Mean reward" in out, "VPG (not in rl-zoo's ALGOS) through harness.zoo"
    run("harness.zoo", "record_video", "--algo", "ppo", "--env", TASK, "-f", str(tmp_path), "-n", "20",
        "-o", str(tmp_path / "video"))  # fmt: skip
    assert list((tmp_path / "video").glob("*.mp4"))
