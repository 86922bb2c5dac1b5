"""Our runs against a published reference curve at the same frame: the verdict and its figure.

Where a table row has a published curve (:mod:`harness.report.reference_curves`: DrQ-v2's ten
seeds on reach_duplo) and its runs used the reference's settings, the report compares the two
at the row's matched budget, in frames (agent steps x action repeat, the reference's x axis):

- the statistic, the same on both sides: a seed's evaluation return at the budget, or with
  ``--final-window K`` the mean of its last K evaluations at or before it (the reference's
  points every 20k frames, ours at each evaluation);
- (a) *within the reference*: our seeds' mean lies inside the reference seeds' range there and
  its 95% Student-t interval over seeds overlaps the reference's;
- (b) *every seed beats both baselines*: the 95% t-interval of each seed's evaluation episodes
  (those the statistic averages) lies wholly above the upper end of the random and of the
  zero-action policy's 95% interval.

The verdict is *reproduces* when (a) and (b) hold, *does not* when either fails (naming which),
*not decided* when the reference has no point at or before the frame or the baselines were not
played. ``benchmarks/sweeps/cpu_drqv2_pixels.yml`` declared this rule before its runs trained.
``reference.png`` draws each seed's evaluation curve, their mean, and the reference's mean with
its range over seeds, frames on the x axis.
"""

from __future__ import annotations

import csv
from collections import defaultdict
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from harness.agents.baselines import BASELINES
from harness.report.reference_curves import ReferenceCurve
from harness.report.runs import Run
from harness.report.stats import Cell, cell_interval, mean_interval


def reference_points(curve: ReferenceCurve) -> dict[int, dict[str, float]]:
    """The curve's evaluation return per frame and seed: ``{frame: {seed: return}}``."""
    text = resources.files("harness").joinpath("data", "reference", curve.file).read_text()
    out: dict[int, dict[str, float]] = defaultdict(dict)
    for row in csv.DictReader(text.splitlines()):
        out[int(row["frame"])][row["seed"]] = float(row["episode_reward"])
    return dict(out)


@dataclass(frozen=True)
class SeedScore:
    """One of our seeds at the compared budget.

    :param seed: the training seed.
    :param value: the statistic (its last evaluation, or the mean of its last K).
    :param episodes: the evaluation episodes' returns it averages.
    """

    seed: int
    value: float
    episodes: tuple[float, ...]

    @property
    def interval(self) -> tuple[float, float]:
        """95% t-interval of the mean of its episodes."""
        return mean_interval(self.episodes)


@dataclass(frozen=True)
class ReferenceComparison:
    """A row's runs against a published curve at the row's matched budget.

    :param row: the report's table row.
    :param curve: the published curve.
    :param budget: the matched budget, agent steps.
    :param frame: the budget in frames (agent steps x action repeat).
    :param window: evaluations the statistic averages.
    :param seeds: our seeds' scores (those with ``window`` evaluations at or before the budget).
    :param reference: the reference seeds' statistic at the frame (empty: no point there).
    :param reference_frames: the reference points the statistic averages.
    :param baseline_high: upper end of each baseline's 95% interval (empty: none played).
    """

    row: str
    curve: ReferenceCurve
    budget: int
    frame: int
    window: int
    seeds: tuple[SeedScore, ...]
    reference: tuple[float, ...]
    reference_frames: tuple[int, ...]
    baseline_high: dict[str, float]

    @property
    def mean(self) -> float:
        """Our seeds' mean."""
        return float(np.mean([s.value for s in self.seeds]))

    @property
    def interval(self) -> tuple[float, float]:
        """95% t-interval of our seeds' mean."""
        return mean_interval([s.value for s in self.seeds])

    @property
    def reference_interval(self) -> tuple[float, float]:
        """95% t-interval of the reference seeds' mean."""
        return mean_interval(self.reference)

    @property
    def within(self) -> bool:
        """(a): our mean inside the reference's range, and the two intervals overlap."""
        low, high = self.interval
        ref_low, ref_high = self.reference_interval
        inside = min(self.reference) <= self.mean <= max(self.reference)
        return inside and low <= ref_high and ref_low <= high

    def beats(self, seed: SeedScore) -> bool:
        """(b) for one seed: its episodes' interval wholly above every baseline's upper end."""
        return all(seed.interval[0] > high for high in self.baseline_high.values())

    @property
    def decided(self) -> bool:
        """Whether the rule can be applied (a reference point, seeds, and both baselines)."""
        return bool(self.reference) and len(self.seeds) >= 2 and set(self.baseline_high) == set(BASELINES)

    @property
    def verdict(self) -> str:
        """``reproduces``, ``does not (...)`` or ``not decided (...)``."""
        if not self.decided:
            why = [
                *(["the reference has no point at or before this frame"] if not self.reference else []),
                *(["fewer than 2 seeds"] if len(self.seeds) < 2 else []),
                *(["no baselines played"] if set(self.baseline_high) != set(BASELINES) else []),
            ]
            return f"not decided ({'; '.join(why)})"
        failed = [*([] if self.within else ["(a)"]), *(["(b)"] if not all(self.beats(s) for s in self.seeds) else [])]
        return "reproduces" if not failed else f"does not ({' and '.join(failed)} fails)"


def _seed_score(run: Run, budget: int, window: int) -> SeedScore | None:
    done = run.eval_steps <= budget
    if int(done.sum()) < window:
        return None
    episodes = run.eval_episodes[done][-window:]
    return SeedScore(run.seed, float(episodes.mean(axis=1).mean()), tuple(float(v) for v in episodes.ravel()))


def compare(
    row: str, runs: list[Run], curve: ReferenceCurve, budget: int, window: int, baselines: dict[str, Cell]
) -> ReferenceComparison:
    """The comparison of ``runs`` (one row's runs of the curve's algorithm) at ``budget`` agent steps."""
    frame = budget * runs[0].action_repeat
    points = reference_points(curve)
    frames = tuple(sorted(f for f in points if f <= frame)[-window:])
    reference: tuple[float, ...] = ()
    if len(frames) == window:
        seeds = sorted(set.intersection(*(set(points[f]) for f in frames)))
        reference = tuple(float(np.mean([points[f][s] for f in frames])) for s in seeds)
    scores = tuple(s for r in sorted(runs, key=lambda r: r.seed) if (s := _seed_score(r, budget, window)))
    return ReferenceComparison(
        row=row,
        curve=curve,
        budget=budget,
        frame=frame,
        window=window,
        seeds=scores,
        reference=reference,
        reference_frames=frames if reference else (),
        baseline_high={p: cell_interval(baselines[p])[1] for p in BASELINES if p in baselines},
    )


def comparisons(
    grouped: dict[str, dict[str, list[Run]]],
    references: dict[str, ReferenceCurve],
    finals: dict[str, tuple[int | None, dict[str, list[float]]]],
    baselines: dict[str, dict[str, Cell]],
    window: int,
) -> list[ReferenceComparison]:
    """One comparison per row that has a reference curve and a matched budget."""
    out = []
    for row, curve in references.items():
        budget = finals.get(row, (None, {}))[0]
        runs = grouped[row].get(curve.algo, [])
        if budget is not None and runs:
            out.append(compare(row, runs, curve, budget, window, baselines.get(row, {})))
    return out


def _interval_text(mean: float, interval: tuple[float, float]) -> str:
    return f"{mean:.1f} [{interval[0]:.1f}, {interval[1]:.1f}]"


def markdown(items: list[ReferenceComparison]) -> str:
    """The comparison section of ``final.md`` (empty when there is nothing to compare)."""
    if not items:
        return ""
    lines = ["## Against the published reference curve", ""]
    for c in items:
        what = "evaluation" if c.window == 1 else f"mean of the last {c.window} evaluations"
        lines += [
            f"### {c.row}: {c.curve.algo} at {c.budget} agent steps = {c.frame} frames: **{c.verdict}**",
            "",
            f"Statistic, the same on both sides: each seed's {what} at or before {c.frame} frames; "
            f"the reference: {c.curve.label.split(' (')[0]} ({c.curve.source}), points at "
            f"{', '.join(str(f) for f in c.reference_frames) or 'none'} frames. Intervals are 95% Student-t.",
            "",
            "| | seeds | mean [95% interval] | range |",
            "|---|---|---|---|",
        ]
        if c.seeds:
            values = [s.value for s in c.seeds]
            lines.append(
                f"| ours | {len(c.seeds)} | {_interval_text(c.mean, c.interval)} | "
                f"{min(values):.1f} to {max(values):.1f} |"
            )
        if c.reference:
            ref = _interval_text(float(np.mean(c.reference)), c.reference_interval)
            spread = f"{min(c.reference):.1f} to {max(c.reference):.1f}"
            lines.append(f"| reference | {len(c.reference)} | {ref} | {spread} |")
        lines.append("")
        if c.reference and len(c.seeds) >= 2:
            lines.append(
                f"(a) our mean inside the reference's range and the intervals overlapping: "
                f"{'yes' if c.within else 'no'}"
            )
        base = ", ".join(f"{p} {h:.2f}" for p, h in c.baseline_high.items()) or "none played"
        lines += ["", f"(b) each seed's episodes' interval above both baselines' upper ends ({base}):", ""]
        lines += ["| seed | statistic | episodes | 95% interval | beats both |", "|---|---|---|---|---|"]
        for s in c.seeds:
            beats = ("yes" if c.beats(s) else "no") if c.baseline_high else "n/a"
            low, high = s.interval
            lines.append(f"| {s.seed} | {s.value:.1f} | {len(s.episodes)} | [{low:.1f}, {high:.1f}] | {beats} |")
        lines.append("")
    return "\n".join(lines)


def plot(items: list[ReferenceComparison], grouped: dict[str, dict[str, list[Run]]], path: Path) -> Path:
    """``reference.png``: per compared row, our seeds' evaluation curves beside the reference's mean and range."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter

    from harness.report.plots import step_label

    fig, axes = plt.subplots(1, len(items), figsize=(6.4 * len(items), 4.2), squeeze=False)
    for ax, c in zip(axes[0], items, strict=True):
        points = reference_points(c.curve)
        frames = np.array(sorted(f for f in points if f <= c.frame))
        values = [np.array(list(points[f].values())) for f in frames]
        mean = np.array([v.mean() for v in values])
        seeds = len(values[-1]) if values else 0
        lowest, highest = [v.min() for v in values], [v.max() for v in values]
        label = f"reference: range of {seeds} seeds"
        ax.fill_between(frames, lowest, highest, color="black", alpha=0.12, linewidth=0, label=label)
        ax.plot(frames, mean, color="black", linestyle="-.", label="reference: mean")
        runs = sorted(grouped[c.row].get(c.curve.algo, []), key=lambda r: r.seed)
        curves: list[Any] = []
        for i, run in enumerate(runs):
            keep = run.eval_steps <= c.budget
            x, y = run.eval_steps[keep] * run.action_repeat, run.eval_returns[keep]
            each = f"ours: each seed ({', '.join(str(r.seed) for r in runs)})" if i == 0 else None
            ax.plot(x, y, color="tab:blue", alpha=0.45, linewidth=1, marker=".", label=each)
            curves.append((x, y))
        if curves and all(len(x) == len(curves[0][0]) and np.array_equal(x, curves[0][0]) for x, _ in curves):
            mean_y = np.mean([y for _, y in curves], axis=0)
            ax.plot(curves[0][0], mean_y, color="tab:blue", linewidth=2.2, label=f"ours: mean of {len(curves)} seeds")
        for (policy, upper), style in zip(c.baseline_high.items(), ("--", ":"), strict=False):
            ax.axhline(upper, color="gray", linestyle=style, linewidth=1, label=f"{policy}: upper end of 95% interval")
        ax.xaxis.set_major_formatter(FuncFormatter(step_label))
        ax.set_xlabel("frames (control steps = agent steps x action repeat)")
        ax.set_ylabel("evaluation return (mean of its episodes)")
        ax.set_title(f"{c.curve.algo} on {c.row}: {c.verdict}", fontsize=9)
        ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)
    return path


def report_lines(items: list[ReferenceComparison]) -> list[str]:
    """``report.md``'s lines for the comparisons (the figure and each verdict)."""
    if not items:
        return []
    lines = ["![our evaluation curves beside the published reference](reference.png)", ""]
    lines += [f"- {c.row}: against {c.curve.source} at {c.frame} frames: {c.verdict}" for c in items]
    return [*lines, ""]
