"""Publish the best seed of each algorithm on chosen tasks of a finished sweep as hub folders.

    python benchmarks/publish_best.py benchmarks/sweeps/cpu_features.yml -f results/cpu_features/runs \
        --tasks reach_site_features reach_duplo_features --out results/cpu_features/hub

For each (algorithm, task) it picks the seed whose last evaluation (``evaluations.npz``, the
sweep's deterministic evaluation at the end of the budget) is highest, ties to the lower seed,
and writes its hub folder with ``python -m harness.push_to_hub --offline`` (a fresh deterministic
evaluation of ``--episodes`` episodes into ``results.json``, from the evaluation seed shared with the report's
baselines). Then it takes the random and zero-action baselines' estimate, the one every report
uses (``harness.agents.baselines.estimate``: 30 episodes from the same first seed, so they are
the evaluation's first 30, played once and cached), and writes ``index.yml``: per folder the
chosen seed and why, the sweep's final return of every seed, the published evaluation, the
baselines, and whether the evaluation beats each baseline with non-overlapping 95% Student-t
intervals (the report's rule, one helper).
``tests/harness/agents/test_published.py`` replays every folder and checks these claims.

``--algos`` publishes only some algorithms again (their rows were trained again, say), and
``--folders`` only some folders (``<algo>-<task>``; ``--folders`` alone publishes none and only
takes the baselines again); the other folders and their ``index.yml``
entries stay as they are. Every entry records the commit that published it, and every claim is
checked again against the baselines taken this time, whose per-episode returns ``index.yml``
keeps (the test replays a prefix of them instead of all).

Needs the final model zips of the chosen runs (``<task>.zip`` in each run folder): run it where
the sweep ran, or where ``harness.sweep collect --keep-models`` copied them.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from harness.agents.baselines import ESTIMATE_EPISODES, ESTIMATE_SEED
from harness.records import run_record
from harness.report.stats import beats_interval, mean_interval
from harness.sweeps.spec import load_sweep

ROOT = Path(__file__).resolve().parent.parent


def interval(values: Sequence[float]) -> dict[str, float]:
    """Mean and its 95% Student-t interval: the report's rule (``harness.report.stats.mean_interval``)."""
    low, high = mean_interval(values)
    return {"mean": float(np.mean(values)), "ci_low": low, "ci_high": high}


def final_returns(sweep_folder: Path, algo: str, task: str, seeds: list[int]) -> dict[int, float]:
    """Each finished seed's last evaluation return (mean over its episodes)."""
    out = {}
    for seed in seeds:
        run = sweep_folder / algo / f"{task}_{seed + 1}"
        if not (run / "done.yml").is_file():
            continue
        with np.load(run / "evaluations.npz") as data:
            out[seed] = float(data["results"][-1].mean())
    return out


def main() -> None:
    """Choose, publish, play the baselines and write ``index.yml``."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("sweep", type=Path)
    p.add_argument("-f", "--log-folder", type=Path, required=True, help="root of sweep folders")
    p.add_argument("--tasks", nargs="+", required=True)
    p.add_argument("--out", type=Path, required=True, help="folder of the hub folders")
    p.add_argument("--org", default="rmbench-sb3", help="hub organisation of the repo ids")
    # Reach returns are nearly all-or-nothing per episode (0 or ~200): 10 episodes left a 95%
    # interval of +-60 around a good agent's mean; 50 cost seconds on a _features task.
    p.add_argument(
        "--episodes",
        type=int,
        default=50,
        help=f"evaluation episodes per folder (the baselines are the reports' estimate: {ESTIMATE_EPISODES} episodes "
        "from the same first seed)",
    )
    p.add_argument(
        "--algos",
        nargs="+",
        help="publish only these of the sweep's algorithms; keep the others' folders and index entries",
    )
    p.add_argument(
        "--folders",
        nargs="*",
        help="publish only these folders (<algo>-<task>); keep the others' folders and index entries "
        "(with no names: publish none, take the baselines' estimate again and check every claim against it)",
    )
    p.add_argument(
        "--without-optimizer-state",
        action="store_true",
        help="ship each model zip without its optimizers' state (push_to_hub's flag: a pixel agent's 105 MB zip "
        "becomes 46 MB and plays the same)",
    )
    p.add_argument(
        "--cards-only",
        action="store_true",
        help="only write each folder's model card again from its files (no evaluation; index.yml unchanged)",
    )
    args = p.parse_args()
    from harness.agents.baselines import estimate

    if args.cards_only:
        from harness.agents.hub import rewrite_card

        index = run_record.read_mapping(args.out / "index.yml")
        for entry in index["folders"]:
            folder, repo = args.out / entry["folder"], args.org + "/" + entry["folder"]
            print(f"wrote {rewrite_card(folder, repo, selection_text(entry, index))}")
        return

    sweep = load_sweep(args.sweep)
    sweep_folder = args.log_folder / sweep.name
    seeds = sorted({run.seed for run in sweep.runs})
    algos = list(dict.fromkeys(run.algo for run in sweep.runs))
    kept = _kept_entries(args.out, _chosen_folders(algos, args.tasks, args.algos, args.folders), algos, args.tasks)
    commit = run_record.git_state()["commit"]
    entries: list[dict[str, Any]] = []
    baselines: dict[str, dict[str, Any]] = {}
    results_by_folder: dict[str, list[float]] = {}
    env_kwargs: dict[str, Any] = {}
    for task in args.tasks:
        for algo in algos:
            name = f"{algo}-{task}"
            if name in kept:
                entries.append(kept[name])
                results = run_record.read_mapping(args.out / name / "results.json")
                results_by_folder[name] = [float(r) for r in results["returns"]]
                env_kwargs = results["env_kwargs"]
                continue
            finals = final_returns(sweep_folder, algo, task, seeds)
            if len(finals) < len(seeds):
                sys.exit(f"error: {algo} on {task}: only seeds {sorted(finals)} of {seeds} are finished")
            best = max(sorted(finals), key=lambda s: finals[s])
            cmd = [sys.executable, "-m", "harness.push_to_hub", "--algo", algo, "--env", task]
            cmd += ["-f", str(sweep_folder), "--exp-id", str(best + 1), "--repo-id", f"{args.org}/{name}"]
            cmd += ["--output-dir", str(args.out / name), "--offline", "--n-eval-episodes", str(args.episodes)]
            cmd += ["--seed", str(ESTIMATE_SEED), "--num-threads", "1"]
            cmd += ["--without-optimizer-state"] if args.without_optimizer_state else []
            print("+", " ".join(cmd[1:]), flush=True)
            subprocess.run(cmd, check=True, cwd=ROOT)
            results = run_record.read_mapping(args.out / name / "results.json")
            results_by_folder[name] = [float(r) for r in results["returns"]]
            env_kwargs = results["env_kwargs"]
            entries.append(
                {
                    "folder": name,
                    "algo": algo,
                    "task": task,
                    "seed": best,
                    "chosen_by": f"highest final evaluation return of seeds {seeds}",
                    "final_eval_return_by_seed": {s: round(finals[s], 3) for s in sorted(finals)},
                    "published_eval": interval(results["returns"]),
                    "published_at_commit": commit,
                }
            )
        baselines[task] = {}
        for policy in ("random", "zero"):
            returns = [float(r) for r in estimate(policy, task, env_kwargs).returns]
            baselines[task][policy] = {**interval(returns), "returns": returns}
    for entry in entries:
        for policy, stats in baselines[entry["task"]].items():
            entry[f"beats_{policy}"] = beats_interval(results_by_folder[entry["folder"]], stats["ci_high"])
    # The CPU kind matters: a replay on another kind diverges (tests/harness/agents/test_published.py).
    machine = run_record.machine()
    index = {
        "command": "python benchmarks/publish_best.py " + " ".join(sys.argv[1:]),
        "commit": commit,
        "machine": {key: machine[key] for key in ("hostname", "cpu", "cpu_capability", "cpus")},
        "episodes": args.episodes,
        "baseline_episodes": ESTIMATE_EPISODES,
        "eval_seed": ESTIMATE_SEED,
        "rule": "beats_<baseline>: the published evaluation's 95% Student-t interval (its episodes: seeds "
        "eval_seed .. eval_seed + episodes - 1) lies above the baseline's (the reports' estimate: seeds "
        "eval_seed .. eval_seed + baseline_episodes - 1, the evaluation's first episodes)",
        "baselines": baselines,
        "folders": entries,
    }
    run_record.write_yaml(args.out / "index.yml", index)
    print(f"wrote {args.out / 'index.yml'}")
    from harness.agents.hub import rewrite_card

    for entry in entries:  # each card says why its seed was published, and against what
        rewrite_card(args.out / entry["folder"], args.org + "/" + entry["folder"], selection_text(entry, index))


def selection_text(entry: dict[str, Any], index: dict[str, Any]) -> str:
    """The card's sentence on why this seed was published: the rule, every seed's figure, the verdict."""
    finals = ", ".join(f"seed {s}: {v:.1f}" for s, v in entry["final_eval_return_by_seed"].items())
    verdict = "; ".join(
        f"{'beats' if entry.get(f'beats_{p}') else 'does not beat'} the {p} policy" for p in ("random", "zero")
    )
    return (
        f"Why this seed: of the sweep's seeds it has the {entry['chosen_by']} (the sweep's last "
        f"evaluations: {finals}), so it is one seed's result, not the benchmark's. On the {index['episodes']} "
        f"episodes above it {verdict} (95% Student-t intervals; the baselines are the reports' estimate, "
        f"their {index.get('baseline_episodes', index['episodes'])} episodes the first of these: "
        f"`index.yml` beside this folder)."
    )


def _chosen_folders(
    algos: list[str], tasks: list[str], chosen_algos: list[str] | None, chosen_folders: list[str] | None
) -> set[str] | None:
    """The folders to publish again: ``--algos`` on every task, plus ``--folders``; None for all.

    :raises SystemExit: for an algorithm the sweep does not have, or a folder name that is not
        one of the sweep's ``<algo>-<task>`` on ``tasks``.
    """
    if chosen_algos is None and chosen_folders is None:
        return None
    unknown = sorted(set(chosen_algos or []) - set(algos))
    if unknown:
        sys.exit(f"error: --algos {' '.join(unknown)}: not in the sweep (its algorithms: {', '.join(algos)})")
    every = [f"{algo}-{task}" for task in tasks for algo in algos]
    strays = sorted(set(chosen_folders or []) - set(every))
    if strays:
        sys.exit(f"error: --folders {' '.join(strays)}: not a folder of these tasks (they are: {', '.join(every)})")
    return {f"{algo}-{task}" for algo in chosen_algos or [] for task in tasks} | set(chosen_folders or [])


def _kept_entries(out: Path, chosen: set[str] | None, algos: list[str], tasks: list[str]) -> dict[str, dict[str, Any]]:
    """The index entries left as they are, by folder: all but ``chosen`` (none when ``chosen`` is None).

    :raises SystemExit: for a kept folder missing from ``index.yml`` (nothing to keep: publish it too).
    """
    if chosen is None:
        return {}
    if not (out / "index.yml").is_file():
        sys.exit(f"error: --algos/--folders keep the other folders' entries, but {out / 'index.yml'} does not exist")
    index = run_record.read_mapping(out / "index.yml")
    previous = {e["folder"]: e for e in index["folders"]}
    kept = {}
    for task in tasks:
        for algo in algos:
            name = f"{algo}-{task}"
            if name in chosen:
                continue
            if name not in previous:
                sys.exit(f"error: {name} is not in {out / 'index.yml'}: publish it too (add it to --folders)")
            kept[name] = {k: v for k, v in previous[name].items() if not k.startswith("beats_")}
            kept[name].setdefault("published_at_commit", index["commit"])
    return kept


if __name__ == "__main__":
    main()
