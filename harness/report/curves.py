"""Learning-curve data: moving averages, seed bands on a common grid, the paper's 2000-step blocks."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from harness.report.runs import Run, paper_task, row_task

MOVING_AVERAGE = 10


def moving_average(values: np.ndarray, window: int = MOVING_AVERAGE) -> np.ndarray:
    """Trailing mean over the last ``window`` values; the first ones average what exists (no zero padding)."""
    if len(values) == 0:
        return values.astype(np.float64)
    csum = np.cumsum(np.insert(values.astype(np.float64), 0, 0.0))
    idx = np.arange(1, len(values) + 1)
    start = np.maximum(idx - window, 0)
    return (csum[idx] - csum[start]) / (idx - start)


def common_action_repeat(runs: Sequence[Run]) -> int | None:
    """The action repeat all ``runs`` share, or ``None`` when they differ.

    A figure whose runs share one counts agent steps (what ``-n`` counts) on its x axis;
    otherwise control steps (simulated time), the one unit in which they compare.
    """
    repeats = {r.action_repeat for r in runs}
    return repeats.pop() if len(repeats) == 1 else None


def step_axis_label(action_repeat: int | None) -> str:
    """The x label for :func:`common_action_repeat`'s choice."""
    if action_repeat is None:
        return "control steps (0.04 s of simulated time; the runs' action repeats differ)"
    return f"agent steps (x {action_repeat} = control steps)"


def seed_band(
    runs: Sequence[Run], points: int = 200, agent_steps: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Mean and std over seeds of the smoothed training curves on a common grid of steps.

    The x axis is simulated time (control steps), the same for every algorithm whatever its
    action repeat, or with ``agent_steps`` agent steps (for runs of one action repeat). Each
    seed contributes only between its first and last episode, so runs of different lengths do
    not drag the mean; the fourth array counts the seeds at each point.
    """
    ends = [r.episode_end if agent_steps else r.control_end for r in runs]
    end = max(int(e[-1]) for e in ends)
    grid = np.linspace(0, end, points)
    curves = np.full((len(runs), points), np.nan)
    for i, (r, x) in enumerate(zip(runs, ends, strict=True)):
        smooth = moving_average(r.returns)
        inside = (grid >= x[0]) & (grid <= x[-1])
        curves[i, inside] = np.interp(grid[inside], x, smooth)
    return (grid, *_nan_mean_std(curves))


def eval_band(
    runs: Sequence[Run], budget: int | None, window: int = 1, agent_steps: bool = True
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Evaluation curve over seeds: mean and population std of each seed's last ``window`` evaluations.

    At each evaluation step every seed has, up to ``budget``, each seed contributes the mean of
    its last ``window`` evaluations at or before that step.

    With the report's matched budget and final window, the curve's last point is the seed mean
    that ``final.md`` gives. x: agent steps, or control steps without ``agent_steps`` (the runs
    of one cell share their action repeat).

    :return: x, mean, std, and the number of seeds.
    """
    steps = [set(r.eval_steps.tolist()) for r in runs if len(r.eval_steps)]
    if len(steps) < len(runs) or not runs:
        return np.empty(0), np.empty(0), np.empty(0), 0
    common = sorted(s for s in set.intersection(*steps) if budget is None or s <= budget)
    values = np.full((len(runs), len(common)), np.nan)
    for i, r in enumerate(runs):
        for j, step in enumerate(common):
            value = r.final_eval(step, window)
            values[i, j] = np.nan if value is None else value
    keep = ~np.isnan(values).any(axis=0)
    x = np.array(common, dtype=np.float64)[keep] * (1 if agent_steps else runs[0].action_repeat)
    return x, values[:, keep].mean(axis=0), values[:, keep].std(axis=0), len(runs)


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


CURVE_STYLES = ("default", "paper")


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
