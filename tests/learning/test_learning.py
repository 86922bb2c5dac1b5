"""Learning test on CPU: the fastest learner here must clearly beat the random policy on a real task."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from harness.agents.baselines import run_baseline
from harness.train import main


@pytest.mark.slow
@pytest.mark.learning
@pytest.mark.long
def test_td3_learns_reach_duplo_features(tmp_path: Path) -> None:
    # reach_duplo pays only within ~10 cm of the brick. A random policy averages ~6 per
    # 125-step episode (action repeat 2), most of it from episodes that happen to start near the
    # brick. TD3 with a small net is the fastest learner on this CPU, and learns this task about
    # twice as fast as reach_site: with seed 0 its training episodes averaged 2.0 over the first
    # 10k agent steps and 39 over the last 10k of 40k (seed 1: 56.7 at 25k-30k already), in about
    # 3 minutes of one torch thread. The metric is RMBench's: returns of *training* episodes
    # (noise on).
    args = ["--algo", "td3", "--env", "reach_duplo_features", "-n", "40000", "--seed", "0", "-f", str(tmp_path)]
    args += ["--eval-freq", "-1", "--verbose", "0", "--num-threads", "1"]
    args += ["-params", "learning_starts:2000", "batch_size:128", "policy_kwargs:{net_arch: [128, 128]}"]
    assert main(args) == 0
    monitor = tmp_path / "td3" / "reach_duplo_features_1" / "0.monitor.csv"
    returns = np.array([float(row[0]) for row in list(csv.reader(monitor.read_text().splitlines()[1:]))[1:]])
    assert len(returns) == 320
    first, last = returns[:80].mean(), returns[-80:].mean()
    random = run_baseline("random", "reach_duplo_features", 100, seed=10_000, env_kwargs={"action_repeat": 2})
    assert last >= 20.0, (first, last, random.mean)
    assert last >= 3 * random.mean, (last, random.mean)
    assert last >= 4 * first, "training returns must rise, not start high"
