"""The published agents of every ``results/*/hub/`` load offline and do what its index.yml says.

Each folder is loaded the way a user loads it (``harness.evaluate --repo-id`` from a hub cache,
network off) and replays the first episodes of its recorded deterministic evaluation (the whole
evaluation is 50; 10 of a state-vector agent keep the test to about 10 s a folder, 2 of a pixel
agent's, rendered at about 17 s an episode here): same model, same episode seeds, deterministic
actions.

On the kind of CPU that recorded an evaluation (``eval_machine`` in ``results.json``: model name
and torch's vector code path) the replay is bitwise the same, and the test asks for that. On
another kind no tolerance on single episodes holds: the policy's or the physics' floating point
rounds some last bits differently (torch picks its kernels by CPU; even the random baseline's
mean moved by 1e-9 between the two CPUs seen), and a policy that acts on what it sees amplifies
that over 125 steps of contact dynamics until some episodes end far apart (by 50 or more; the
baselines' actions do not depend on the state, so they stay within 1e-6).
There the test checks what does hold, the distribution: a replayed episode and its recorded twin
are two equally likely outcomes from one start state, so their paired differences have mean
zero, and the 99.99% Student-t interval of the mean difference must contain zero (episodes that
replay within rounding count as zero). That catches a wrong or broken model, not a subtle one
(stochastic SAC actions pass it), so the strict check is the same-CPU one; a correct agent
fails it about once in 10,000 folders, less often when few episodes diverge (with k of n apart,
Cauchy-Schwarz bounds the t statistic by sqrt(k (n - 1) / (n - k))). Episode lengths and env
settings must match on any CPU (a wrong action repeat doubles the length). The claims in
``index.yml`` (which baselines each agent beats, by non-overlapping 95% Student-t intervals, the
report's rule) are checked against the baselines' returns it records, whose first episodes are
played again here, and the agents the README names (:data:`MUST_BEAT`) must beat both.
rl-zoo's own ``load_from_hub`` and ``enjoy`` (through ``harness.zoo``) play a folder too.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from harness import evaluate
from harness.agents.baselines import ESTIMATE_EPISODES, ESTIMATE_SEED, run_baseline
from harness.algorithms import registry
from harness.records import run_record
from harness.report.stats import beats_interval, mean_interval
from tests.cli_run import module_output
from tests.hub_cache import fill_hub_cache
from wrappers import Modality, resolve_task

RESULTS = Path(__file__).resolve().parents[3] / "results"
#: Every published hub of results/ (a folder of hub folders with an index.yml), by its results folder.
HUBS = {path.parent.parent.name: path.parent for path in sorted(RESULTS.glob("*/hub/index.yml"))}
INDEXES = {name: yaml.safe_load((hub / "index.yml").read_text()) for name, hub in HUBS.items()}
#: Every published agent's index entry, by (results folder, hub folder).
ENTRIES = {(name, entry["folder"]): entry for name, index in INDEXES.items() for entry in index["folders"]}
#: (results folder, task) of every task whose baselines an index records.
BASELINE_TASKS = [(name, task) for name, index in INDEXES.items() for task in index["baselines"]]
#: The CPU table's hub, whose layout and claims the README states.
HUB = HUBS["cpu_features"]
INDEX = INDEXES["cpu_features"]
FOLDERS = {entry["folder"]: entry for entry in INDEX["folders"]}
TASKS = tuple(INDEX["baselines"])
#: Episodes replayed per folder (the first ones of its recorded evaluation), by what its task observes.
REPLAYED = {Modality.FEATURES: 10, Modality.VISION: 2}
#: Baseline episodes played again per task and policy (the first ones of the recorded estimate).
REPLAYED_BASELINE = 4
#: Level of the interval of the mean replayed-minus-recorded return that must contain zero.
AGREEMENT_LEVEL = 0.9999
#: The CPU table's algorithms: the paper's that take state vectors (DrQ-v2 learns from pixels only).
ALGOS = tuple(s.name for s in registry.BUILTINS if s.in_paper and s.takes("features"))
#: The published agents' claim (results/cpu_features/README.md): these beat random and zero on both reach tasks.
MUST_BEAT = ("td3", "sac")


def test_one_folder_per_algorithm_and_reach_task() -> None:
    assert set(TASKS) <= {"reach_site_features", "reach_duplo_features"} and TASKS
    assert set(FOLDERS) == {f"{a}-{t}" for a in ALGOS for t in TASKS}  # and no other folder: the test below


#: This machine's CPU model and torch code path: a replay is bitwise only where they are the recording's.
HERE = {key: value for key, value in run_record.machine().items() if key in ("cpu", "cpu_capability")}


def same_cpu_kind(recorded_machine: dict[str, Any]) -> bool:
    """Whether this machine's CPU model and torch code path are the ones that recorded an evaluation."""
    return all(recorded_machine.get(key) == value for key, value in HERE.items())


def test_every_hub_indexes_exactly_its_folders() -> None:
    assert "cpu_features" in HUBS, "the CPU table's published agents"
    for results, hub in HUBS.items():
        listed = [entry["folder"] for entry in INDEXES[results]["folders"]]
        assert sorted(listed) == sorted({p.name for p in hub.iterdir() if p.is_dir()}), results


@pytest.mark.parametrize(("results", "name"), list(ENTRIES))
def test_folder_loads_offline_and_replays_its_evaluation(
    results: str, name: str, offline_hub: Path, tmp_path: Path
) -> None:
    folder, entry = HUBS[results] / name, ENTRIES[results, name]
    recorded: dict[str, Any] = json.loads((folder / "results.json").read_text())
    fill_hub_cache(offline_hub, f"rmbench-sb3/{name}", folder)
    out = tmp_path / "again.json"
    assert len(recorded["returns"]) == INDEXES[results]["episodes"]
    assert np.mean(recorded["returns"]) == pytest.approx(entry["published_eval"]["mean"], rel=1e-9)
    n = REPLAYED[resolve_task(entry["task"]).modality]
    argv = ["--repo-id", f"rmbench-sb3/{name}", "--trust-pickles", "-n", str(n)]
    argv += ["--seed", str(recorded["seed"]), "--json", str(out), "--num-threads", "1"]
    assert evaluate.main(argv) == 0
    again = json.loads(out.read_text())
    assert (again["algo"], again["env_kwargs"]) == (entry["algo"], recorded["env_kwargs"])
    replayed, twins = np.asarray(again["returns"]), np.asarray(recorded["returns"][:n])
    assert again["lengths"] == recorded["lengths"][:n]
    if same_cpu_kind(recorded.get("eval_machine") or {}):
        np.testing.assert_allclose(replayed, twins, rtol=1e-9, atol=1e-12)
        return
    # Episodes that replay within rounding count as equal: the interval is about the diverged
    # ones (last-bit differences can share a sign and would make a tiny interval miss zero).
    apart = ~np.isclose(replayed, twins, rtol=1e-3, atol=1e-3)
    differences = np.where(apart, replayed - twins, 0.0)
    low, high = mean_interval(differences, level=AGREEMENT_LEVEL)
    assert low <= 0.0 <= high, (
        f"{apart.sum()} of {n} episodes replay apart; replayed minus recorded return: mean "
        f"{differences.mean():.2f}, {AGREEMENT_LEVEL:.2%} interval ({low:.2f}, {high:.2f}) excludes 0"
    )


@pytest.mark.parametrize(("results", "task"), BASELINE_TASKS)
def test_index_claims_match_baselines_played_again(results: str, task: str) -> None:
    # index.yml keeps the baselines' per-episode returns; the claims are checked against them and
    # the first REPLAYED_BASELINE episodes are played again (episode i is seeded eval_seed + i and
    # the random policy draws its actions in episode order, so a prefix replays alone). The
    # baselines' actions do not depend on the state: they replay within 1e-6 on any CPU.
    hub, index = HUBS[results], INDEXES[results]
    n, seed = index["baseline_episodes"], index["eval_seed"]
    entries = [entry for entry in index["folders"] if entry["task"] == task]
    env_kwargs = json.loads((hub / entries[0]["folder"] / "results.json").read_text())["env_kwargs"]
    played = {e["folder"]: json.loads((hub / e["folder"] / "results.json").read_text())["returns"] for e in entries}
    for policy in ("random", "zero"):
        stored = index["baselines"][task][policy]
        assert len(stored["returns"]) == n
        again = run_baseline(policy, task, REPLAYED_BASELINE, seed, env_kwargs).returns
        np.testing.assert_allclose(again, stored["returns"][:REPLAYED_BASELINE], rtol=1e-6, atol=1e-6)
        low, high = mean_interval(stored["returns"])
        assert (stored["ci_low"], stored["ci_high"]) == pytest.approx((low, high), rel=1e-9, abs=1e-12)
        for entry in entries:
            assert entry[f"beats_{policy}"] == beats_interval(played[entry["folder"]], high), (entry["folder"], policy)
            if results == "cpu_features" and entry["algo"] in MUST_BEAT:
                assert entry[f"beats_{policy}"], f"{entry['algo']} on {task} does not beat {policy}"


def test_one_baseline_estimate_everywhere() -> None:
    # Issue 41.4: the hub's baselines are the reports' estimate (episode count and first seed, the
    # evaluation's first episodes), so the README table, final.md and index.yml quote one number.
    assert (INDEX["baseline_episodes"], INDEX["eval_seed"]) == (ESTIMATE_EPISODES, ESTIMATE_SEED)
    assert INDEX["episodes"] >= ESTIMATE_EPISODES, "the baselines' episodes are the evaluation's first ones"
    root = HUB.parents[1]
    final = (HUB.parent / "final.md").read_text()
    readme = (root.parent / "README.md").read_text()
    table = re.search(r"^\| random / zero \| (.+) \|$", readme, re.MULTILINE)
    assert table is not None, "the README table's baseline row"
    quoted = [cell.strip() for cell in table.group(1).split("|")]
    for task, cell in zip(TASKS, quoted, strict=True):
        means = {p: float(np.mean(INDEX["baselines"][task][p]["returns"])) for p in ("random", "zero")}
        for policy, mean in means.items():
            assert f"| {task} | — | {policy} (baseline) | {mean:.3f} ±" in final, (task, policy)
            assert all(len(INDEX["baselines"][t][policy]["returns"]) == ESTIMATE_EPISODES for t in TASKS)
        assert cell == f"{means['random']:.1f} / {means['zero']:.1f}", (task, cell)
    makefile = (root.parent / "Makefile").read_text()
    counts = re.findall(r"harness\.evaluate --algo (?:random|zero) --env \S+ -n (\d+)", makefile)
    assert counts and {int(n) for n in counts} == {ESTIMATE_EPISODES}, "make demo's baselines"


#: One folder of each hub that rl-zoo's own tools play: the CPU table's TD3 on reach_duplo, else the first.
ZOO_PLAYED = [
    (r, "td3-reach_duplo_features" if r == "cpu_features" else INDEXES[r]["folders"][0]["folder"]) for r in HUBS
]


@pytest.mark.parametrize(("results", "name"), ZOO_PLAYED)
def test_rl_zoos_own_tools_play_a_published_folder(results: str, name: str, tmp_path: Path) -> None:
    # A user of rl-zoo's commands: load_from_hub lays the folder out as its download would
    # (--from-folder: these files, not the hub's), then enjoy plays it from that layout. Its
    # first episode, seeded as the recorded evaluation's first, is that episode again.
    folder, entry = HUBS[results] / name, ENTRIES[results, name]
    recorded: dict[str, Any] = json.loads((folder / "results.json").read_text())
    logs = tmp_path / "zoo"

    def zoo(*args: str) -> str:
        return module_output("harness.zoo", *args, env={**os.environ, "HF_HUB_OFFLINE": "1", "OMP_NUM_THREADS": "1"})

    algo, task = entry["algo"], entry["task"]
    zoo("load_from_hub", "--algo", algo, "--env", task, "-f", str(logs), "--from-folder", str(folder))
    run = logs / algo / f"{task}_1"
    assert (run / f"{task}.zip").read_bytes() == (folder / f"{name}.zip").read_bytes()
    assert {p.name for p in (run / task).iterdir()} == {"config.yml", "args.yml", "env_kwargs.yml"}
    out = zoo("enjoy", "--algo", algo, "--env", task, "-f", str(logs), "-n", str(recorded["lengths"][0]),
              "--no-render", "--seed", str(recorded["seed"]))  # fmt: skip
    first = float(re.findall(r"Episode Reward: (-?[\d.]+)", out)[0])
    if same_cpu_kind(recorded.get("eval_machine") or {}):  # elsewhere it may diverge (the module's docstring)
        assert first == pytest.approx(recorded["returns"][0], abs=0.005)  # enjoy prints 2 decimals
    assert f"Episode Length {recorded['lengths'][0]}" in out
