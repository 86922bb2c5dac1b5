"""Statistics over seeds and tasks: cells (mean, std), ranks, matched budgets, IQM and intervals."""

from __future__ import annotations

import warnings
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from harness.report.runs import Run, algo_key, row_task

#: Bootstrap replications of the confidence intervals.
BOOTSTRAP_REPS = 5000


@dataclass(frozen=True)
class Cell:
    """Mean and population std over seeds of one (task, algorithm).

    :param mean: mean over seeds.
    :param std: population std over seeds (0 for one seed).
    :param n: number of seeds.
    :param steps: the distinct budgets (agent steps) of the runs.
    :param unit: what ``n`` counts: ``seeds`` or ``episodes`` (baselines).
    :param low: the smallest value summarised (``None``: not known, e.g. the paper's cells).
    :param high: the largest.
    """

    mean: float
    std: float
    n: int
    steps: tuple[int, ...] = ()
    unit: str = "seeds"
    low: float | None = None
    high: float | None = None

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
    budgets = tuple(sorted(set(steps)))
    return Cell(float(arr.mean()), float(arr.std()), len(arr), budgets, unit, float(arr.min()), float(arr.max()))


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


def final_scores(
    grouped: dict[str, dict[str, list[Run]]], window: int = 1
) -> dict[str, tuple[int | None, dict[str, list[float]]]]:
    """Per task: the matched budget and, per algorithm, each seed's final return there.

    :param window: a seed's final return is the mean of its last ``window`` evaluations at or
        before the budget (1: the last one); a seed with fewer evaluations there is left out.
    """
    out: dict[str, tuple[int | None, dict[str, list[float]]]] = {}
    for task, by_algo in grouped.items():
        budget = matched_budget(by_algo)
        scores: dict[str, list[float]] = {}
        if budget is not None:
            for algo, seeds in by_algo.items():
                values = [r.final_eval(budget, window) for r in seeds]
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

    # rliable's StratifiedBootstrap draws its resamples from numpy's *global* generator
    # (update_indices calls np.random.choice), whatever random_state it is given: seed that
    # generator for the call and put the caller's state back, so a report is the same bytes
    # for the same runs.
    saved = np.random.get_state()
    np.random.seed(seed)
    try:
        with warnings.catch_warnings():
            # rliable passes arch a RandomState, which arch deprecates.
            warnings.filterwarnings("ignore", category=FutureWarning, module="arch")
            point, interval = rly.get_interval_estimates(
                {"x": scores}, iqm, reps=reps, random_state=np.random.RandomState(seed)
            )
    finally:
        np.random.set_state(saved)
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
    chosen = task_rows({row: b for row, (b, _) in finals.items()}, {row: list(sc) for row, (_, sc) in finals.items()})
    for task, (_, scores) in finals.items():
        if tasks is not None and task not in tasks:
            continue
        for algo, values in scores.items():
            if values and chosen.get((algo, row_task(task)), task) == task:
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


def t_interval(mean: float, sample_std: float, n: int, level: float = 0.95) -> tuple[float, float]:
    """Student-t interval of a mean from its sample std (ddof=1) and count (``(mean, mean)`` for n < 2).

    The project's one interval rule: the report's tables, the published agents' ``index.yml``
    and ``tests/harness/agents/test_published.py`` all decide "beats a baseline" with it.
    """
    from scipy import stats

    if n < 2:
        return mean, mean
    half = float(stats.t.ppf(0.5 + level / 2, n - 1) * sample_std / np.sqrt(n))
    return mean - half, mean + half


def mean_interval(values: Sequence[float], level: float = 0.95) -> tuple[float, float]:
    """Student-t interval of the mean of ``values`` (``(mean, mean)`` for one value)."""
    arr = np.asarray(values, dtype=np.float64)
    sample_std = float(arr.std(ddof=1)) if len(arr) > 1 else 0.0
    return t_interval(float(arr.mean()), sample_std, len(arr), level)


def cell_interval(c: Cell, level: float = 0.95) -> tuple[float, float]:
    """:func:`mean_interval` of the values a :class:`Cell` summarises (it keeps the population std)."""
    sample_std = c.std * np.sqrt(c.n / (c.n - 1)) if c.n > 1 else 0.0
    return t_interval(c.mean, float(sample_std), c.n, level)


def beats_interval(values: Sequence[float], baseline_high: float) -> bool:
    """Whether the 95% interval of the mean of ``values`` lies wholly above ``baseline_high``."""
    return len(values) >= 2 and mean_interval(values)[0] > baseline_high


def beats(values: Sequence[float], baseline: Cell | None) -> str:
    """``yes`` when the 95% interval of the seed mean lies above the baseline's 95% interval.

    Non-overlapping intervals: stricter than lying above the baseline's mean. Both are Student-t
    intervals (:func:`t_interval`), the baseline's over its episodes. ``n/a`` for one seed (no
    interval) or when the baseline was not played.
    """
    if baseline is None or len(values) < 2:
        return "n/a"
    return "yes" if beats_interval(values, cell_interval(baseline)[1]) else "no"


def task_rows(budgets: dict[str, int | None], algos_by_row: dict[str, Iterable[str]]) -> dict[tuple[str, str], str]:
    """For each (algorithm, task) with several table rows, the one row that across-task aggregates use.

    A task's rows split its runs by budget or settings (``reach_site [budget=3000]``); counted
    as two tasks they would weigh that task twice. The row with the largest budget is kept
    (ties: the first row); ``algos_by_row`` says which algorithms each row has. Only
    (algorithm, task) pairs with several rows are returned.
    """
    rows_of: dict[tuple[str, str], list[str]] = defaultdict(list)
    for row in budgets:
        for algo in algos_by_row.get(row, ()):
            rows_of[(algo, row_task(row))].append(row)
    return {
        key: max(rows, key=lambda r: budgets[r] or -1)  # max keeps the first of equal budgets
        for key, rows in rows_of.items()
        if len(rows) > 1
    }


def _one_cell_per_task(mer: dict[str, dict[str, Cell]]) -> dict[str, list[Cell]]:
    # Each algorithm's MER cells, one per task: of a task's several rows, task_rows's row.
    budgets = {row: max((max(c.steps) for c in cells.values() if c.steps), default=None) for row, cells in mer.items()}
    chosen = task_rows(budgets, {row: list(cells) for row, cells in mer.items()})
    per_algo: dict[str, list[Cell]] = defaultdict(list)
    for row, cells in mer.items():
        for algo, c in cells.items():
            if chosen.get((algo, row_task(row)), row) == row:
                per_algo[algo].append(c)
    return per_algo


def algo_means(mer: dict[str, dict[str, Cell]]) -> dict[str, tuple[float, float, int, int]]:
    """Per algorithm: MER averaged over the tasks it has, the std of its task means, tasks, runs.

    A task with several rows for the algorithm counts once, by :func:`task_rows`'s row.
    """
    per_algo = _one_cell_per_task(mer)
    out = {}
    for algo in sorted(per_algo, key=algo_key):
        means = np.array([c.mean for c in per_algo[algo]])
        out[algo] = (float(means.mean()), float(means.std()), len(means), sum(c.n for c in per_algo[algo]))
    return out


def algo_spread(mer: dict[str, dict[str, Cell]]) -> dict[str, tuple[float, float, str]]:
    """Per algorithm, the error bar of its across-task mean MER: (low, high, what it is).

    The range of its per-task means over two or more tasks; over one task, the range of that
    task's seeds. A range never leaves the values it spans (a std bar could go below 0).
    """
    per_algo = _one_cell_per_task(mer)
    out = {}
    for algo, kept in per_algo.items():
        if len(kept) > 1:
            means = [c.mean for c in kept]
            out[algo] = (min(means), max(means), "range of the per-task seed means")
        else:
            c = kept[0]
            out[algo] = (c.mean if c.low is None else c.low, c.mean if c.high is None else c.high, "range over seeds")
    return out
