r"""Issue 21's fresh-seed check: a tuned entry against the current one, seed for seed.

Each argument is one sweep folder (``<log folder>/<sweep name>``); its name labels the entry. For
every (entry, algorithm, task) it prints, per seed, the evaluations and two measures, and over
seeds the mean, the 95% Student-t interval and whether it beats the random and zero-action
baselines (the report's rule, ``harness.report.stats.beats``: the interval lies above theirs):

- ``final``: the last evaluation (the studies' objective);
- ``last-k``: the mean of the last ``k`` evaluations (default 3: 200k-300k steps at the check's
  budget), the steadier measure the check decides on, because one evaluation of a run on
  reach_site moves by 10 between two evaluations 50k steps apart (results/onpolicy_tuning/).

The rule, declared before the check's runs finished: the tuned entry wins where its seed mean of
``last-k`` is higher than the current entry's on the same seeds and budget (while one entry's
runs are still going, the verdict compares the seeds both have finished and says which are to
come); the table also says whether the two intervals are apart, so a win inside the noise reads
as one.

    python benchmarks/onpolicy_check.py results/onpolicy_check/runs/cpu_onpolicy_check \\
        results/onpolicy_check/runs/cpu_onpolicy_check_current -o results/onpolicy_check/check.md
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from harness.agents.baselines import ESTIMATE_EPISODES, ESTIMATE_SEED
from harness.cli.errors import ConfigError
from harness.report.reference import baseline_cells
from harness.report.runs import Run, algo_key, load_runs
from harness.report.stats import Cell, beats, cell_interval, mean_interval
from harness.report.tables import provenance


def _measures(run: Run, last: int) -> tuple[float, float]:
    """The run's final evaluation and the mean of its last ``last`` evaluations (the report's rule)."""
    final, mean_last = run.final_eval(), run.final_eval(window=last)
    if final is None or mean_last is None:
        raise ConfigError(f"{run.folder}: {len(run.eval_returns)} evaluations, --last {last} needs at least {last}")
    return final, mean_last


def _interval(values: list[float]) -> str:
    low, high = mean_interval(values)
    return f"[{low:.1f}, {high:.1f}]"


Entries = dict[str, dict[str, dict[str, list[Run]]]]  # entry -> algo -> task -> runs, seeds in order


def _load(folders: list[Path]) -> tuple[Entries, list[str]]:
    """The finished runs of each sweep folder, by entry (the folder's name), algorithm and task."""
    entries: Entries = {}
    skipped: list[str] = []
    for folder in folders:
        if not folder.is_dir():
            raise ConfigError(f"{folder}: no such sweep folder")
        runs, notes = load_runs(folder)
        skipped += notes
        by: dict[str, dict[str, list[Run]]] = defaultdict(lambda: defaultdict(list))
        for run in sorted(runs, key=lambda r: (algo_key(r.algo), r.task, r.seed)):
            by[run.algo][run.task].append(run)
        entries[folder.name] = by
    return entries, skipped


def _seeds(seeds: list[int]) -> str:
    """``seed 3`` or ``seeds 3, 4``."""
    return ("seed " if len(seeds) == 1 else "seeds ") + ", ".join(map(str, seeds))


def _verdict(algo: str, task: str, by_entry: dict[str, dict[int, float]], last: int) -> str:
    """Which of two entries has the higher mean on the seeds both have run, and whether intervals are apart.

    A seed one entry has not finished yet is left out of both sides (the rule compares the same
    seeds), and the line says which seeds are still to come.
    """
    names = list(by_entry)
    common = sorted(set(by_entry[names[0]]).intersection(by_entry[names[1]]))
    pending = sorted(set(by_entry[names[0]]).symmetric_difference(by_entry[names[1]]))
    waiting = f"; {_seeds(pending)} not finished by both yet" if pending else ""
    if not common:
        return f"- {algo} on {task}: no seed finished by both entries yet{waiting}"
    values = {name: [by_entry[name][seed] for seed in common] for name in names}
    high, low = sorted(names, key=lambda n: -float(np.mean(values[n])))
    if len(common) < 2:
        spread = "one seed, no interval"
    elif mean_interval(values[high])[0] > mean_interval(values[low])[1]:
        spread = "intervals apart"
    else:
        spread = "intervals overlap"
    return (
        f"- {algo} on {task}: {high} ({np.mean(values[high]):.1f}) above {low} ({np.mean(values[low]):.1f}) "
        f"on last-{last} over {_seeds(common)}; {spread}{waiting}"
    )


def _baseline_lines(baselines: dict[str, dict[str, Cell]]) -> list[str]:
    """One line per task and baseline policy: mean and 95% interval over its episodes."""
    lines = []
    for task, cells in sorted(baselines.items()):
        for policy, c in cells.items():
            low, high = cell_interval(c)
            lines.append(f"- {task}, {policy}: {c.mean:.1f} [{low:.1f}, {high:.1f}] over {c.n} episodes")
    return lines


def check(folders: list[Path], last: int, baseline_episodes: int, baseline_seed: int) -> str:
    """The check's markdown: per entry and seed, then over seeds, with the verdict per algorithm."""
    entries, skipped = _load(folders)
    grouped: dict[str, dict[str, list[Run]]] = defaultdict(dict)
    for by in entries.values():
        for algo, tasks in by.items():
            for task, runs in tasks.items():
                grouped[task].setdefault(algo, []).extend(runs)
    baselines, base_notes = baseline_cells(grouped, baseline_episodes, baseline_seed)

    lines = [
        "# Fresh-seed check of the tuned on-policy entries",
        "",
        f"Measures per seed: `final` = the last evaluation; `last-{last}` = the mean of the last {last} evaluations "
        "(each evaluation the mean of its deterministic episodes). Over seeds: mean, 95% Student-t interval of "
        "the seed mean, and whether that interval lies above the baseline's (over its episodes).",
        "",
        f"| entry | algo | task | seed | evaluations (agent steps: return) | final | last-{last} |",
        "|---|---|---|---|---|---|---|",
    ]
    finals: dict[tuple[str, str], dict[str, list[float]]] = defaultdict(dict)
    lasts: dict[tuple[str, str], dict[str, dict[int, float]]] = defaultdict(dict)  # entry -> seed -> last-k
    for name, by in entries.items():
        for algo in sorted(by, key=algo_key):
            for task, runs in sorted(by[algo].items()):
                measured = [_measures(run, last) for run in runs]
                finals[(algo, task)][name] = [m[0] for m in measured]
                lasts[(algo, task)][name] = {run.seed: m[1] for run, m in zip(runs, measured, strict=True)}
                for run, (final, mean_last) in zip(runs, measured, strict=True):
                    evals = ", ".join(
                        f"{s // 1000}k: {r:.1f}" for s, r in zip(run.eval_steps, run.eval_returns, strict=True)
                    )
                    lines.append(f"| {name} | {algo} | {task} | {run.seed} | {evals} | {final:.1f} | {mean_last:.1f} |")
    lines += [
        "",
        f"| algo | task | entry | seeds | final: mean [95% CI] | last-{last}: mean [95% CI] | last-{last} beats random "
        "| beats zero |",
        "|---|---|---|---|---|---|---|---|",
    ]
    verdicts = []
    for key in sorted(lasts, key=lambda k: (algo_key(k[0]), k[1])):
        (algo, task), base = key, baselines.get(key[1], {})
        for name, per_seed in lasts[key].items():
            values = list(per_seed.values())
            lines.append(
                f"| {algo} | {task} | {name} | {len(values)} | {np.mean(finals[key][name]):.1f} "
                f"{_interval(finals[key][name])} | {np.mean(values):.1f} {_interval(values)} | "
                f"{beats(values, base.get('random'))} | {beats(values, base.get('zero'))} |"
            )
        if len(lasts[key]) == 2:
            verdicts.append(_verdict(algo, task, lasts[key], last))
    lines += ["", "## Baselines", "", *_baseline_lines(baselines)]
    lines += ["", f"## Verdict (higher seed mean of last-{last} wins)", "", *(verdicts or ["- nothing to compare"])]
    lines += ["", "## Provenance", "", *provenance([r for by in grouped.values() for rs in by.values() for r in rs])]
    lines += [f"- baselines: {baseline_episodes} episodes from seed {baseline_seed}"]
    lines += [f"- note: {n}" for n in base_notes + skipped]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Print (and with ``-o`` write) the check's markdown."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path, help="sweep folders, one per entry")
    parser.add_argument("-o", "--output", type=Path, help="write the markdown here too")
    parser.add_argument("--last", type=int, default=3, help="evaluations averaged per seed (default 3)")
    parser.add_argument("--baseline-episodes", type=int, default=ESTIMATE_EPISODES)
    parser.add_argument("--baseline-seed", type=int, default=ESTIMATE_SEED)
    args = parser.parse_args(argv)
    try:
        text = check(args.folders, args.last, args.baseline_episodes, args.baseline_seed)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(text, end="")
    if args.output:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
