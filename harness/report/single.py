"""One run's curves in seconds: ``python -m harness.report --run FOLDER -o OUT``.

For a run folder of any status (a run still training included: the files it has written so far)
it writes ``run.png`` (left: the evaluation curve from ``evaluations.npz``, deterministic
episodes, mean and range over each evaluation's episodes, as rl-zoo's ``plot_from_file`` and the
paper's evaluation; right: every training episode's return and a trailing mean) and
``run.md`` (status, steps, each evaluation, and where a published reference curve applies, this
seed against the reference's seeds at the same frame). The x axes count agent steps (what ``-n``
counts); frames (agent steps x action repeat) are given beside. Baselines are played only when
asked (``--baseline-episodes N``), through the cache (:func:`harness.agents.baselines.cached_baseline`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.agents.baselines import BASELINES, ESTIMATE_SEED
from harness.cli.errors import ConfigError
from harness.report.curves import MOVING_AVERAGE, moving_average
from harness.report.reference_check import reference_points
from harness.report.reference_curves import CURVES, ReferenceCurve
from harness.report.runs import Run, read_run


def _reference_for(run: Run) -> ReferenceCurve | None:
    # The curve of this run's algorithm and task, when the run used its settings.
    for curve in CURVES:
        if curve.algo == run.algo and curve.task == run.task and not curve.differences(run):
            return curve
    return None


def _baselines(run: Run, episodes: int, seed: int) -> dict[str, float]:
    from harness.agents.baselines import cached_baseline
    from harness.agents.loading import wrapper_kwargs

    if episodes <= 0:
        return {}
    kwargs = wrapper_kwargs(run.record.get("env") or {})
    return {p: cached_baseline(p, run.task, episodes, seed, kwargs).mean for p in BASELINES}


def return_text(value: float) -> str:
    """A return as the reference table prints it: one decimal, three under 1.

    One decimal would print 0.026 against a lowest reference seed of 0.031 as "0.0 ... 0.0 to
    61.8 ... below the range": the row must show the comparison it states.
    """
    return f"{value:.3f}" if abs(value) < 1 else f"{value:.1f}"


def _reference_lines(run: Run, curve: ReferenceCurve) -> list[str]:
    points = reference_points(curve)
    lines = [
        "",
        f"Against {curve.label.split(' (')[0]} ({curve.source}), at the same frames:",
        "",
        "| agent steps | frames | this seed | reference mean | reference range | this seed is |",
        "|---|---|---|---|---|---|",
    ]
    for step, value in zip(run.eval_steps, run.eval_returns, strict=True):
        frame = int(step) * run.action_repeat
        if frame not in points:
            continue
        ref = np.array(list(points[frame].values()))
        where = "below the range" if value < ref.min() else "above the range" if value > ref.max() else "inside"
        lines.append(
            f"| {int(step)} | {frame} | {return_text(value)} | {return_text(ref.mean())} | "
            f"{return_text(ref.min())} to {return_text(ref.max())} | {where} |"
        )
    return lines


def report_run(folder: Path, out: Path, baseline_episodes: int = 0, baseline_seed: int = ESTIMATE_SEED) -> Path:
    """Write ``run.png`` and ``run.md`` for the run in ``folder`` into ``out``; return ``run.md``'s path.

    :raises ConfigError: when ``folder`` is not a run folder or has no finished training episode.
    """
    run = read_run(folder)
    if isinstance(run, str):
        raise ConfigError(f"--run {str(folder)!r}: {run.split(': ', 1)[-1]}")
    curve = _reference_for(run)
    baselines = _baselines(run, baseline_episodes, baseline_seed)
    out.mkdir(parents=True, exist_ok=True)
    _plot(run, curve, baselines, out / "run.png")
    status = run.record.get("status", "?")
    lines = [
        f"# {run.algo} on {run.task}, seed {run.seed}",
        "",
        f"- folder: {folder.name}; status: {status}; agent steps trained: {run.steps} "
        f"({run.steps * run.action_repeat} frames at action repeat {run.action_repeat})",
        f"- training episodes: {len(run.returns)}; their mean return {np.mean(run.returns):.2f}",
        *(f"- {p} baseline: {v:.2f} ({baseline_episodes} episodes)" for p, v in baselines.items()),
        "",
        "![evaluation and training curves](run.png)",
        "",
    ]
    if len(run.eval_steps):
        lines += ["| agent steps | frames | evaluation return (mean) | episodes | min | max |", "|" + "---|" * 6]
        for step, episodes in zip(run.eval_steps, run.eval_episodes, strict=True):
            lines.append(
                f"| {int(step)} | {int(step) * run.action_repeat} | {np.mean(episodes):.2f} | {len(episodes)} | "
                f"{np.min(episodes):.2f} | {np.max(episodes):.2f} |"
            )
    else:
        lines.append("No evaluation yet (no evaluations.npz).")
    if curve is not None and len(run.eval_steps):
        lines += _reference_lines(run, curve)
    path = out / "run.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def _plot(run: Run, curve: ReferenceCurve | None, baselines: dict[str, float], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter

    from harness.report.plots import step_label

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    if len(run.eval_steps):
        lows, highs = run.eval_episodes.min(axis=1), run.eval_episodes.max(axis=1)
        band = {"color": "tab:blue", "alpha": 0.2, "linewidth": 0, "label": "range of episodes"}
        left.fill_between(run.eval_steps, lows, highs, **band)
        n = run.eval_episodes.shape[1]
        left.plot(run.eval_steps, run.eval_returns, color="tab:blue", marker=".", label=f"mean of {n} episodes")
    else:
        left.text(0.5, 0.5, "no evaluation yet", ha="center", va="center", transform=left.transAxes)
    if curve is not None:
        frames, mean, _, seeds = curve.band()
        points = reference_points(curve)
        end = max(run.steps, int(run.eval_steps.max()) if len(run.eval_steps) else 0) * run.action_repeat
        keep = frames <= end
        keep[: int(np.searchsorted(frames, end)) + 1] = True  # up to the first point past the run's end
        low = [min(points[f].values()) for f in frames[keep]]
        high = [max(points[f].values()) for f in frames[keep]]
        x = frames[keep] / run.action_repeat
        label = f"reference: range of {seeds} seeds"
        left.fill_between(x, low, high, color="black", alpha=0.1, linewidth=0, label=label)
        left.plot(x, mean[keep], color="black", linestyle="-.", label="reference: mean")
    # A window that fits the data: 10 episodes for short runs, a 40th of the episodes for long ones.
    window = min(len(run.returns), max(MOVING_AVERAGE, len(run.returns) // 40))
    right.plot(run.episode_end, run.returns, ".", color="tab:orange", alpha=0.4, markersize=3, label="episode")
    smooth = moving_average(run.returns, window)
    right.plot(run.episode_end, smooth, color="tab:orange", label=f"trailing mean of {window}")
    for ax in (left, right):
        for (policy, value), style in zip(baselines.items(), ("--", ":"), strict=False):
            ax.axhline(value, color="gray", linestyle=style, linewidth=1, label=f"{policy} policy (mean)")
        ax.xaxis.set_major_formatter(FuncFormatter(step_label))
        ax.set_xlabel(f"agent steps (x {run.action_repeat} = frames)")
        ax.legend(fontsize=7, loc="upper left")
    left.set_title("evaluation (deterministic policy)", fontsize=9)
    left.set_ylabel("evaluation return")
    right.set_title("training episodes (exploration on)", fontsize=9)
    right.set_ylabel("training episode return")
    fig.suptitle(f"{run.algo} on {run.task}, seed {run.seed} ({run.record.get('status', '?')})", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)
