"""The report's figures (matplotlib, Agg backend): evaluation and training curves, MER bars."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from harness.agents.baselines import BASELINES
from harness.algorithms import registry
from harness.report.curves import (
    MOVING_AVERAGE,
    PAPER_BLOCK,
    common_action_repeat,
    eval_band,
    panel_order,
    paper_band,
    seed_band,
    step_axis_label,
)
from harness.report.reference_curves import ReferenceCurve
from harness.report.runs import Run, algo_key, display_name
from harness.report.stats import Cell, algo_means, algo_spread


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


def step_label(value: float, _position: Any = None) -> str:
    """A tick label for a step count: 20k, 1.5M (plain digits run into each other at 100000)."""
    if abs(value) >= 1e6:
        return f"{value / 1e6:g}M"
    if abs(value) >= 1e3:
        return f"{value / 1e3:g}k"
    return f"{value:g}"


def _colors(algos: list[str]) -> dict[str, Any]:
    # One colour per algorithm, fixed by registry order so a figure's colours do not depend on
    # which algorithms it shows: tab10 first, then tab20's light shades.
    import matplotlib

    dark, light = matplotlib.colormaps["tab10"], matplotlib.colormaps["tab20"]
    order = sorted({*registry.names(), *algos}, key=algo_key)
    return {algo: dark(i) if i < 10 else light((2 * (i - 10) + 1) % 20) for i, algo in enumerate(order)}


def plot_curves(
    grouped: dict[str, dict[str, list[Run]]],
    baselines: dict[str, dict[str, Cell]],
    path: Path,
    style: str = "default",
    references: dict[str, ReferenceCurve] | None = None,
) -> Path:
    """The training-curves figure (training episodes, exploration on), one panel per table row.

    ``default``: every episode at its agent step (control steps when a panel's runs differ in
    action repeat), a trailing mean of up to 10 episodes, one std over seeds. ``paper``: Fig. 2
    of the paper: x = 2000-control-step blocks, the block's mean episode return smoothed over
    ten blocks, one std over seeds, the paper's panel order. ``references``: a published curve
    per row (:mod:`harness.report.reference_curves`), drawn in black over the x range of the
    row's runs.
    """
    import matplotlib.pyplot as plt

    fig, axes = _panels(len(grouped))
    colors = _colors([a for seeds_by_algo in grouped.values() for a in seeds_by_algo])
    for ax, (row, title) in zip(axes, panel_order(list(grouped), style), strict=True):
        end = 0.0
        repeat = common_action_repeat([r for seeds in grouped[row].values() for r in seeds])
        for algo, seeds in grouped[row].items():
            if style == "paper":
                grid, mean, std, _ = paper_band(seeds)
            else:
                grid, mean, std, _ = seed_band(seeds, agent_steps=repeat is not None)
            color = colors.get(algo)
            ax.plot(grid, mean, color=color, label=f"{display_name(algo)} (n={len(seeds)})")
            ax.fill_between(grid, mean - std, mean + std, color=color, alpha=0.2, linewidth=0)
            end = max(end, float(grid[-1]))
        if references and row in references:
            per_x = PAPER_BLOCK if style == "paper" else (repeat or 1)
            _draw_reference(ax, references[row], end, per_x)
        _baseline_lines(ax, baselines.get(row, {}))
        _band_legend(ax, "±1 std over seeds")
        ax.set_title(f"{title}: training episodes", fontsize=9)
        if style == "paper":
            ax.set_xlabel(f"training episode ({PAPER_BLOCK} control steps)")
            ax.set_ylabel("episode reward (10-episode average)")
        else:
            from matplotlib.ticker import FuncFormatter

            ax.xaxis.set_major_formatter(FuncFormatter(step_label))
            ax.set_xlabel(step_axis_label(repeat))
            ax.set_ylabel(f"training episode return (trailing mean of up to {MOVING_AVERAGE})", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_eval_curves(
    grouped: dict[str, dict[str, list[Run]]],
    finals: dict[str, tuple[int | None, dict[str, list[float]]]],
    baselines: dict[str, dict[str, Cell]],
    path: Path,
    window: int = 1,
    references: dict[str, ReferenceCurve] | None = None,
) -> Path:
    """The headline figure: evaluation curves (deterministic episodes, ``evaluations.npz``), one panel per row.

    Each algorithm's curve is the mean over seeds, at each evaluation, of each seed's mean of its
    last ``window`` evaluations (the report's ``--final-window``), up to the row's matched
    budget, so its last point is the seed mean ``final.md`` gives; shaded: one std over seeds.
    ``references``: a published evaluation curve, drawn in black.
    """
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter

    fig, axes = _panels(len(grouped))
    colors = _colors([a for seeds_by_algo in grouped.values() for a in seeds_by_algo])
    for ax, row in zip(axes, grouped, strict=True):
        budget = finals.get(row, (None, {}))[0]
        repeat = common_action_repeat([r for seeds in grouped[row].values() for r in seeds])
        end = 0.0
        for algo, seeds in grouped[row].items():
            x, mean, std, n = eval_band(seeds, budget, window, agent_steps=repeat is not None)
            if not len(x):
                continue
            color = colors.get(algo)
            ax.plot(x, mean, color=color, marker=".", label=f"{display_name(algo)} (n={n})")
            ax.fill_between(x, mean - std, mean + std, color=color, alpha=0.2, linewidth=0)
            end = max(end, float(x[-1]))
        if references and row in references and end > 0:
            _draw_reference(ax, references[row], end, repeat or 1)
        _baseline_lines(ax, baselines.get(row, {}))
        _band_legend(ax, "±1 std over seeds")
        ax.set_title(f"{row}: evaluation (deterministic policy)", fontsize=9)
        ax.xaxis.set_major_formatter(FuncFormatter(step_label))
        ax.set_xlabel(step_axis_label(repeat))
        what = "evaluation return" if window == 1 else f"evaluation return (mean of the last {window} evaluations)"
        ax.set_ylabel(what, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _baseline_lines(ax: Any, cells: dict[str, Cell]) -> None:
    for policy, line in zip(BASELINES, ("--", ":"), strict=True):
        if policy in cells:
            ax.axhline(cells[policy].mean, color="gray", linestyle=line, label=f"{policy} policy (mean)")


def _band_legend(ax: Any, band: str) -> None:
    # Every mark named: the lines' own entries, then one grey patch for what the shading means.
    from matplotlib.patches import Patch

    handles, _ = ax.get_legend_handles_labels()
    handles.append(Patch(facecolor="gray", alpha=0.3, label=f"shaded: {band}"))
    ax.legend(handles=handles, fontsize=7)


def _draw_reference(ax: Any, curve: ReferenceCurve, end: float, per_x: int) -> None:
    # Frames are control steps; an agent-step axis divides by the action repeat, the paper
    # style counts 2000-control-step blocks. Up to the first reference point past the runs'
    # end, so the band spans what the runs span.
    frames, mean, std, _ = curve.band()
    x = frames / per_x
    keep = x <= end
    keep[: int(np.searchsorted(x, end)) + 1] = True
    ax.plot(x[keep], mean[keep], color="black", linestyle="-.", linewidth=1.2, label=curve.label)
    ax.fill_between(x[keep], (mean - std)[keep], (mean + std)[keep], color="black", alpha=0.1, linewidth=0)


def _family_label(algo: str) -> str:
    # Fig. 3's two families, named under each bar (the colour is the algorithm's, as in every
    # figure); "not installed" for runs of a plug-in this machine lacks.
    spec = registry.known(algo)
    if spec is None:
        return "not installed"
    return "policy opt." if spec.family == registry.POLICY_OPTIMIZATION else "actor-critic"


def _hatch(algo: str) -> str | None:
    # Hatched: a stochastic policy (the registry's entry), as in the paper's Fig. 3.
    spec = registry.known(algo)
    return "///" if spec is not None and spec.stochastic else None


def plot_algo_bars(mer: dict[str, dict[str, Cell]], baselines: dict[str, dict[str, Cell]], path: Path) -> Path:
    """Write :func:`algo_bars_figure` to ``path``."""
    import matplotlib.pyplot as plt

    fig = algo_bars_figure(mer, baselines)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def algo_bars_figure(mer: dict[str, dict[str, Cell]], baselines: dict[str, dict[str, Cell]]) -> Any:
    """The paper's Fig. 3: each algorithm's MER averaged over the tasks present, one bar each.

    Each bar in the algorithm's colour (the same in every figure of the report), its family
    (policy optimization or actor-critic) and the tasks and runs behind it under it, hatched
    for a stochastic policy. Error bar: the range of its per-task means (over one task, of that
    task's seeds), which never leaves the values it spans. A task with several rows counts once.
    Random and zero-action lines average the baselines over the tasks; when algorithms cover
    different tasks the title says so.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    stats = algo_means(mer)
    spread = algo_spread(mer)
    algos = list(stats)
    colors = _colors(algos)
    fig, ax = plt.subplots(figsize=(max(6.5, 1.4 * len(algos) + 3.0), 4.6))
    labels = []
    for i, algo in enumerate(algos):
        mean, _, n_tasks, n_runs = stats[algo]
        low, high, _ = spread[algo]
        err = [[max(mean - low, 0.0)], [max(high - mean, 0.0)]]
        ax.bar(i, mean, 0.6, yerr=err, capsize=4, color=colors.get(algo), hatch=_hatch(algo), edgecolor="black")
        tasks = f"{n_tasks} task{'s' if n_tasks != 1 else ''}, {n_runs} run{'s' if n_runs != 1 else ''}"
        labels.append(f"{display_name(algo)}\n{_family_label(algo)}\n{tasks}")
    ax.set_xticks(range(len(algos)), labels, fontsize=8)
    centre, half = (len(algos) - 1) / 2, max(len(algos), 3) / 2
    ax.set_xlim(centre - half, centre + half)  # one or two bars keep a bar's width, centred
    for policy, line in zip(BASELINES, ("--", ":"), strict=True):
        values = [b[policy].mean for b in baselines.values() if policy in b]
        if values:
            ax.axhline(float(np.mean(values)), color="gray", linestyle=line, label=f"{policy} policy (mean over tasks)")
    kinds = sorted({what for _, _, what in spread.values()})
    title = f"MER averaged over tasks\n(error bar: {' or '.join(kinds)})"
    tasks_of = {algo: {row for row, cells in mer.items() if algo in cells} for algo in algos}
    if len({frozenset(t) for t in tasks_of.values()}) > 1:
        counts = ", ".join(f"{display_name(a)}: {len(t)}" for a, t in tasks_of.items())
        title += f"\ntasks differ between algorithms ({counts} of {len(mer)} rows)"
    ax.set_title(title, fontsize=9)
    ax.set_ylabel("MER")
    handles = [Patch(facecolor="white", edgecolor="black", hatch="///", label="stochastic policy")]
    ax.legend(handles=[*handles, *ax.get_legend_handles_labels()[0]], fontsize=7, loc="best", framealpha=0.9)
    fig.tight_layout()
    return fig


def _or(value: float | None, default: float) -> float:
    return default if value is None else value


def plot_bars(mer: dict[str, dict[str, Cell]], baselines: dict[str, dict[str, Cell]], path: Path) -> Path:
    """MER per algorithm with one-std error bars, one panel per task, baselines as lines."""
    import matplotlib.pyplot as plt

    fig, axes = _panels(len(mer))
    colors = _colors([a for cells in mer.values() for a in cells])
    for ax, (task, cells) in zip(axes, mer.items(), strict=True):
        algos = list(cells)
        means = [cells[a].mean for a in algos]
        # The range over seeds (min to max), which never leaves the values, unlike a std bar.
        lows = [m - _or(cells[a].low, m) for a, m in zip(algos, means, strict=True)]
        highs = [_or(cells[a].high, m) - m for a, m in zip(algos, means, strict=True)]
        ax.bar(
            range(len(algos)),
            means,
            yerr=[lows, highs],
            color=[colors.get(a, "C9") for a in algos],
            capsize=3,
        )
        ax.set_xticks(range(len(algos)), [f"{display_name(a)}\nn={cells[a].n}" for a in algos], fontsize=8)
        for policy, style in zip(BASELINES, ("--", ":"), strict=True):
            if policy in baselines.get(task, {}):
                ax.axhline(baselines[task][policy].mean, color="gray", linestyle=style, label=f"{policy} policy (mean)")
        ax.set_title(task)
        ax.set_ylabel("MER (error bar: range over seeds)", fontsize=8)
        if baselines.get(task):
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
