"""benchmarks/publish_best.py --algos and --folders: which index entries it keeps and what it refuses."""

from __future__ import annotations

from pathlib import Path

import pytest

from harness.records import run_record
from tests.benchmarks.test_device_tools import benchmark

ALGOS = ["vpg", "trpo", "ppo", "td3"]
TASKS = ["reach_site_features", "reach_duplo_features"]


def _index(out: Path, folders: list[str]) -> None:
    entries = [
        {"folder": f, "algo": f.split("-")[0], "seed": 1, "beats_random": True, "beats_zero": False} for f in folders
    ]
    run_record.write_yaml(out / "index.yml", {"commit": "abc123", "folders": entries})


def _kept(out: Path, algos: list[str] | None, folders: list[str] | None = None) -> dict[str, dict[str, object]]:
    module = benchmark("publish_best")
    kept: dict[str, dict[str, object]] = module._kept_entries(
        out, module._chosen_folders(ALGOS, TASKS, algos, folders), ALGOS, TASKS
    )
    return kept


def test_without_algos_or_folders_nothing_is_kept(tmp_path: Path) -> None:
    assert _kept(tmp_path, None) == {}


def test_the_other_algorithms_are_kept_without_their_claims(tmp_path: Path) -> None:
    _index(tmp_path, [f"{a}-{t}" for t in TASKS for a in ALGOS])
    kept = _kept(tmp_path, ["trpo", "ppo"])
    assert sorted(kept) == sorted(f"{a}-{t}" for t in TASKS for a in ("vpg", "td3"))
    # The claims are decided again against the baselines played this time; the commit stays.
    entry = kept["td3-reach_site_features"]
    assert entry == {"folder": "td3-reach_site_features", "algo": "td3", "seed": 1, "published_at_commit": "abc123"}


def test_folders_publish_single_folders_and_add_to_algos(tmp_path: Path) -> None:
    _index(tmp_path, [f"{a}-{t}" for t in TASKS for a in ALGOS])
    kept = _kept(tmp_path, None, ["ppo-reach_site_features"])
    assert set(kept) == {f"{a}-{t}" for t in TASKS for a in ALGOS} - {"ppo-reach_site_features"}
    kept = _kept(tmp_path, ["vpg"], ["ppo-reach_site_features"])
    assert "ppo-reach_site_features" not in kept and "ppo-reach_duplo_features" in kept
    assert not {"vpg-reach_site_features", "vpg-reach_duplo_features"} & set(kept)


def test_folders_without_names_keep_every_folder(tmp_path: Path) -> None:
    # `--folders` alone: nothing is published again, only the baselines and the claims.
    _index(tmp_path, [f"{a}-{t}" for t in TASKS for a in ALGOS])
    assert set(_kept(tmp_path, None, [])) == {f"{a}-{t}" for t in TASKS for a in ALGOS}


@pytest.mark.parametrize(
    ("chosen", "only", "folders", "message"),
    [
        (["trpo", "ddpg"], None, None, "--algos ddpg: not in the sweep"),
        (None, ["ppo-lift_brick_features"], None, "--folders ppo-lift_brick_features: not a folder of these tasks"),
        (["trpo"], None, None, "does not exist"),
        (["trpo"], None, ["vpg-reach_site_features"], "ppo-reach_site_features is not in"),
    ],
)
def test_refusals_name_the_problem(
    tmp_path: Path, chosen: list[str] | None, only: list[str] | None, folders: list[str] | None, message: str
) -> None:
    if folders is not None:
        _index(tmp_path, folders)
    with pytest.raises(SystemExit, match=message):
        _kept(tmp_path, chosen, only)
