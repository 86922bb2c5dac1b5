"""Summarise finished run folders as a Markdown table, with random and zero-action baselines.

    python benchmarks/summarize_runs.py LOG_FOLDER [--baseline-episodes 10]

One row per run (algo, task, seed, agent steps, wall time, last evaluation mean +/- std), then
baseline rows per task, played with the run's env settings and its evaluation seed. The header
states the commit and machine the runs recorded.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from harness.baselines import run_baseline


def load_runs(root: Path) -> list[dict[str, Any]]:
    """Every finished run under ``root`` with its last evaluation."""
    runs = []
    for record_path in sorted(root.glob("*/*/*/run.yml")):
        record = yaml.safe_load(record_path.read_text())
        if record.get("status") != "finished":
            continue
        evaluations = record_path.parent.parent / "evaluations.npz"
        results = np.load(evaluations)["results"] if evaluations.is_file() else np.empty((0, 0))
        record["eval"] = results[-1] if len(results) else None
        record["folder"] = str(record_path.parent.parent)
        runs.append(record)
    return runs


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log_folder", type=Path)
    parser.add_argument("--baseline-episodes", type=int, default=10)
    args = parser.parse_args()
    runs = load_runs(args.log_folder)
    if not runs:
        raise SystemExit(f"no finished runs under {args.log_folder}")
    commits = sorted({str(r["git"]["commit"])[:10] + ("+dirty" if r["git"]["dirty"] else "") for r in runs})
    hosts = sorted(
        {f"{r['machine']['hostname']} ({r['machine']['cpus']} CPUs, cuda={r['machine']['cuda']})" for r in runs}
    )
    print(f"Commit(s): {', '.join(commits)}; machine(s): {', '.join(hosts)}\n")
    print("| algo | task | seed | agent steps | wall time (s) | final eval return (mean +/- std, n) |")
    print("|---|---|---|---|---|---|")
    for r in runs:
        ev = r["eval"]
        score = "-" if ev is None else f"{ev.mean():.2f} +/- {ev.std():.2f} ({len(ev)})"
        print(f"| {r['algo']} | {r['task']} | {r['seed']} | {r['num_timesteps']} | {r['wall_time_s']} | {score} |")
    done: set[str] = set()
    for r in runs:
        env_kwargs = {k: v for k, v in r["env"].items() if k not in ("task", "render_size")}
        key = f"{r['task']} {env_kwargs}"
        if key in done:
            continue
        done.add(key)
        for policy in ("random", "zero"):
            stats = run_baseline(policy, r["task"], args.baseline_episodes, r["eval_seed"], env_kwargs)
            print(
                f"| {policy} | {r['task']} | {r['eval_seed']} | - | - | "
                f"{stats.mean:.2f} +/- {stats.std:.2f} ({len(stats.returns)}) |"
            )


if __name__ == "__main__":
    main()
