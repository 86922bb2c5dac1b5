"""Write every file of a report: the tables, their CSV, the figures and ``report.md``."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from harness.agents.baselines import ESTIMATE_EPISODES, ESTIMATE_SEED
from harness.cli.errors import ConfigError
from harness.records import run_record
from harness.report import reference_check
from harness.report.plots import plot_algo_bars, plot_bars, plot_curves, plot_eval_curves
from harness.report.reference import baseline_cells, load_paper
from harness.report.reference_curves import reference_bands
from harness.report.runs import Run, algo_key, algos_for, group, load_runs, row_task, unique_runs
from harness.report.stats import aggregates, final_scores, mer_cells
from harness.report.tables import final_markdown, mer_markdown, mer_rows, provenance, summary_lines, write_csv


def expected_algos(runs: Sequence[Run]) -> set[str]:
    """The algorithms the runs were meant to cover: their sweep files' lists, plus those present.

    A run trained by a sweep records its sweep file (``run.yml`` ``sweep.file``, a project path);
    a file that cannot be read (a clone without it) adds nothing.
    """
    expected = {run.algo for run in runs}
    files = {str((run.record.get("sweep") or {}).get("file")) for run in runs if run.record.get("sweep")}
    for name in sorted(files):
        path = next((p for p in (Path(name), run_record.REPO_ROOT / name) if p.is_file()), None)
        if path is not None:
            # Only its list of algorithms is read (no validation: the report imports no learner).
            algos = run_record.read_mapping(path).get("algos")
            expected |= {str(a) for a in algos} if isinstance(algos, list) else set()
    return expected


def short_run_notes(runs: Sequence[Run]) -> list[str]:
    """A note for each run whose budget ended before it learned (its ``config.yml`` says so).

    Off-policy: ``learning_starts`` at or above the steps trained, so no update ran; on-policy:
    fewer steps than one rollout (``n_steps`` x ``n_envs``), so it learned from one rollout only.
    """
    notes = []
    for run in runs:
        config = run_record.read_mapping(run.folder / run.task / "config.yml", missing_ok=True)
        starts, n_steps = config.get("learning_starts"), config.get("n_steps")
        where = f"{run.algo}/{run.folder.name}"
        if isinstance(starts, int):  # off-policy (DrQ-v2's n_steps is its n-step return, not a rollout)
            if run.steps <= starts:
                notes.append(f"{where}: trained {run.steps} agent steps, learning_starts {starts}: no update ran")
        elif isinstance(n_steps, int):
            rollout = n_steps * int(config.get("n_envs") or 1)
            if run.steps <= rollout:
                notes.append(f"{where}: trained {run.steps} agent steps, one rollout of {rollout}: one update only")
    return notes


def build_report(
    log_folder: Path | Sequence[Path],
    out: Path,
    *,
    baseline_episodes: int = ESTIMATE_EPISODES,
    baseline_seed: int = ESTIMATE_SEED,
    iqm_tasks: Sequence[str] | None = None,
    paper_csv: Path | None = None,
    command: str = "",
    refuse_mixed: bool = False,
    curve_style: str = "default",
    duplicates: str = "error",
    final_window: int = 1,
) -> Path:
    """Write every file of the report for the runs under ``log_folder`` (one or several) into ``out``.

    Runs of several folders are grouped as those of one (never pooled unless alike); one seed
    found twice is an error, or with ``duplicates="newest"`` the newer run (:func:`unique_runs`).
    ``final_window``: a seed's final return is the mean of its last that many evaluations at or
    before the matched budget (1: the last evaluation).

    :return: the path of ``report.md``.
    """
    folders = [log_folder] if isinstance(log_folder, Path) else list(log_folder)
    runs, skipped = [], []
    for folder in folders:
        found, left = load_runs(folder)
        runs += found
        skipped += left
    runs, duplicate_notes = unique_runs(runs, duplicates)
    if not runs:
        where = ", ".join(repr(str(f)) for f in folders)
        raise ConfigError(f"no finished runs under {where}" + (f" (skipped: {skipped})" if skipped else ""))
    out.mkdir(parents=True, exist_ok=True)
    grouped = group(runs, refuse_mixed)
    mer = mer_cells(grouped)
    paper = load_paper(paper_csv)
    baselines, notes = baseline_cells(grouped, baseline_episodes, baseline_seed)
    finals = final_scores(grouped, final_window)
    aggs = aggregates(finals, iqm_tasks)
    mer_md = mer_markdown(mer, baselines, paper)
    references, reference_notes = reference_bands(grouped)
    compared = reference_check.comparisons(grouped, references, finals, baselines, final_window)
    final_md = final_markdown(finals, aggs, baselines, final_window)
    if compared:
        final_md += "\n" + reference_check.markdown(compared)
        reference_check.plot(compared, grouped, out / "reference.png")
    (out / "mer.md").write_text(mer_md)
    write_csv(out / "mer.csv", mer_rows(mer, baselines, paper))
    (out / "final.md").write_text(final_md)
    final_rows = [
        {"task": t, "matched_budget": b, "algo": a, "seed": r.seed, "final_return": r.final_eval(b, final_window)}
        for t, (b, _) in finals.items()
        if b is not None
        for a, seeds in grouped[t].items()
        for r in seeds
    ]
    write_csv(out / "final.csv", final_rows)
    write_csv(
        out / "iqm.csv",
        [{"algo": a.algo, "iqm": a.iqm, "ci_low": a.low, "ci_high": a.high, "tasks": " ".join(a.tasks),
          "runs_per_task": a.runs_per_task} for a in aggs],
    )  # fmt: skip
    plot_eval_curves(grouped, finals, baselines, out / "curves.png", final_window, references)
    plot_curves(grouped, baselines, out / "training_curves.png", curve_style, references)
    plot_bars(mer, baselines, out / "bars.png")
    plot_algo_bars(mer, baselines, out / "algo_bars.png")
    # Missing means missing from what was asked for: the sweep files the runs came from, else
    # the algorithms present elsewhere in the report. DrQ-v2 has no state-vector entries, so a
    # _features task never misses it.
    expected = expected_algos(runs)
    missing = [
        f"{task}: no runs of {', '.join(absent)}"
        for task, by_algo in grouped.items()
        if (
            absent := [a for a in sorted(expected, key=algo_key) if a in algos_for(row_task(task)) and a not in by_algo]
        )
    ]
    partial = [*missing, *notes, *short_run_notes(runs), *duplicate_notes, *(f"skipped {s}" for s in skipped)]
    split = [row for row in grouped if row != row_task(row)]
    groups_line = (
        "- rows split because their runs differ in settings (never pooled): " + "; ".join(split)
        if split
        else "- every cell pools runs made with the same protocol, env settings and budget"
    )
    parts = [
        "# Benchmark report",
        "",
        f"Generated by `{command}`." if command else "",
        "",
        *provenance(runs),
        groups_line,
        f"- baselines: {baseline_episodes} episodes per policy from seed {baseline_seed}"
        if baseline_episodes > 0
        else "- baselines: not played",
        "",
        "## Summary: what beats the random and zero-action baselines",
        "",
        *summary_lines(finals, baselines),
        "",
        "## Mean Episode Reward (the paper's Table II)",
        "",
        mer_md,
        "## Final performance at matched budgets",
        "",
        final_md,
        "## Figures",
        "",
        "![evaluation curves: deterministic episodes, up to each row's matched budget](curves.png)",
        "",
        "![training curves: training episodes, exploration on](training_curves.png)",
        "",
        *(f"- {row}: {c.label} from {c.source}, {c.licence}" for row, c in references.items()),
        *(f"- {note}" for note in reference_notes),
        *([""] if references or reference_notes else []),
        *reference_check.report_lines(compared),
        "![MER per task and algorithm](bars.png)",
        "",
        "![MER per algorithm, averaged over tasks (the paper's Fig. 3)](algo_bars.png)",
        "",
        "## Partial data",
        "",
        *(f"- {line}" for line in partial),
        "" if partial else "- none: every algorithm ran on every task",
        "",
    ]
    path = out / "report.md"
    path.write_text("\n".join(parts))
    return path
