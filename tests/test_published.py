"""The committed hub folders of results/small_benchmark/ load and replay their recorded evaluation."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from harness import evaluate
from harness.algos import ALGOS
from tests.hub_cache import fill_hub_cache

HUB = Path(__file__).resolve().parent.parent / "results" / "small_benchmark" / "hub"
EXPECTED = {f"{algo}-reach_site_features" for algo in ALGOS if algo != "drqv2"} | {"drqv2-reach_site"}


def test_there_is_one_published_folder_per_algorithm() -> None:
    assert {p.name for p in HUB.iterdir() if p.is_dir()} == EXPECTED


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_published_folder_loads_from_the_hub_cache_and_replays_its_first_episode(
    name: str, offline_hub: Path, tmp_path: Path
) -> None:
    folder = HUB / name
    recorded = json.loads((folder / "results.json").read_text())
    fill_hub_cache(offline_hub, f"rmbench-sb3/{name}", folder)
    out = tmp_path / "again.json"
    argv = ["--repo-id", f"rmbench-sb3/{name}", "--trust-pickles", "-n", "1", "--seed", str(recorded["seed"])]
    assert evaluate.main([*argv, "--json", str(out), "--num-threads", "1"]) == 0
    again = json.loads(out.read_text())
    assert again["algo"] == name.split("-")[0]
    assert again["env_kwargs"] == recorded["env_kwargs"]
    # Same model, same seed, deterministic actions: the first episode is the recorded one.
    assert again["returns"][0] == pytest.approx(recorded["returns"][0], rel=1e-5, abs=1e-6)
