"""The report's text: Markdown tables, CSV rows, provenance and the summary verdicts."""

from __future__ import annotations

import csv
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from harness.agents.baselines import BASELINES
from harness.report.runs import PAPER_ALGOS, Run, algo_key, paper_task, row_task
from harness.report.stats import (
    BOOTSTRAP_REPS,
    Aggregate,
    Cell,
    beats,
    cell,
    cell_interval,
    mean_interval,
    ranks,
    task_rows,
)

RANK_MARKS = {1: " (1)", 2: " (2)", 3: " (3)"}


def _fmt_ranked(c: Cell | None, rank: int | None, digits: int = 3) -> str:
    if c is None:
        return "—"
    text = c.text(digits) + RANK_MARKS.get(rank or 0, "")
    return f"**{text}**" if rank == 1 else text


def mer_markdown(
    mer: dict[str, dict[str, Cell]], baselines: dict[str, dict[str, Cell]], paper: dict[str, dict[str, Cell]]
) -> str:
    """Our MER table (tasks x algorithms, best three marked), then the paper's for the same tasks."""
    algos = sorted({a for by_algo in mer.values() for a in by_algo}, key=algo_key)
    header = "| task | " + " | ".join(algos) + " | " + " | ".join(BASELINES) + " |"
    rule = "|---" * (1 + len(algos) + len(BASELINES)) + "|"
    lines = [
        "MER (mean training-episode return; mean ± population std over seeds, n = seeds). "
        "(1), (2), (3): the best three algorithms of the row by mean MER, the best in bold.",
        "",
        header,
        rule,
    ]
    for task, cells in mer.items():
        rank = ranks(cells)
        row = [_fmt_ranked(cells.get(a), rank.get(a)) for a in algos]
        base = [baselines.get(task, {}).get(b) for b in BASELINES]
        lines.append(f"| {task} | " + " | ".join(row) + " | " + " | ".join(b.text() if b else "—" for b in base) + " |")
    shown = sorted({paper_task(t) for t in mer if paper_task(t) in paper})
    if shown:
        # A _features row learns from state vectors: the paper's pixel numbers are another problem.
        state_only = all(t.split(" [", 1)[0].endswith("_features") for t in mer)
        what = (
            "the paper's Table II for the base tasks, **from pixels, not comparable** with these state-vector runs"
            if state_only
            else "the paper's Table II for the same tasks"
        )
        lines += [
            "",
            f"For reference, {what} (84x84 pixels, 5 seeds, 400k env steps; DrQ-v2 62.5k):",
            "",
            "| task | " + " | ".join(PAPER_ALGOS) + " |",
            "|---" * (1 + len(PAPER_ALGOS)) + "|",
        ]
        for task in shown:
            rank = ranks(paper[task])
            row = [_fmt_ranked(paper[task].get(a), rank.get(a)) for a in PAPER_ALGOS]
            lines.append(f"| {task} | " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def mer_rows(
    mer: dict[str, dict[str, Cell]], baselines: dict[str, dict[str, Cell]], paper: dict[str, dict[str, Cell]]
) -> list[dict[str, Any]]:
    """The long-format CSV rows of ``mer.csv`` (ours, baselines and the paper's)."""
    rows = []
    for task, cells in mer.items():
        rank = ranks(cells)
        for algo, c in cells.items():
            rows.append(
                {"task": task, "algo": algo, "source": "ours", "mer_mean": c.mean, "mer_std": c.std, "n_seeds": c.n,
                 "steps": "/".join(map(str, c.steps)), "rank": rank.get(algo, "")}
            )  # fmt: skip
        for policy, c in baselines.get(task, {}).items():
            rows.append(
                {"task": task, "algo": policy, "source": "baseline", "mer_mean": c.mean, "mer_std": c.std,
                 "n_seeds": c.n, "steps": "", "rank": ""}
            )  # fmt: skip
    # Once per paper task: reach_site and reach_site_features share the paper's reach_site.
    for task in sorted({paper_task(t) for t in mer if paper_task(t) in paper}):
        rank = ranks(paper[task])
        for algo, c in paper[task].items():
            rows.append(
                {"task": task, "algo": algo, "source": "paper", "mer_mean": c.mean, "mer_std": c.std,
                 "n_seeds": c.n, "steps": "", "rank": rank.get(algo, "")}
            )  # fmt: skip
    return rows


def final_markdown(
    finals: dict[str, tuple[int | None, dict[str, list[float]]]],
    aggs: list[Aggregate],
    baselines: dict[str, dict[str, Cell]] | None = None,
    window: int = 1,
) -> str:
    """Final evaluation returns at matched budgets (with "beats random/zero"), and the across-task IQM table.

    :param window: how many evaluations each seed's final return averages (see :func:`final_scores`).
    """
    baselines = baselines or {}
    lines = [
        "Final performance: mean evaluation return at the matched budget of each task (the last evaluation",
        "every run of the task reached); mean ± population std over seeds, and the 95% t-interval of the",
        "seed mean. *beats random / zero*: that interval lies above the baseline's 95% t-interval",
        "(over its episodes); n/a with one seed.",
        *(
            [
                f"A seed's final return is the mean of its last {window} evaluations at or before the matched",
                "budget (`--final-window`), not of the last one alone.",
            ]
            if window > 1
            else []
        ),
        "",
        "| task | matched budget (agent steps) | algo | final return | 95% CI | seeds | beats random | beats zero |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for task, (budget, scores) in finals.items():
        if budget is None:
            lines.append(f"| {task} | — (a run has no evaluation) | — | — | — | — | — | — |")
            continue
        base = baselines.get(task, {})
        for algo, values in scores.items():
            c = cell(values)
            low, high = mean_interval(values)
            lines.append(
                f"| {task} | {budget} | {algo} | {c.mean:.3f} ± {c.std:.3f} | [{low:.3f}, {high:.3f}] | {c.n} "
                f"| {beats(values, base.get('random'))} | {beats(values, base.get('zero'))} |"
            )
        for policy, c in base.items():
            # What "beats" compares against: the baseline's episodes, with the same interval rule.
            low, high = cell_interval(c)
            lines.append(
                f"| {task} | — | {policy} (baseline) | {c.mean:.3f} ± {c.std:.3f} | [{low:.3f}, {high:.3f}] "
                f"| {c.n} ep. | — | — |"
            )
    lines += [
        "",
        "Across tasks: interquartile mean of the final returns (raw returns, not normalised) with 95%",
        f"stratified-bootstrap confidence intervals (rliable, {BOOTSTRAP_REPS} replications). Compare",
        "rows only over the same tasks.",
        *_one_row_per_task_note(finals),
        "",
        "| algo | IQM | 95% CI | tasks | runs per task |",
        "|---|---|---|---|---|",
    ]
    for a in aggs:
        lines.append(
            f"| {a.algo} | {a.iqm:.3f} | [{a.low:.3f}, {a.high:.3f}] | {', '.join(a.tasks)} | {a.runs_per_task} |"
        )
    return "\n".join(lines) + "\n"


def _one_row_per_task_note(finals: dict[str, tuple[int | None, dict[str, list[float]]]]) -> list[str]:
    # Said only where it applies, so reports without split rows keep their bytes.
    chosen = task_rows({row: b for row, (b, _) in finals.items()}, {row: list(sc) for row, (_, sc) in finals.items()})
    left = sorted(
        f"{row} ({algo})"
        for (algo, task), kept in chosen.items()
        for row, (_, scores) in finals.items()
        if row_task(row) == task and row != kept and algo in scores
    )
    if not left:
        return []
    return [
        "A task with several rows counts once here, by its row with the largest budget; left out: "
        + ", ".join(left)
        + "."
    ]


def write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    """Write ``rows`` (dicts with the same keys) as CSV with a header; an empty file for no rows."""
    if not rows:
        path.write_text("")
        return
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def provenance(runs: Sequence[Run]) -> list[str]:
    """Lines naming the commits, machines and budgets the runs recorded."""
    commits = Counter(
        str((r.record.get("git") or {}).get("commit"))[:10]
        + ("+dirty" if (r.record.get("git") or {}).get("dirty") else "")
        for r in runs
    )
    machines = Counter(
        f"{m.get('hostname')} ({m.get('cpus')} CPUs, cuda={m.get('cuda')}, torch threads {m.get('torch_threads')})"
        for m in (r.record.get("machine") or {} for r in runs)
    )
    budgets = Counter(f"{r.task}: {r.steps}" for r in runs)
    wall = sum(float(r.record.get("wall_time_s") or 0.0) for r in runs)
    return [
        f"- runs: {len(runs)}; total training wall time {wall / 60:.1f} min",
        "- commits: " + ", ".join(f"{c} ({n} runs)" for c, n in commits.items()),
        "- machines: " + ", ".join(f"{m} ({n} runs)" for m, n in machines.items()),
        "- budgets (agent steps): " + ", ".join(f"{b} ({n} runs)" for b, n in sorted(budgets.items())),
    ]


def summary_lines(
    finals: dict[str, tuple[int | None, dict[str, list[float]]]], baselines: dict[str, dict[str, Cell]]
) -> list[str]:
    """Per row: the algorithms whose final return beats both baselines (95% intervals), and the rest."""
    lines = []
    for task, (budget, scores) in finals.items():
        base = baselines.get(task, {})
        if budget is None or not base:
            lines.append(f"- {task}: not decided (no matched evaluation budget or no baselines)")
            continue
        verdicts = {a: (beats(v, base.get("random")), beats(v, base.get("zero"))) for a, v in scores.items()}
        winners = [a for a, (r, z) in verdicts.items() if r == z == "yes"]
        undecided = [a for a, (r, z) in verdicts.items() if "n/a" in (r, z)]
        others = [a for a in verdicts if a not in winners and a not in undecided]
        text = f"- {task} at {budget} agent steps: beat both: {', '.join(winners) or 'none'}"
        text += f"; do not: {', '.join(others) or 'none'}"
        if undecided:
            text += f"; one seed, no interval: {', '.join(undecided)}"
        lines.append(text)
    return lines
