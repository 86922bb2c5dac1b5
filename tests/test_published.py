"""The published agents of results/cpu_features/hub/ load offline and do what index.yml says.

Each folder is loaded the way a user loads it (``harness.evaluate --repo-id`` from a hub cache,
network off) and replays the first 10 episodes of its recorded deterministic evaluation (the
whole evaluation is 50: 10 keep the test to seconds per folder): same model, same episode seeds,
deterministic actions. On one machine that is bitwise the same; across CPUs torch's kernels may
round the last bits differently (AVX2 vs AVX-512 code paths), and 125 steps of contact dynamics
can amplify that, so returns are compared to 1e-3 relative (the returns are sums of 250 rewards
in [0, 1]: 1e-3 of a return is far below any difference the report draws). The claims in
``index.yml`` (which baselines each agent beats, by non-overlapping 95% Student-t intervals, the
report's rule) are checked against baselines played again here, and the agents the README names
(:data:`MUST_BEAT`) must beat both.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from harness import algos, evaluate
from harness.baselines import run_baseline
from harness.report.stats import beats_interval, mean_interval
from tests.hub_cache import fill_hub_cache

HUB = Path(__file__).resolve().parent.parent / "results" / "cpu_features" / "hub"
INDEX = yaml.safe_load((HUB / "index.yml").read_text())
FOLDERS = {entry["folder"]: entry for entry in INDEX["folders"]}
TASKS = tuple(INDEX["baselines"])
#: Episodes replayed per folder (the first ones of its recorded evaluation).
REPLAYED = 10
ALGOS = tuple(a for a in algos.ALGOS if a != "drqv2")  # DrQ-v2 has no _features entry
#: The claim of the README's headline: these beat random and zero on both reach tasks.
MUST_BEAT = ("ddpg", "td3", "sac")


def test_one_folder_per_algorithm_and_reach_task() -> None:
    assert set(TASKS) <= {"reach_site_features", "reach_duplo_features"} and TASKS
    assert set(FOLDERS) == {f"{a}-{t}" for a in ALGOS for t in TASKS}
    assert {p.name for p in HUB.iterdir() if p.is_dir()} == set(FOLDERS)


@pytest.mark.parametrize("name", sorted(FOLDERS))
def test_folder_loads_offline_and_replays_its_evaluation(name: str, offline_hub: Path, tmp_path: Path) -> None:
    folder = HUB / name
    recorded: dict[str, Any] = json.loads((folder / "results.json").read_text())
    fill_hub_cache(offline_hub, f"rmbench-sb3/{name}", folder)
    out = tmp_path / "again.json"
    assert len(recorded["returns"]) == INDEX["episodes"]
    assert np.mean(recorded["returns"]) == pytest.approx(FOLDERS[name]["published_eval"]["mean"], rel=1e-9)
    argv = ["--repo-id", f"rmbench-sb3/{name}", "--trust-pickles", "-n", str(REPLAYED)]
    argv += ["--seed", str(recorded["seed"]), "--json", str(out), "--num-threads", "1"]
    assert evaluate.main(argv) == 0
    again = json.loads(out.read_text())
    assert (again["algo"], again["env_kwargs"]) == (FOLDERS[name]["algo"], recorded["env_kwargs"])
    np.testing.assert_allclose(again["returns"], recorded["returns"][:REPLAYED], rtol=1e-3, atol=1e-3)


@pytest.mark.parametrize("task", TASKS)
def test_index_claims_match_baselines_played_again(task: str) -> None:
    n, seed = INDEX["episodes"], INDEX["eval_seed"]
    env_kwargs = json.loads((HUB / f"td3-{task}" / "results.json").read_text())["env_kwargs"]
    played = {a: json.loads((HUB / f"{a}-{task}" / "results.json").read_text())["returns"] for a in ALGOS}
    for policy in ("random", "zero"):
        returns = run_baseline(policy, task, n, seed, env_kwargs).returns
        _, high = mean_interval(returns)
        assert INDEX["baselines"][task][policy]["ci_high"] == pytest.approx(high, rel=1e-6, abs=1e-9)
        for algo in ALGOS:
            entry = FOLDERS[f"{algo}-{task}"]
            assert entry[f"beats_{policy}"] == beats_interval(played[algo], high), (algo, policy)
            if algo in MUST_BEAT:
                assert entry[f"beats_{policy}"], f"{algo} on {task} does not beat {policy}"
