"""benchmarks/publish_best.py --algos: which index entries it keeps and what it refuses."""

from __future__ import annotations

from pathlib import Path

import pytest

from harness import run_record
from tests.test_device_tools import benchmark

ALGOS = ["vpg", "trpo", "ppo", "td3"]
TASKS = ["reach_site_features", "reach_duplo_features"]


def _index(out: Path, folders: list[str]) -> None:
    entries = [
        {"folder": f, "algo": f.split("-")[0], "seed": 1, "beats_random": True, "beats_zero": False} for f in folders
    ]
    run_record.write_yaml(out / "index.yml", {"commit": "abc123", "folders": entries})


def test_without_algos_nothing_is_kept(tmp_path: Path) -> None:
    assert benchmark("publish_best")._kept_entries(tmp_path, ALGOS, None, TASKS) == {}


def test_the_other_algorithms_are_kept_without_their_claims(tmp_path: Path) -> None:
    _index(tmp_path, [f"{a}-{t}" for t in TASKS for a in ALGOS])
    kept = benchmark("publish_best")._kept_entries(tmp_path, ALGOS, ["trpo", "ppo"], TASKS)
    assert sorted(kept) == sorted(f"{a}-{t}" for t in TASKS for a in ("vpg", "td3"))
    # The claims are decided again against the baselines played this time; the commit stays.
    entry = kept["td3-reach_site_features"]
    assert entry == {"folder": "td3-reach_site_features", "algo": "td3", "seed": 1, "published_at_commit": "abc123"}


@pytest.mark.parametrize(
    ("chosen", "folders", "message"),
    [
        (["trpo", "ddpg"], None, "--algos ddpg: not in the sweep"),
        (["trpo"], None, "does not exist"),
        (["trpo"], ["vpg-reach_site_features"], "ppo-reach_site_features is not in"),
    ],
)
def test_refusals_name_the_problem(tmp_path: Path, chosen: list[str], folders: list[str] | None, message: str) -> None:
    if folders is not None:
        _index(tmp_path, folders)
    with pytest.raises(SystemExit, match=message):
        benchmark("publish_best")._kept_entries(tmp_path, ALGOS, chosen, TASKS)
