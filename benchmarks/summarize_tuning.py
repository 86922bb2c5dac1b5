"""Summarise a tuning recipe's study: its trials, best vs default, and (when run) the fresh-seed check.

Reads only what the recipe wrote (the SQLite study, ``meta.txt``, the exported best YAML, and
for ``benchmarks/tune_sac.sh`` the fresh runs' ``run.yml`` and ``evaluations.npz``) and writes
``<results>/summary.md`` plus a copy of the exported best YAML. Every number in the summary
comes from those files.

    python benchmarks/summarize_tuning.py --study-dir logs/tune_sac --results results/tuning
    python benchmarks/summarize_tuning.py --algo ppo --recipe "bash benchmarks/tune_onpolicy.sh ppo" \
        --study-dir logs/tune_onpolicy --results results/onpolicy_tuning/ppo
    python benchmarks/summarize_tuning.py --algo ppo --task reach_duplo_features \
        --recipe "TASK=reach_duplo_features bash benchmarks/tune_onpolicy.sh ppo" ...
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import optuna
import yaml
from optuna.trial import TrialState

import wrappers
from harness.config.entries import resolve_hyperparams
from harness.config.values import load_yaml
from harness.records import run_record
from harness.tuning.study import trials_table

#: The task of the project's studies; ``--task`` names another (the study ``<algo>-<task>``).
TASK = "reach_site_features"
ARMS = {
    "best": "best trial's exported YAML (`-conf best.yml`)",
    "default": "default entry (`hyperparams/default/sac.yml`, default_features)",
    "default_ls1000": "default entry with `-params learning_starts:1000`",
}


def _fresh_runs(folder: Path, algo: str, task: str = TASK) -> list[dict[str, Any]]:
    runs = []
    for run in sorted((folder / algo).glob(f"{task}_[0-9]*")):  # reach_site_1, not reach_site_features_1
        record = run_record.read_mapping(run / task / "run.yml")
        evaluations = np.load(run / "evaluations.npz")
        last = evaluations["results"][-1]
        runs.append(
            {
                "seed": record["seed"],
                "status": record["status"],
                "steps": int(evaluations["timesteps"][-1]),
                "mean": float(last.mean()),
                "median": float(np.median(last)),
                "episodes": len(last),
                "wall": record.get("wall_time_s"),
                "commit": record["git"]["commit"],
                "dirty": record["git"]["dirty"],
                "machine": record["machine"],
            }
        )
    return runs


def _value(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip()


def _evaluation_lines(study: optuna.Study) -> list[str]:
    lines = []
    for t in study.trials:
        evaluations = t.user_attrs.get("evaluations") or []
        if evaluations:
            points = ", ".join(f"{e['step'] // 1000}k: {e['mean']:.1f}" for e in evaluations)
            lines.append(f"- trial {t.number} ({t.state.name.lower()}): {points}")
    return lines or ["- none yet"]


def _first(*paths: Path) -> Path:
    # The SAC recipe writes its files in the study folder, the on-policy one in <folder>/<algo>/.
    for path in paths:
        if path.is_file():
            return path
    raise FileNotFoundError(f"none of {[str(p) for p in paths]} exists")


def summarize(
    study_dir: Path,
    results: Path,
    algo: str = "sac",
    recipe: str = "bash benchmarks/tune_sac.sh",
    task: str = TASK,
) -> str:
    """Build the Markdown summary of the study ``<algo>-<task>`` (and copy the best YAML into ``results``)."""
    name = f"{algo}-{task}"
    storage = f"sqlite:///{study_dir / algo / name}.db"
    study = optuna.load_study(study_name=name, storage=storage)
    setup = study.user_attrs["setup"]
    meta = _first(study_dir / algo / "meta.txt", study_dir / "meta.txt").read_text().strip()
    states = {s.name: len(study.get_trials(states=(s,))) for s in TrialState}
    walls = [t.user_attrs.get("wall_time_s") for t in study.trials if t.user_attrs.get("wall_time_s")]
    durations = [
        (t.datetime_complete - t.datetime_start).total_seconds()
        for t in study.trials
        if t.datetime_complete and t.datetime_start
    ]
    # The worker exports best.yml when it stops: a running study may have no completed trial, or
    # a best trial but no file yet.
    exported = [p for p in (study_dir / algo / "best.yml", study_dir / "best.yml") if p.is_file()]
    complete = states["COMPLETE"] > 0 and bool(exported)
    results.mkdir(parents=True, exist_ok=True)
    if complete:
        best = study.best_trial
        best_file = exported[0]
        best_entry = load_yaml(best_file)[task]
        default_entry = resolve_hyperparams(algo, wrappers.resolve_task(task)).hyperparams
        shutil.copyfile(best_file, results / f"{algo}_{task}_best.yml")
    other = ", ".join(f"{n} {k.lower()}" for k, n in states.items() if n and k not in ("COMPLETE", "PRUNED"))

    out = [
        f"# Tuning {algo.upper()} on {task}: a {len(study.trials)}-trial Optuna study"
        + (" and a fresh-seed check" if (study_dir / "fresh").is_dir() else ""),
        "",
        f"Recipe: `{recipe}` (exact commands below, from its `meta.txt`).",
        "",
        "```",
        meta,
        "```",
        "",
        "## Budget",
        "",
        f"- Per trial: {setup['n_seeds']} seeds x {setup['n_timesteps']} agent steps "
        f"(action repeat 2, so {2 * setup['n_timesteps']} control steps per seed), evaluated after "
        f"{setup['n_evaluations']} equal chunks with {setup['eval_episodes']} deterministic episodes per seed; "
        "objective: mean over the seeds of the last evaluation. TPE sampler (5 random startup trials), "
        "median pruner (5 startup trials).",
        f"- Trials: {len(study.trials)} ({states['COMPLETE']} complete, {states['PRUNED']} pruned"
        + (f", {other}" if other else "")
        + "); "
        + (
            f"wall time per trial {min(durations):.0f}-{max(durations):.0f} s, "
            f"{sum(durations) / 60:.1f} min in all, one torch thread"
            if durations
            else "no trial has finished yet"
        )
        + (f" (trial-measured: {sum(w for w in walls if w) / 60:.1f} min for completed trials)." if walls else "."),
        (
            "- For scale: TD3 (128x128 nets, batch 128) needs ~60k steps to learn reach_site clearly. What a "
            f"study can find is what learns fastest in {setup['n_timesteps']} steps, and the evaluation noise is "
            "large (reach_site pays only within ~10 cm of the target; a random policy averages ~4-5 per "
            "episode, mostly from episodes that start near it)."
            if task == TASK
            else f"- What a study can find is what learns fastest in {setup['n_timesteps']} steps."
        ),
        "",
        "## Trials",
        "",
        trials_table(study),
        "",
        "Seed mean of each evaluation (agent steps: return), as the pruner saw it:",
        "",
        *_evaluation_lines(study),
        "",
    ]
    if not complete:
        why = "its worker has not exported the best trial yet" if states["COMPLETE"] else "no trial has completed yet"
        return "\n".join([*out, f"No best trial to compare with the default entry: {why}.", ""])
    out += [
        f"## Best trial ({best.number}) against the default entry",
        "",
        f"Study objective of the best trial: {best.value:.2f} (std over its seeds "
        f"{best.user_attrs.get('std', float('nan')):.2f}; seeds {best.user_attrs.get('seeds')}).",
        "",
        "| hyperparameter | default | best trial |",
        "|---|---|---|",
    ]
    for key in sorted(set(best_entry) | set(default_entry)):
        a, b = default_entry.get(key), best_entry.get(key)
        mark = "" if a == b else " **(changed)**"
        out.append(f"| {key} | {_value(a)} | {_value(b)}{mark} |")
    out += [
        "",
        f"`n_timesteps` in the exported file is the tuning budget (the default entry's: "
        f"{default_entry.get('n_timesteps')}).",
        "",
    ]
    if not (study_dir / "fresh").is_dir():
        return "\n".join(out)
    out += [
        "The fresh runs below all use `-n` with the tuning budget.",
        "",
        "## Fresh seeds",
        "",
        "Each arm trained from scratch on seeds the study never used (trial k used seeds 2k, 2k+1), "
        "for the tuning budget, then evaluated once at the end (deterministic episodes, count in "
        "brackets) on the evaluation seed (training seed + 1,000,000).",
        "",
        "| arm | seeds | per-seed mean return (episodes) | mean over seeds +/- std | per-seed median | wall s/run |",
        "|---|---|---|---|---|---|",
    ]
    provenance: set[tuple[str, bool]] = set()
    machines: set[str] = set()
    for arm, label in ARMS.items():
        runs = _fresh_runs(study_dir / "fresh" / arm, algo, task)
        if not runs:
            out.append(f"| {label} | - | not run | | | |")
            continue
        means = np.array([r["mean"] for r in runs])
        per_seed = ", ".join(f"{r['seed']}: {r['mean']:.2f} ({r['episodes']})" for r in runs)
        medians = ", ".join(f"{r['median']:.2f}" for r in runs)
        wall = np.mean([r["wall"] for r in runs if r["wall"] is not None])
        out.append(
            f"| {label} | {len(runs)} | {per_seed} | {means.mean():.2f} +/- {means.std():.2f} | {medians} "
            f"| {wall:.0f} |"
        )
        for r in runs:
            provenance.add((r["commit"], bool(r["dirty"])))
            m = r["machine"]
            machines.add(
                f"{m['hostname']} ({m['cpus']} CPU cores, cuda={m['cuda']}, torch threads {m['torch_threads']})"
            )
    out += [
        "",
        "Fresh runs: commit(s) "
        + ", ".join(f"{c[:10]}{' (checkout had uncommitted changes)' if d else ''}" for c, d in sorted(provenance))
        + "; machine(s): "
        + ", ".join(sorted(machines))
        + ".",
        "",
    ]
    return "\n".join(out)


def copy_study(study_dir: Path, results: Path, algo: str, task: str = TASK) -> Path:
    """Copy the study's SQLite file into ``results`` (SQLite's online backup: safe while workers write).

    A machine without the study's ``logs/`` folder continues it from this copy (copy it back
    to ``<study dir>/<algo>/``). A command recorded with the interpreter's local path is
    written back as ``python``, so the published copy names no local path.
    """
    import sqlite3

    name = f"{algo}-{task}"
    target = results / f"{name}.db"
    target.unlink(missing_ok=True)
    with sqlite3.connect(study_dir / algo / f"{name}.db") as source, sqlite3.connect(target) as copy:
        source.backup(copy)
    study = optuna.load_study(study_name=name, storage=f"sqlite:///{target}")
    words = str(study.user_attrs.get("command", "")).split(" ")
    if words and Path(words[0]).is_absolute():
        study.set_user_attr("command", " ".join(["python", *words[1:]]))
    return target


def main() -> None:
    """Write ``summary.md`` for the study in ``--study-dir``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--study-dir", type=Path, default=Path("logs/tune_sac"))
    parser.add_argument("--results", type=Path, default=Path("results/tuning"))
    parser.add_argument("--algo", default="sac", help="the study <algo>-<task>")
    parser.add_argument("--task", default=TASK, help="the study's task")
    parser.add_argument("--recipe", default="bash benchmarks/tune_sac.sh", help="the command that ran the study")
    parser.add_argument("--copy-study", action="store_true", help="also copy the study's SQLite file into --results")
    args = parser.parse_args()
    task = wrappers.resolve_task(args.task).name  # the study and its files use the short name
    text = summarize(args.study_dir, args.results, args.algo, args.recipe, task)
    if args.copy_study:
        copy_study(args.study_dir, args.results, args.algo, task)
    (args.results / "summary.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
