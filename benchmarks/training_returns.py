r"""How far each run's training episodes moved: their returns early and late, beside its evaluations.

An evaluation is ten deterministic episodes at one moment; the training episodes are thousands,
played by the stochastic policy the algorithm actually updates. This script puts the two side by
side for every finished run under a sweep folder: the mean and median return of the first and
the last ``--episodes`` training episodes (in order of completion, over all envs), the share of
those episodes above ``--above``, and the run's best and last evaluations and the mean of its
last three (``Run.final_eval``, the report's rule). ``--per-steps N`` adds a second table: each
run's mean training return over the episodes that ended in each block of N agent steps, which
shows when a run learned and whether it fell back. Rewards are raw (the monitor files sit inside
any VecNormalize). Pure arithmetic on committed files: the same folder gives the same bytes.

Usage::

    python benchmarks/training_returns.py -f results/onpolicy_1m/runs/cpu_onpolicy_1m --task \
        reach_site_features --out results/onpolicy_1m/training_returns_reach_site.md
    python benchmarks/training_returns.py -f results/ppo_duplo_kl_1m/runs/cpu_ppo_duplo_kl_1m --task \
        reach_duplo_features --per-steps 100000 --out results/ppo_duplo_kl_1m/training_returns.md
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from harness.cli.errors import ConfigError
from harness.report.plots import step_label
from harness.report.runs import Run, algo_key, display_name, load_runs

#: The evaluations averaged in the "mean of the last evaluations" column (the 1M table's rule).
WINDOW = 3


def _eval(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.1f}"


def run_row(run: Run, episodes: int, above: float) -> str:
    """One markdown row: the run's early and late training returns and its evaluations.

    :param run: a finished run.
    :param episodes: how many training episodes make "first" and "last".
    :param above: the return a training episode is counted above.
    """
    if len(run.returns) < 2 * episodes:
        raise ConfigError(f"{run.folder}: {len(run.returns)} training episodes, fewer than 2 x --episodes {episodes}")
    first, last = run.returns[:episodes], run.returns[-episodes:]
    best = float(run.eval_returns.max()) if len(run.eval_returns) else None
    return (
        f"| {display_name(run.algo)} | {run.seed} | {len(run.returns)} "
        f"| {first.mean():.1f} / {last.mean():.1f} | {np.median(first):.1f} / {np.median(last):.1f} "
        f"| {100 * (first > above).mean():.0f}% / {100 * (last > above).mean():.0f}% "
        f"| {_eval(best)} | {_eval(run.final_eval(window=WINDOW))} | {_eval(run.final_eval())} |"
    )


def block_means(run: Run, per_steps: int, blocks: int) -> list[float | None]:
    """Mean training return of the run's episodes that ended in each block of ``per_steps`` agent steps.

    Block ``i`` holds the episodes whose last agent step lies in ``(i * per_steps, (i + 1) * per_steps]``
    (an episode ending exactly on an edge belongs to the block it completes). ``None`` for a block
    in which none ended and for one the run did not train to its end: a run stops a rollout past
    its budget, and the few episodes of that partial block would read as a trend. With several
    envs an episode's end step is the sum of the lengths of all episodes finished by then (as in
    :func:`harness.report.runs.read_monitor`), exact at the edges when ``n_envs`` x the episode
    length divides ``per_steps`` (the reach tasks: 125-step episodes, 1-8 envs, 100k blocks).
    """
    index = (run.episode_end - 1) // per_steps
    return [
        float(run.returns[index == i].mean()) if (i + 1) * per_steps <= run.steps and (index == i).any() else None
        for i in range(blocks)
    ]


def per_steps_table(runs: list[Run], per_steps: int) -> str:
    """The markdown table of every run's block means, one column per block the longest run completed."""
    blocks = max(r.steps // per_steps for r in runs)
    if blocks == 0:
        raise ConfigError(f"--per-steps {per_steps} is longer than every run (longest: {max(r.steps for r in runs)})")
    edges = [step_label((i + 1) * per_steps) for i in range(blocks)]
    head = (
        f"Mean training return of the episodes that ended in each block of {step_label(per_steps)} agent steps "
        "(raw rewards; the column names the block's last step; a block the run did not complete is n/a).\n\n"
        "| algo | seed | " + " | ".join(edges) + " |\n|---|---|" + "---|" * blocks + "\n"
    )
    rows = []
    for run in runs:
        means = " | ".join(_eval(m) for m in block_means(run, per_steps, blocks))
        rows.append(f"| {display_name(run.algo)} | {run.seed} | {means} |")
    return head + "\n".join(rows) + "\n"


def table(folder: Path, task: str, episodes: int, above: float, per_steps: int | None = None) -> str:
    """The markdown table for every finished run of ``task`` under ``folder``, by algorithm and seed.

    :param per_steps: when given, the per-block table of :func:`per_steps_table` follows.
    """
    found, _ = load_runs(folder)
    runs = sorted((r for r in found if r.task == task), key=lambda r: (algo_key(r.algo), r.seed))
    if not runs:
        tasks = ", ".join(sorted({r.task for r in found})) or "none"
        raise ConfigError(f"no finished runs of task {task!r} under {folder} (tasks there: {tasks})")
    head = (
        f"Training episodes of every finished {task} run under `{folder.name}`: first / last {episodes} "
        f"(raw rewards), share above {above:g}; evaluations: 10 deterministic episodes each.\n\n"
        f"| algo | seed | training episodes | mean return, first / last | median, first / last "
        f"| share above {above:g}, first / last | best evaluation "
        f"| mean of last {WINDOW} evaluations | last evaluation |\n"
        "|---|---|---|---|---|---|---|---|---|\n"
    )
    text = head + "\n".join(run_row(r, episodes, above) for r in runs) + "\n"
    return text if per_steps is None else text + "\n" + per_steps_table(runs, per_steps)


def main(argv: list[str] | None = None) -> int:
    """Print (or write) the table; a bad folder or task is a one-line error."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-f", "--folder", type=Path, required=True, help="a sweep's folder of run folders")
    parser.add_argument("--task", required=True, help="the task whose runs to list")
    parser.add_argument("--episodes", type=int, default=800, help="training episodes in 'first' and 'last'")
    parser.add_argument("--above", type=float, default=50.0, help="count training episodes above this return")
    parser.add_argument(
        "--per-steps", type=int, help="also tabulate the mean training return per block of this many agent steps"
    )
    parser.add_argument("--out", type=Path, help="write the table here instead of printing it")
    args = parser.parse_args(argv)
    try:
        if args.episodes < 1:
            raise ConfigError(f"--episodes must be at least 1, got {args.episodes}")
        if args.per_steps is not None and args.per_steps < 1:
            raise ConfigError(f"--per-steps must be at least 1, got {args.per_steps}")
        text = table(args.folder, args.task, args.episodes, args.above, args.per_steps)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if args.out:
        args.out.write_text(text)
    else:
        print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
