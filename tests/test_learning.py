"""Learning test on CPU: the fastest learner here must clearly beat the random policy on a real task."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from harness.baselines import run_baseline
from harness.train import main


@pytest.mark.slow
def test_td3_learns_reach_site_features(tmp_path: Path) -> None:
    # reach_site pays only within ~10 cm of the target. A random policy averages ~5 per
    # 125-step episode (action repeat 2), nearly all of it from episodes that happen to start
    # at the target (median 0). TD3 with a small net is the fastest learner on this CPU: at
    # 60k agent steps (about 5 minutes, one torch thread) its training episodes average ~50 over
    # the last 10k steps. The metric is RMBench's: returns of *training* episodes (noise on).
    args = ["--algo", "td3", "--env", "reach_site_features", "-n", "60000", "--seed", "0", "-f", str(tmp_path)]
    args += ["--eval-freq", "-1", "--verbose", "0", "--num-threads", "1"]
    args += ["-params", "learning_starts:2000", "batch_size:128", "policy_kwargs:{net_arch: [128, 128]}"]
    assert main(args) == 0
    monitor = tmp_path / "td3" / "reach_site_features_1" / "0.monitor.csv"
    returns = np.array([float(row[0]) for row in list(csv.reader(monitor.read_text().splitlines()[1:]))[1:]])
    assert len(returns) == 480
    first, last = returns[:80].mean(), returns[-80:].mean()
    random = run_baseline("random", "reach_site_features", 100, seed=10_000, env_kwargs={"action_repeat": 2})
    assert last >= 25.0, (first, last, random.mean)
    assert last >= 4 * random.mean, (last, random.mean)
    assert last >= 4 * first, "training returns must rise, not start high"
