"""Turn run folders into the paper's table and figures, with baselines and honest aggregates.

    python -m harness.report -f logs -o results/my_benchmark [--baseline-episodes 30]

Writes into the output folder:

- ``mer.md`` / ``mer.csv``: the paper's Table II metric, MER: for each run the mean return of
  all its *training* episodes (``*.monitor.csv``), then mean and population std over seeds; the
  best three algorithms per task are marked; random and zero-action baselines beside them and
  the paper's own numbers (``harness/data/rmbench_paper_mer.csv``) below.
- ``final.md`` / ``final.csv``: final performance, the mean evaluation return (``evaluations.npz``)
  at the largest env-step budget every run of the task reached (matched budgets), mean and std
  over seeds; and across tasks the interquartile mean with 95% stratified-bootstrap confidence
  intervals (rliable).
- ``curves.png``: training episode return vs agent steps, one panel per task, a trailing moving
  average over 10 episodes (over fewer at the start, never zero-padded), mean and one std over
  seeds; ``bars.png``: MER per algorithm, one panel per task.
- ``report.md``: all of the above with the runs' commits, machines and budgets.

Partial data is labelled rather than hidden: seed counts are printed with every number, runs of
different lengths say so, and unfinished or empty runs are listed as skipped.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import warnings
from collections import Counter, defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from harness.errors import ConfigError, run_cli

MOVING_AVERAGE = 10
#: Bootstrap replications of the confidence intervals.
BOOTSTRAP_REPS = 5000
RANK_MARKS = {1: " (1)", 2: " (2)", 3: " (3)"}
#: The order of the paper's columns.
ALGO_ORDER = ("vpg", "trpo", "ppo", "ddpg", "td3", "sac", "drqv2")
BASELINE_ROWS = ("random", "zero")


@dataclass
class Run:
    """One finished run folder, reduced to what the report needs.

    :param folder: the run folder (``<log folder>/<algo>/<task>_<N>``).
    :param algo: algorithm.
    :param task: task name.
    :param seed: training seed.
    :param steps: agent steps trained (``num_timesteps``).
    :param returns: return of every training episode, in order of completion.
    :param episode_end: agent steps at the end of each training episode.
    :param eval_steps: agent steps of each evaluation.
    :param eval_returns: mean evaluation return at each evaluation.
    :param record: the run's ``run.yml``.
    """

    folder: Path
    algo: str
    task: str
    seed: int
    steps: int
    returns: np.ndarray
    episode_end: np.ndarray
    eval_steps: np.ndarray
    eval_returns: np.ndarray
    record: dict[str, Any] = field(default_factory=dict)

    @property
    def action_repeat(self) -> int:
        """Control steps per agent step (from the run's env settings)."""
        return int((self.record.get("env") or {}).get("action_repeat") or 1)

    @property
    def control_end(self) -> np.ndarray:
        """Control steps (simulated time, 0.04 s each) at the end of each training episode."""
        return self.episode_end * self.action_repeat

    @property
    def mer(self) -> float:
        """Mean training-episode return over the whole run (the paper's per-seed MER)."""
        return float(np.mean(self.returns))

    def final_eval(self, budget: int) -> float | None:
        """Mean evaluation return of the last evaluation at or before ``budget`` steps."""
        done = self.eval_steps <= budget
        return float(self.eval_returns[done][-1]) if done.any() else None


def read_monitor(folder: Path) -> tuple[np.ndarray, np.ndarray]:
    """Returns and end steps of the training episodes in ``folder``'s ``*.monitor.csv`` files.

    With several envs, episodes are ordered by wall time and their lengths summed, as
    Stable-Baselines3's ``results_plotter`` does.
    """
    rows: list[tuple[float, float, int]] = []
    for path in sorted(folder.glob("*.monitor.csv")):
        with path.open() as handle:
            handle.readline()  # the JSON header line
            for row in csv.DictReader(handle):
                rows.append((float(row["t"]), float(row["r"]), int(row["l"])))
    rows.sort(key=lambda r: r[0])
    returns = np.array([r[1] for r in rows], dtype=np.float64)
    ends = np.cumsum([r[2] for r in rows]).astype(np.int64)
    return returns, ends


def load_runs(root: Path) -> tuple[list[Run], list[str]]:
    """Every finished run under ``root`` (rl-zoo layout), and a note for every folder skipped."""
    runs: list[Run] = []
    skipped: list[str] = []
    for record_path in sorted(root.rglob("run.yml")):
        folder = record_path.parent.parent
        if not any(folder.glob("*.monitor.csv")):
            continue  # not a run folder (a hub export, say)
        record = yaml.safe_load(record_path.read_text()) or {}
        if record.get("status") != "finished":
            skipped.append(f"{folder}: status {record.get('status')!r}")
            continue
        returns, ends = read_monitor(folder)
        if len(returns) == 0:
            skipped.append(f"{folder}: no finished training episode")
            continue
        eval_steps, eval_returns = np.empty(0, np.int64), np.empty(0)
        if (folder / "evaluations.npz").is_file():
            data = np.load(folder / "evaluations.npz")
            eval_steps, eval_returns = data["timesteps"].astype(np.int64), data["results"].mean(axis=1)
        runs.append(
            Run(
                folder=folder,
                algo=str(record["algo"]),
                task=str(record["task"]),
                seed=int(record["seed"]),
                steps=int(record.get("num_timesteps", ends[-1])),
                returns=returns,
                episode_end=ends,
                eval_steps=eval_steps,
                eval_returns=eval_returns,
                record=record,
            )
        )
    return runs, skipped


def algo_key(algo: str) -> tuple[int, str]:
    """Sort algorithms in the paper's order, others after them."""
    return (ALGO_ORDER.index(algo) if algo in ALGO_ORDER else len(ALGO_ORDER), algo)


#: What must be equal for runs to be seeds of one cell (besides task and algorithm).
SETTING_KEYS = ("protocol", "observation", "frame_stack", "action_repeat", "render_quality", "budget")


def settings_of(run: Run) -> dict[str, Any]:
    """The settings that make two runs comparable: protocol, env wrappers, render quality, budget."""
    env = run.record.get("env") or {}
    return {
        "protocol": run.record.get("protocol"),
        "observation": env.get("observation"),
        "frame_stack": env.get("frame_stack"),
        "action_repeat": env.get("action_repeat"),
        "render_quality": env.get("render_quality", run.record.get("render_quality")),
        "budget": run.record.get("n_timesteps"),
    }


def row_task(row: str) -> str:
    """The task of a table row (a split row is ``task [key=value, ...]``)."""
    return row.split(" [", 1)[0]


def group(runs: Iterable[Run], refuse_mixed: bool = False) -> dict[str, dict[str, list[Run]]]:
    """Runs by table row, then algorithm, seeds sorted; unlike runs are never pooled.

    A row is a task. When the runs of one (task, algorithm) differ in any of
    :data:`SETTING_KEYS`, the task is split into one row per combination of the keys that
    differ, labelled ``task [key=value, ...]``, so a cell only pools runs made alike.

    :raises ConfigError: with ``refuse_mixed``, naming the first cell whose runs differ.
    """
    by_task: dict[str, list[Run]] = defaultdict(list)
    for run in runs:
        by_task[run.task].append(run)
    table: dict[str, dict[str, list[Run]]] = defaultdict(lambda: defaultdict(list))
    for task, task_runs in by_task.items():
        cells: dict[str, list[Run]] = defaultdict(list)
        for run in task_runs:
            cells[run.algo].append(run)
        varying = [
            key
            for key in SETTING_KEYS
            if any(len({str(settings_of(r)[key]) for r in cell_runs}) > 1 for cell_runs in cells.values())
        ]
        if varying and refuse_mixed:
            algo, cell_runs = next(
                (a, c) for a, c in cells.items() if len({str(settings_of(r)[varying[0]]) for r in c}) > 1
            )
            values = sorted({str(settings_of(r)[varying[0]]) for r in cell_runs})
            raise ConfigError(f"{task}/{algo}: runs differ in {varying[0]} ({', '.join(values)}); not pooled")
        for run in task_runs:
            settings = settings_of(run)
            row = task if not varying else f"{task} [" + ", ".join(f"{k}={settings[k]}" for k in varying) + "]"
            table[row][run.algo].append(run)
    for by_algo in table.values():
        for seeds in by_algo.values():
            seeds.sort(key=lambda r: r.seed)
    return {t: dict(sorted(a.items(), key=lambda kv: algo_key(kv[0]))) for t, a in sorted(table.items())}


@dataclass(frozen=True)
class Cell:
    """Mean and population std over seeds of one (task, algorithm).

    :param mean: mean over seeds.
    :param std: population std over seeds (0 for one seed).
    :param n: number of seeds.
    :param steps: the distinct budgets (agent steps) of the runs.
    :param unit: what ``n`` counts: ``seeds`` or ``episodes`` (baselines).
    """

    mean: float
    std: float
    n: int
    steps: tuple[int, ...] = ()
    unit: str = "seeds"

    def text(self, digits: int = 3) -> str:
        """``mean ± std (n=k)`` (``k ep.`` for episodes), with the budgets when they differ."""
        count = f"n={self.n}" if self.unit == "seeds" else f"{self.n} ep."
        label = f"{self.mean:.{digits}f} ± {self.std:.{digits}f} ({count})"
        if len(self.steps) > 1:
            label += f" [budgets differ: {min(self.steps)}-{max(self.steps)}]"
        return label


def cell(values: Sequence[float], steps: Iterable[int] = (), unit: str = "seeds") -> Cell:
    """Summarise per-seed (or per-episode) values."""
    arr = np.asarray(values, dtype=np.float64)
    return Cell(float(arr.mean()), float(arr.std()), len(arr), tuple(sorted(set(steps))), unit)


def ranks(cells: dict[str, Cell]) -> dict[str, int]:
    """Rank 1, 2, 3 of the algorithms of one task by mean (ties share the better rank)."""
    order = sorted(cells.values(), key=lambda c: -c.mean)
    means = [c.mean for c in order]
    return {algo: 1 + means.index(c.mean) for algo, c in cells.items() if 1 + means.index(c.mean) <= 3}


def mer_cells(grouped: dict[str, dict[str, list[Run]]]) -> dict[str, dict[str, Cell]]:
    """MER per task and algorithm."""
    return {
        task: {algo: cell([r.mer for r in seeds], [r.steps for r in seeds]) for algo, seeds in by_algo.items()}
        for task, by_algo in grouped.items()
    }


def matched_budget(by_algo: dict[str, list[Run]]) -> int | None:
    """The largest step count every run of a task has an evaluation at (``None``: some run has none)."""
    lasts = [int(r.eval_steps[-1]) if len(r.eval_steps) else None for seeds in by_algo.values() for r in seeds]
    return None if any(v is None for v in lasts) else min(v for v in lasts if v is not None)


def final_scores(grouped: dict[str, dict[str, list[Run]]]) -> dict[str, tuple[int | None, dict[str, list[float]]]]:
    """Per task: the matched budget and, per algorithm, each seed's evaluation return at it."""
    out: dict[str, tuple[int | None, dict[str, list[float]]]] = {}
    for task, by_algo in grouped.items():
        budget = matched_budget(by_algo)
        scores: dict[str, list[float]] = {}
        if budget is not None:
            for algo, seeds in by_algo.items():
                values = [r.final_eval(budget) for r in seeds]
                scores[algo] = [v for v in values if v is not None]
        out[task] = (budget, scores)
    return out


@dataclass(frozen=True)
class Aggregate:
    """An across-task IQM with its confidence interval.

    :param algo: algorithm.
    :param iqm: interquartile mean of the (runs x tasks) score matrix.
    :param low: lower end of the 95% stratified-bootstrap interval.
    :param high: upper end.
    :param tasks: the tasks it covers.
    :param runs_per_task: the runs per task used (the smallest seed count over its tasks).
    """

    algo: str
    iqm: float
    low: float
    high: float
    tasks: tuple[str, ...]
    runs_per_task: int


def iqm_with_ci(scores: np.ndarray, reps: int = BOOTSTRAP_REPS, seed: int = 0) -> tuple[float, float, float]:
    """IQM of a (runs x tasks) matrix and its 95% stratified-bootstrap (percentile) interval.

    Runs are resampled with replacement within each task (rliable's ``StratifiedBootstrap``).
    """
    from rliable import library as rly
    from rliable import metrics

    def iqm(x: np.ndarray) -> np.ndarray:
        return np.array([metrics.aggregate_iqm(x)])

    with warnings.catch_warnings():
        # rliable passes arch a RandomState, which arch deprecates; the draws are the same.
        warnings.filterwarnings("ignore", category=FutureWarning, module="arch")
        point, interval = rly.get_interval_estimates(
            {"x": scores}, iqm, reps=reps, random_state=np.random.RandomState(seed)
        )
    return float(point["x"][0]), float(interval["x"][0, 0]), float(interval["x"][1, 0])


def aggregates(
    finals: dict[str, tuple[int | None, dict[str, list[float]]]],
    tasks: Sequence[str] | None = None,
    reps: int = BOOTSTRAP_REPS,
) -> list[Aggregate]:
    """Across-task IQM per algorithm, over ``tasks`` (default: every task the algorithm has).

    The score matrix needs the same number of runs on every task, so an algorithm with more
    seeds on one task uses its first ``k`` seeds everywhere, ``k`` being its smallest count.
    """
    per_algo: dict[str, dict[str, list[float]]] = defaultdict(dict)
    for task, (_, scores) in finals.items():
        if tasks is not None and task not in tasks:
            continue
        for algo, values in scores.items():
            if values:
                per_algo[algo][task] = values
    result = []
    for algo in sorted(per_algo, key=algo_key):
        by_task = per_algo[algo]
        if tasks is not None and set(by_task) != set(tasks):
            continue  # not comparable: it lacks some of the requested tasks
        names = tuple(sorted(by_task))
        k = min(len(v) for v in by_task.values())
        matrix = np.array([by_task[t][:k] for t in names], dtype=np.float64).T
        point, low, high = iqm_with_ci(matrix, reps)
        result.append(Aggregate(algo, point, low, high, names, k))
    return result


def load_paper(path: Path | None = None) -> dict[str, dict[str, Cell]]:
    """The paper's Table II (pixels, 5 seeds, unmatched budgets), by task and algorithm."""
    if path is None:
        text = resources.files("harness").joinpath("data/rmbench_paper_mer.csv").read_text()
    else:
        text = path.read_text()
    table: dict[str, dict[str, Cell]] = defaultdict(dict)
    for row in csv.DictReader(text.splitlines()):
        table[row["task"]][row["algo"]] = Cell(float(row["mer_mean"]), float(row["mer_std"]), 5)
    return dict(table)


def paper_task(task: str) -> str:
    """The paper task a task (or table row) of ours corresponds to (features variants share their base task)."""
    return row_task(task).removesuffix("_features")


def baseline_cells(
    grouped: dict[str, dict[str, list[Run]]], n_episodes: int, seed: int
) -> tuple[dict[str, dict[str, Cell]], list[str]]:
    """Random and zero-action returns per task, played with the env settings of its runs."""
    from harness.baselines import run_baseline
    from harness.evaluate import wrapper_kwargs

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
        for policy in BASELINE_ROWS:
            stats = run_baseline(policy, row_task(task), n_episodes, seed, dict(chosen))
            out[task][policy] = cell(stats.returns, unit="episodes")
    return out, notes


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
    header = "| task | " + " | ".join(algos) + " | " + " | ".join(BASELINE_ROWS) + " |"
    rule = "|---" * (1 + len(algos) + len(BASELINE_ROWS)) + "|"
    lines = ["MER (mean training-episode return; mean ± population std over seeds, n = seeds).", "", header, rule]
    for task, cells in mer.items():
        rank = ranks(cells)
        row = [_fmt_ranked(cells.get(a), rank.get(a)) for a in algos]
        base = [baselines.get(task, {}).get(b) for b in BASELINE_ROWS]
        lines.append(f"| {task} | " + " | ".join(row) + " | " + " | ".join(b.text() if b else "—" for b in base) + " |")
    shown = sorted({paper_task(t) for t in mer if paper_task(t) in paper})
    if shown:
        lines += [
            "",
            "The paper's Table II for the same tasks (84x84 pixels, 5 seeds, 400k env steps; DrQ-v2 62.5k):",
            "",
            "| task | " + " | ".join(ALGO_ORDER) + " |",
            "|---" * (1 + len(ALGO_ORDER)) + "|",
        ]
        for task in shown:
            rank = ranks(paper[task])
            row = [_fmt_ranked(paper[task].get(a), rank.get(a)) for a in ALGO_ORDER]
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


def mean_interval(values: Sequence[float], level: float = 0.95) -> tuple[float, float]:
    """Student-t interval of the mean of ``values`` (``(mean, mean)`` for one value)."""
    from scipy import stats

    arr = np.asarray(values, dtype=np.float64)
    if len(arr) < 2:
        return float(arr.mean()), float(arr.mean())
    half = float(stats.t.ppf(0.5 + level / 2, len(arr) - 1) * arr.std(ddof=1) / np.sqrt(len(arr)))
    return float(arr.mean()) - half, float(arr.mean()) + half


def beats(values: Sequence[float], baseline: Cell | None) -> str:
    """``yes`` when the 95% interval of the seed mean lies above the baseline's 95% interval.

    Non-overlapping intervals: stricter than lying above the baseline's mean. ``n/a`` for one
    seed (no interval) or when the baseline was not played.
    """
    if baseline is None or len(values) < 2:
        return "n/a"
    low, _ = mean_interval(values)
    base_high = baseline.mean + 1.96 * baseline.std / np.sqrt(max(baseline.n, 1))
    return "yes" if low > base_high else "no"


def final_markdown(
    finals: dict[str, tuple[int | None, dict[str, list[float]]]],
    aggs: list[Aggregate],
    baselines: dict[str, dict[str, Cell]] | None = None,
) -> str:
    """Final evaluation returns at matched budgets (with "beats random/zero"), and the across-task IQM table."""
    baselines = baselines or {}
    lines = [
        "Final performance: mean evaluation return at the matched budget of each task (the last evaluation",
        "every run of the task reached); mean ± population std over seeds, and the 95% t-interval of the",
        "seed mean. *beats random / zero*: that interval lies above the baseline's 95% interval",
        "(mean ± 1.96 standard errors over its episodes); n/a with one seed.",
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
    lines += [
        "",
        "Across tasks: interquartile mean of the final returns (raw returns, not normalised) with 95%",
        f"stratified-bootstrap confidence intervals (rliable, {BOOTSTRAP_REPS} replications). Compare",
        "rows only over the same tasks.",
        "",
        "| algo | IQM | 95% CI | tasks | runs per task |",
        "|---|---|---|---|---|",
    ]
    for a in aggs:
        lines.append(
            f"| {a.algo} | {a.iqm:.3f} | [{a.low:.3f}, {a.high:.3f}] | {', '.join(a.tasks)} | {a.runs_per_task} |"
        )
    return "\n".join(lines) + "\n"


def moving_average(values: np.ndarray, window: int = MOVING_AVERAGE) -> np.ndarray:
    """Trailing mean over the last ``window`` values; the first ones average what exists (no zero padding)."""
    if len(values) == 0:
        return values.astype(np.float64)
    csum = np.cumsum(np.insert(values.astype(np.float64), 0, 0.0))
    idx = np.arange(1, len(values) + 1)
    start = np.maximum(idx - window, 0)
    return (csum[idx] - csum[start]) / (idx - start)


def seed_band(runs: Sequence[Run], points: int = 200) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Mean and std over seeds of the smoothed curves on a common grid of control steps.

    The x axis is simulated time (control steps), the same for every algorithm whatever its
    action repeat. Each seed contributes only between its first and last episode, so runs of
    different lengths do not drag the mean; the fourth array counts the seeds at each point.
    """
    end = max(int(r.control_end[-1]) for r in runs)
    grid = np.linspace(0, end, points)
    curves = np.full((len(runs), points), np.nan)
    for i, r in enumerate(runs):
        smooth = moving_average(r.returns)
        inside = (grid >= r.control_end[0]) & (grid <= r.control_end[-1])
        curves[i, inside] = np.interp(grid[inside], r.control_end, smooth)
    return (grid, *_nan_mean_std(curves))


def _nan_mean_std(curves: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    count = np.sum(~np.isnan(curves), axis=0)
    with np.errstate(invalid="ignore"):
        mean = np.where(count > 0, np.nanmean(np.where(count > 0, curves, 0.0), axis=0), np.nan)
        std = np.where(count > 0, np.nanstd(np.where(count > 0, curves, 0.0), axis=0), np.nan)
    return mean, std, count


#: The paper's "episode": a block of 2000 control steps (8 real 250-step episodes).
PAPER_BLOCK = 2000
#: Fig. 2's panels, in the paper's order, with its titles.
PAPER_PANELS = (
    ("place_brick", "(a) place brick"),
    ("lift_brick", "(b) lift brick"),
    ("reach_duplo", "(c) reach duplo"),
    ("place_cradle", "(d) place cradle"),
    ("lift_large_box", "(e) lift large box"),
    ("reach_site", "(f) reach site"),
    ("stack_2_bricks", "(g) stack 2 bricks"),
    ("stack_2_bricks_moveable_base", "(h) stack 2 bricks movable base"),
    ("reassemble_5_bricks_random_order", "(i) reassemble 5 bricks random order"),
)


def block_returns(run: Run, block: int = PAPER_BLOCK) -> tuple[np.ndarray, np.ndarray]:
    """The paper's episode reward: per 2000-control-step block, the mean return of the episodes ending in it.

    :return: block numbers (1-based, only blocks where an episode ended) and their mean returns.
    """
    index = (run.control_end - 1) // block + 1
    blocks = np.unique(index)
    return blocks, np.array([run.returns[index == b].mean() for b in blocks])


def paper_band(runs: Sequence[Run]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Fig. 2's curve: block rewards smoothed over ten blocks, mean and one std over seeds."""
    end = max(int(block_returns(r)[0][-1]) for r in runs)
    grid = np.arange(1, end + 1)
    curves = np.full((len(runs), end), np.nan)
    for i, r in enumerate(runs):
        blocks, values = block_returns(r)
        curves[i, blocks - 1] = moving_average(values)
    return (grid, *_nan_mean_std(curves))


def panel_order(rows: Sequence[str], style: str) -> list[tuple[str, str]]:
    """(row, title) in drawing order: the paper's panel order and titles for ``paper``, else sorted rows."""
    if style != "paper":
        return [(row, row) for row in rows]
    titles = dict(PAPER_PANELS)
    rank = {task: i for i, (task, _) in enumerate(PAPER_PANELS)}

    def key(row: str) -> tuple[int, str]:
        return (rank.get(paper_task(row), len(rank)), row)

    out = []
    for row in sorted(rows, key=key):
        title = titles.get(paper_task(row))
        if title is None:
            out.append((row, row))
            continue
        if row_task(row).endswith("_features"):
            title += " (state features)"
        out.append((row, title + row[len(row_task(row)) :]))
    return out


def _panels(n: int) -> tuple[Any, list[Any]]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 3.8 * rows), squeeze=False)
    flat = list(axes.ravel())
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def _colors() -> dict[str, Any]:
    import matplotlib

    cmap = matplotlib.colormaps["tab10"]
    return {algo: cmap(i) for i, algo in enumerate(ALGO_ORDER)}


CURVE_STYLES = ("default", "paper")


def plot_curves(
    grouped: dict[str, dict[str, list[Run]]],
    baselines: dict[str, dict[str, Cell]],
    path: Path,
    style: str = "default",
) -> Path:
    """The learning-curves figure, one panel per table row, x in simulated time.

    ``default``: every episode at its control step, a 10-episode trailing mean, one std over
    seeds. ``paper``: Fig. 2 of the paper: x = 2000-control-step blocks, the block's mean
    episode return smoothed over ten blocks, one std over seeds, the paper's panel order.
    """
    import matplotlib.pyplot as plt

    fig, axes = _panels(len(grouped))
    colors = _colors()
    for ax, (row, title) in zip(axes, panel_order(list(grouped), style), strict=True):
        for algo, seeds in grouped[row].items():
            grid, mean, std, _ = paper_band(seeds) if style == "paper" else seed_band(seeds)
            color = colors.get(algo)
            ax.plot(grid, mean, color=color, label=f"{algo} (n={len(seeds)})")
            ax.fill_between(grid, mean - std, mean + std, color=color, alpha=0.2, linewidth=0)
        for policy, line in zip(BASELINE_ROWS, ("--", ":"), strict=True):
            if policy in baselines.get(row, {}):
                ax.axhline(baselines[row][policy].mean, color="gray", linestyle=line, label=policy)
        ax.set_title(title)
        if style == "paper":
            ax.set_xlabel(f"training episode ({PAPER_BLOCK} control steps)")
            ax.set_ylabel("episode reward (10-episode average)")
        else:
            ax.set_xlabel("control steps (0.04 s of simulated time each)")
            ax.set_ylabel(f"episode return ({MOVING_AVERAGE}-episode moving average)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


#: Fig. 3's encoding: colour by family, hatching for stochastic policies.
POLICY_OPTIMIZATION = ("vpg", "trpo", "ppo")
STOCHASTIC = ("vpg", "trpo", "ppo", "sac")


def algo_means(mer: dict[str, dict[str, Cell]]) -> dict[str, tuple[float, float, int, int]]:
    """Per algorithm: MER averaged over the rows it has, the std of its row means, rows, runs."""
    per_algo: dict[str, list[Cell]] = defaultdict(list)
    for cells in mer.values():
        for algo, c in cells.items():
            per_algo[algo].append(c)
    out = {}
    for algo in sorted(per_algo, key=algo_key):
        means = np.array([c.mean for c in per_algo[algo]])
        out[algo] = (float(means.mean()), float(means.std()), len(means), sum(c.n for c in per_algo[algo]))
    return out


def plot_algo_bars(mer: dict[str, dict[str, Cell]], baselines: dict[str, dict[str, Cell]], path: Path) -> Path:
    """Write :func:`algo_bars_figure` to ``path``."""
    import matplotlib.pyplot as plt

    fig = algo_bars_figure(mer, baselines)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def algo_bars_figure(mer: dict[str, dict[str, Cell]], baselines: dict[str, dict[str, Cell]]) -> Any:
    """The paper's Fig. 3: each algorithm's MER averaged over the tasks present, one bar each.

    Green: policy optimization (VPG, TRPO, PPO); blue: actor-critic (DDPG, TD3, SAC, DrQ-v2);
    hatched: stochastic policy. Error bars: std of the per-task means; each label states the
    tasks and runs behind the bar. Random and zero-action lines average the baselines over all
    rows; when algorithms cover different tasks the figure says so.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    stats = algo_means(mer)
    algos = list(stats)
    fig, ax = plt.subplots(figsize=(1.3 * len(algos) + 2.5, 4.2))
    for i, algo in enumerate(algos):
        mean, std, n_tasks, n_runs = stats[algo]
        ax.bar(
            i,
            mean,
            yerr=std,
            capsize=4,
            color="tab:green" if algo in POLICY_OPTIMIZATION else "tab:blue",
            hatch="///" if algo in STOCHASTIC else None,
            edgecolor="black",
        )
        ax.text(i, 0, f"{n_tasks} tasks\n{n_runs} runs", ha="center", va="bottom", fontsize=7, color="white")
    ax.set_xticks(range(len(algos)), [a.upper() if a != "drqv2" else "DrQ-v2" for a in algos])
    for policy, line in zip(BASELINE_ROWS, ("--", ":"), strict=True):
        values = [b[policy].mean for b in baselines.values() if policy in b]
        if values:
            ax.axhline(float(np.mean(values)), color="gray", linestyle=line, label=f"{policy} (mean over tasks)")
    tasks = {algo: {row for row, cells in mer.items() if algo in cells} for algo in algos}
    title = "MER averaged over tasks (error bar: std over tasks of the seed means)"
    if len({frozenset(t) for t in tasks.values()}) > 1:
        counts = ", ".join(f"{a}: {len(t)}" for a, t in tasks.items())
        title += f"\ntasks differ between algorithms ({counts} of {len(mer)})"
    ax.set_title(title, fontsize=9)
    ax.set_ylabel("MER")
    if any(baselines.values()):
        ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def plot_bars(mer: dict[str, dict[str, Cell]], baselines: dict[str, dict[str, Cell]], path: Path) -> Path:
    """MER per algorithm with one-std error bars, one panel per task, baselines as lines."""
    import matplotlib.pyplot as plt

    fig, axes = _panels(len(mer))
    colors = _colors()
    for ax, (task, cells) in zip(axes, mer.items(), strict=True):
        algos = list(cells)
        ax.bar(
            range(len(algos)),
            [cells[a].mean for a in algos],
            yerr=[cells[a].std for a in algos],
            color=[colors.get(a, "C9") for a in algos],
            capsize=3,
        )
        ax.set_xticks(range(len(algos)), [f"{a}\nn={cells[a].n}" for a in algos], fontsize=8)
        for policy, style in zip(BASELINE_ROWS, ("--", ":"), strict=True):
            if policy in baselines.get(task, {}):
                ax.axhline(baselines[task][policy].mean, color="gray", linestyle=style, label=policy)
        ax.set_title(task)
        ax.set_ylabel("MER")
        if baselines.get(task):
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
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


def build_report(
    log_folder: Path,
    out: Path,
    *,
    baseline_episodes: int = 30,
    baseline_seed: int = 2_000_000,
    iqm_tasks: Sequence[str] | None = None,
    paper_csv: Path | None = None,
    command: str = "",
    refuse_mixed: bool = False,
    curve_style: str = "default",
) -> Path:
    """Write every file of the report for the runs under ``log_folder`` into ``out``; return ``report.md``."""
    runs, skipped = load_runs(log_folder)
    if not runs:
        raise ConfigError(f"no finished runs under {str(log_folder)!r}" + (f" (skipped: {skipped})" if skipped else ""))
    out.mkdir(parents=True, exist_ok=True)
    grouped = group(runs, refuse_mixed)
    mer = mer_cells(grouped)
    paper = load_paper(paper_csv)
    baselines, notes = baseline_cells(grouped, baseline_episodes, baseline_seed)
    finals = final_scores(grouped)
    aggs = aggregates(finals, iqm_tasks)
    mer_md = mer_markdown(mer, baselines, paper)
    final_md = final_markdown(finals, aggs, baselines)
    (out / "mer.md").write_text(mer_md)
    _write_csv(out / "mer.csv", mer_rows(mer, baselines, paper))
    (out / "final.md").write_text(final_md)
    final_rows = [
        {"task": t, "matched_budget": b, "algo": a, "seed": r.seed, "final_return": r.final_eval(b)}
        for t, (b, _) in finals.items()
        if b is not None
        for a, seeds in grouped[t].items()
        for r in seeds
    ]
    _write_csv(out / "final.csv", final_rows)
    _write_csv(
        out / "iqm.csv",
        [{"algo": a.algo, "iqm": a.iqm, "ci_low": a.low, "ci_high": a.high, "tasks": " ".join(a.tasks),
          "runs_per_task": a.runs_per_task} for a in aggs],
    )  # fmt: skip
    plot_curves(grouped, baselines, out / "curves.png", curve_style)
    plot_bars(mer, baselines, out / "bars.png")
    plot_algo_bars(mer, baselines, out / "algo_bars.png")
    missing = [
        f"{task}: no runs of {', '.join(a for a in ALGO_ORDER if a not in by_algo)}"
        for task, by_algo in grouped.items()
        if any(a not in by_algo for a in ALGO_ORDER)
    ]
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
        "![learning curves](curves.png)",
        "",
        "![MER per task and algorithm](bars.png)",
        "",
        "![MER per algorithm, averaged over tasks (the paper's Fig. 3)](algo_bars.png)",
        "",
        "## Partial data",
        "",
        *(f"- {line}" for line in [*missing, *notes, *(f"skipped {s}" for s in skipped)]),
        "" if (missing or notes or skipped) else "- none: every algorithm ran on every task",
        "",
    ]
    path = out / "report.md"
    path.write_text("\n".join(parts))
    return path


def build_parser() -> argparse.ArgumentParser:
    """The CLI flags."""
    p = argparse.ArgumentParser(prog="python -m harness.report", description=__doc__.splitlines()[0])
    p.add_argument("-f", "--log-folder", required=True, help="root of the run folders")
    p.add_argument("-o", "--output", required=True, help="folder to write the report into")
    p.add_argument("--baseline-episodes", type=int, default=30, help="episodes per baseline and task (0: none)")
    p.add_argument("--baseline-seed", type=int, default=2_000_000, help="seed of the first baseline episode")
    p.add_argument("--iqm-tasks", nargs="+", default=None, help="aggregate over exactly these tasks")
    p.add_argument("--paper-csv", default=None, help="the paper's table (default: the bundled copy)")
    p.add_argument(
        "--curve-style",
        default="default",
        choices=CURVE_STYLES,
        help="curves.png: default (every episode, control steps) or paper (Fig. 2: 2000-step blocks)",
    )
    p.add_argument(
        "--refuse-mixed",
        action="store_true",
        help="fail when the runs of a cell differ in protocol, env settings or budget (default: split the row)",
    )
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point: exit code 2 with one line on bad input."""
    args = build_parser().parse_args(argv)

    def body() -> None:
        folder = Path(args.log_folder)
        if not folder.is_dir():
            raise ConfigError(f"log folder {args.log_folder!r} does not exist")
        command = "python -m harness.report " + " ".join(argv if argv is not None else sys.argv[1:])
        path = build_report(
            folder,
            Path(args.output),
            baseline_episodes=args.baseline_episodes,
            baseline_seed=args.baseline_seed,
            iqm_tasks=args.iqm_tasks,
            paper_csv=Path(args.paper_csv) if args.paper_csv else None,
            command=command,
            refuse_mixed=args.refuse_mixed,
            curve_style=args.curve_style,
        )
        print(f"wrote {path}")

    return run_cli(body)


if __name__ == "__main__":
    sys.exit(main())
