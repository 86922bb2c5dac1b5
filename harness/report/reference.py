"""What results are compared against: random and zero-action baselines, and the paper's Table II."""

from __future__ import annotations

import csv
from collections import Counter, defaultdict
from importlib import resources
from pathlib import Path

from harness.agents.baselines import BASELINES
from harness.cli.errors import ConfigError
from harness.records import run_record
from harness.report.runs import Run, row_task
from harness.report.stats import Cell, cell


def load_paper(path: Path | None = None) -> dict[str, dict[str, Cell]]:
    """The paper's Table II (pixels, 5 seeds, unmatched budgets), by task and algorithm."""
    if path is None:
        text = resources.files("harness").joinpath("data/rmbench_paper_mer.csv").read_text()
    else:
        text = run_record.read_text(path, f"--paper-csv {str(path)!r}")
    table: dict[str, dict[str, Cell]] = defaultdict(dict)
    for number, row in enumerate(csv.DictReader(text.splitlines()), start=2):
        try:
            table[row["task"]][row["algo"]] = Cell(float(row["mer_mean"]), float(row["mer_std"]), 5)
        except (KeyError, TypeError, ValueError):
            raise ConfigError(
                f"--paper-csv {str(path)!r} line {number}: expected columns task, algo, mer_mean, mer_std "
                f"with numbers, got {dict(row)!r}"
            ) from None
    return dict(table)


def baseline_cells(
    grouped: dict[str, dict[str, list[Run]]], n_episodes: int, seed: int
) -> tuple[dict[str, dict[str, Cell]], list[str]]:
    """Random and zero-action returns per task, played with the env settings of its runs.

    Played once per inputs and env code (:func:`harness.agents.baselines.cached_baseline`): a report
    regenerated from the same runs replays nothing.
    """
    from harness.agents.baselines import cached_baseline
    from harness.agents.loading import wrapper_kwargs

    out: dict[str, dict[str, Cell]] = {}
    notes: list[str] = []
    if n_episodes <= 0:
        return out, notes
    for task, by_algo in grouped.items():
        settings = Counter(
            tuple(sorted(wrapper_kwargs(r.record.get("env") or {}).items()))
            for seeds in by_algo.values()
            for r in seeds
        )
        chosen, _ = settings.most_common(1)[0]
        if len(settings) > 1:
            notes.append(f"{task}: runs used {len(settings)} env settings; baselines use {dict(chosen)}")
        out[task] = {}
        for policy in BASELINES:
            stats = cached_baseline(policy, row_task(task), n_episodes, seed, dict(chosen))
            out[task][policy] = cell(stats.returns, unit="episodes")
    return out, notes
