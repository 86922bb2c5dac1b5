"""Tiny sweep files and run-folder comparisons shared by the sweep and Slurm tests."""

from __future__ import annotations

import io
import os
import subprocess
import sys
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import torch
import yaml

ROOT = Path(__file__).resolve().parent.parent

#: Tiny settings per algorithm: seconds per run on a CPU.
TINY_PARAMS: dict[str, dict[str, Any]] = {
    "ppo": {"n_envs": 1, "n_steps": 50, "batch_size": 25, "n_epochs": 2, "policy_kwargs": {"net_arch": [8]}},
    "vpg": {"n_envs": 1, "n_steps": 50, "policy_kwargs": {"net_arch": [8]}},
    "sac": {"learning_starts": 50, "batch_size": 16, "buffer_size": 1000, "policy_kwargs": {"net_arch": [8]}},
    "td3": {"learning_starts": 50, "batch_size": 16, "buffer_size": 1000, "policy_kwargs": {"net_arch": [8]}},
    "drqv2": {
        "learning_starts": 40,
        "batch_size": 8,
        "buffer_size": 1000,
        "compute_dtype": "float32",
        "policy_kwargs": {
            "feature_dim": 8,
            "net_arch": [16],
            "features_extractor_kwargs": {"n_filters": 4, "n_layers": 2},
        },
    },
}


def write_sweep(folder: Path, name: str = "tiny", file_name: str = "tiny", **settings: Any) -> Path:
    """A sweep file with tiny defaults (ppo on reach_site_features, 2 seeds, 300 steps)."""
    algos = settings.get("algos", ["ppo"])
    data: dict[str, Any] = {
        "name": name,
        "algos": algos,
        "tasks": ["reach_site_features"],
        "seeds": [0, 1],
        "n_timesteps": 300,
        "algo_params": {a: TINY_PARAMS[a] for a in algos if a in TINY_PARAMS},
        "eval": {"freq": 150, "episodes": 1, "n_envs": 1},
        "checkpoint_freq": 100,
    }
    data.update(settings)
    path = folder / f"{file_name}.yml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def sweep_cmd(*args: str) -> list[str]:
    """``python -m harness.sweep ...``."""
    return [sys.executable, "-m", "harness.sweep", *args]


def run_sweep(*args: str, timeout: float = 600, check: bool = True) -> subprocess.CompletedProcess[str]:
    """Run the sweep CLI in a child process (as a user would), from the project root."""
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    result = subprocess.run(sweep_cmd(*args), capture_output=True, text=True, timeout=timeout, cwd=ROOT, env=env)
    if check and result.returncode != 0:
        raise AssertionError(f"exit {result.returncode}\n{result.stdout}\n{result.stderr}")
    return result


def model_tensors(path: Path) -> dict[str, dict[str, Any]]:
    """Every state dict in an SB3 zip (policy and optimizers), by entry name."""
    out = {}
    with zipfile.ZipFile(path) as archive:
        for name in archive.namelist():
            if name.endswith(".pth") and name != "pytorch_variables.pth":
                out[name] = torch.load(io.BytesIO(archive.read(name)), weights_only=False)
    return out


def _equal(a: Any, b: Any) -> bool:
    if isinstance(a, torch.Tensor):
        return isinstance(b, torch.Tensor) and torch.equal(a, b)
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    if isinstance(a, list | tuple):
        return isinstance(b, list | tuple) and len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


def monitor_rows(folder: Path) -> list[tuple[str, str]]:
    """(return, length) of every training episode in ``0.monitor.csv``."""
    lines = (folder / "0.monitor.csv").read_text().splitlines()[2:]
    return [(line.split(",")[0], line.split(",")[1]) for line in lines]


def assert_same_stats(a: Path, b: Path) -> None:
    """Two VecNormalize files hold the same running statistics, bit for bit."""
    import pickle

    with a.open("rb") as fa, b.open("rb") as fb:
        sa, sb = pickle.load(fa), pickle.load(fb)
    for name in ("obs_rms", "ret_rms"):
        ra, rb = getattr(sa, name), getattr(sb, name)
        assert ra.count == rb.count, f"{name}.count differs between {a} and {b}"
        assert np.array_equal(ra.mean, rb.mean) and np.array_equal(ra.var, rb.var), f"{name} differs: {a}, {b}"


def assert_same_run(a: Path, b: Path, task: str) -> None:
    """Two run folders hold the same final parameters, optimizer states, episodes and evaluations."""
    ta, tb = model_tensors(a / f"{task}.zip"), model_tensors(b / f"{task}.zip")
    assert ta.keys() == tb.keys()
    for name in ta:
        assert _equal(ta[name], tb[name]), f"{name} differs between {a} and {b}"
    assert monitor_rows(a) == monitor_rows(b)
    ea, eb = np.load(a / "evaluations.npz"), np.load(b / "evaluations.npz")
    assert ea.files == eb.files
    for key in ea.files:
        assert np.array_equal(ea[key], eb[key]), key
