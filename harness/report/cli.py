"""Turn run folders into the paper's table and figures, with baselines and honest aggregates.

    python -m harness.report -f logs -o results/my_benchmark [--baseline-episodes 30]
    python -m harness.report --run logs/td3/reach_site_features_1 -o /tmp/td3   # one run, in seconds

Writes into the output folder:

- ``mer.md`` / ``mer.csv``: the paper's Table II metric, MER: for each run the mean return of
  all its *training* episodes (``*.monitor.csv``), then mean and population std over seeds; the
  best three algorithms per task are marked; random and zero-action baselines beside them and
  the paper's own numbers (``harness/data/rmbench_paper_mer.csv``) below.
- ``final.md`` / ``final.csv``: final performance, the mean evaluation return (``evaluations.npz``)
  at the largest env-step budget every run of the task reached (matched budgets), mean and std
  over seeds; and across tasks the interquartile mean with 95% stratified-bootstrap confidence
  intervals (rliable).
- ``curves.png``, the headline: evaluation return (``evaluations.npz``: deterministic episodes,
  as rl-zoo and the paper evaluate) vs agent steps, one panel per row, mean and one std over
  seeds up to the matched budget, each seed smoothed over ``--final-window`` evaluations, so
  each curve ends at ``final.md``'s figure; ``training_curves.png``: training episode return
  (exploration on), a trailing mean of up to 10 episodes (never zero-padded), mean and one std
  over seeds; x in control steps where a panel's runs differ in action repeat;
  ``bars.png``: MER per algorithm, one panel per task.
- ``report.md``: all of the above with the runs' commits, machines and budgets.

Partial data is labelled rather than hidden: seed counts are printed with every number, runs of
different lengths say so, and unfinished or empty runs are listed as skipped.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

from harness.agents.baselines import ESTIMATE_EPISODES, ESTIMATE_SEED
from harness.cli import flags
from harness.cli.errors import ConfigError, check_episode_seeds, check_int, run_cli
from harness.cli.flags import flag, parse_args
from harness.report.build import build_report
from harness.report.curves import CURVE_STYLES
from harness.report.runs import DUPLICATE_POLICIES
from harness.report.single import report_run
from wrappers.registry import resolve_task


@dataclass(frozen=True, kw_only=True)
class Args:
    """The flags, typed and checked: each field is one flag.

    ``iqm_tasks`` ``None``: every task; ``paper_csv`` ``None``: the bundled copy; exactly one of
    ``log_folder`` and ``run``; ``baseline_episodes`` ``None``: the baseline estimate's
    episode count (:data:`harness.agents.baselines.ESTIMATE_EPISODES`), or 0 with ``run``.
    """

    log_folder: list[str] | None = flag(
        "-f",
        "--log-folder",
        default=None,
        action="append",
        exclusive="which",
        exclusive_required=True,
        help="a folder of run folders (a sweep's folder, rl-zoo's logs/); repeat -f to report several together",
    )
    run: str | None = flag(
        "--run",
        default=None,
        exclusive="which",
        help="one run folder (<algo>/<task>_<N>, finished or not): its evaluation and training curves only, "
        "in seconds (run.png, run.md); baselines only with --baseline-episodes",
    )
    output: str = flag("-o", "--output", help="folder to write the report into")
    baseline_episodes: int | None = flag(
        "--baseline-episodes",
        default=None,
        help="episodes per baseline and task (0: none); default 30, or 0 with --run",
    )
    baseline_seed: int = flag("--baseline-seed", default=ESTIMATE_SEED, help="seed of the first baseline episode")
    iqm_tasks: list[str] | None = flag("--iqm-tasks", default=None, help="aggregate over exactly these tasks")
    paper_csv: str | None = flag("--paper-csv", default=None, help="the paper's table (default: the bundled copy)")
    curve_style: str = flag(
        "--curve-style",
        default="default",
        choices=CURVE_STYLES,
        help="training_curves.png: default (every episode, agent steps) or paper (Fig. 2: 2000-control-step blocks)",
    )
    final_window: int = flag(
        "--final-window",
        default=1,
        help="a seed's final return: the mean of its last K evaluations at or before the matched budget",
    )
    refuse_mixed: bool = flag(
        "--refuse-mixed",
        default=False,
        help="fail when the runs of a cell differ in protocol, env settings or budget (default: split the row)",
    )
    duplicates: str = flag(
        "--duplicates",
        default="error",
        choices=DUPLICATE_POLICIES,
        help="two run folders of one seed with the same settings: refuse, or keep the newer (listed in the report)",
    )

    def __post_init__(self) -> None:
        """Check every flag before any run folder is read or anything written."""
        if self.baseline_episodes is not None:
            check_int("--baseline-episodes", self.baseline_episodes, 0)
        episodes = ESTIMATE_EPISODES if self.baseline_episodes is None else self.baseline_episodes
        check_episode_seeds("--baseline-seed", self.baseline_seed, episodes)
        check_int("--final-window", self.final_window, 1)
        for task in self.iqm_tasks or []:
            canonical = resolve_task(task).name  # an unknown task: one line with a "did you mean"
            if canonical != task:
                raise ConfigError(f"--iqm-tasks names tasks as the report's rows do: {canonical!r}, not {task!r}")
        if self.paper_csv is not None and not Path(self.paper_csv).is_file():
            raise ConfigError(f"--paper-csv {self.paper_csv!r} does not exist")
        for folder in self.log_folder or []:
            if not Path(folder).is_dir():
                raise ConfigError(f"log folder {folder!r} does not exist")
        if self.run is not None and not Path(self.run).is_dir():
            raise ConfigError(f"--run {self.run!r} does not exist")


def build_parser() -> argparse.ArgumentParser:
    """The CLI, generated from :class:`Args`."""
    return flags.build_parser(Args, "python -m harness.report", __doc__.splitlines()[0])


def main(argv: list[str] | None = None) -> int:
    """Entry point: exit code 2 with one line on bad input."""

    def body() -> None:
        args = parse_args(Args, build_parser(), argv)
        if args.run is not None:
            episodes = args.baseline_episodes or 0
            print(f"wrote {report_run(Path(args.run), Path(args.output), episodes, args.baseline_seed)}")
            return
        command = "python -m harness.report " + " ".join(argv if argv is not None else sys.argv[1:])
        path = build_report(
            [Path(f) for f in args.log_folder or []],
            Path(args.output),
            baseline_episodes=ESTIMATE_EPISODES if args.baseline_episodes is None else args.baseline_episodes,
            baseline_seed=args.baseline_seed,
            iqm_tasks=args.iqm_tasks,
            paper_csv=Path(args.paper_csv) if args.paper_csv else None,
            command=command,
            refuse_mixed=args.refuse_mixed,
            duplicates=args.duplicates,
            curve_style=args.curve_style,
            final_window=args.final_window,
        )
        print(f"wrote {path}")

    return run_cli(body)
