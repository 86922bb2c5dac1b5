"""A DrQ-v2 run's evaluation curve beside the reference's own (facebookresearch/drqv2, reach_duplo).

``benchmarks/gpu_check.sh`` trains DrQ-v2 on reach_duplo for as long as its budget allows and
then runs this on the run folder; it also works on any DrQ-v2 reach_duplo run::

    python benchmarks/learning_check.py logs/drqv2/reach_duplo_1 [--out learning.png]

It prints, at each of the run's evaluations, the frame (control step = agent step x action
repeat), the run's mean evaluation return, and the reference's mean and std over its 10 seeds
at that frame (linear interpolation between its 20k-frame points), then the settings in which
the run differs from the reference (none: comparable). A short run says little; the table says
how short it was. With ``--out``, the two curves in one figure.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from harness.report.reference_curves import CURVES
from harness.report.runs import Run, read_run


def find_run(folder: Path) -> Run:
    """The run in ``folder``, whatever its status (the check's run may stop at its time limit).

    :raises SystemExit: when the folder holds no run with evaluations.
    """
    run = read_run(folder)
    if isinstance(run, str) or not len(run.eval_steps):
        raise SystemExit(f"learning_check: no run with evaluations in {folder} ({run if isinstance(run, str) else ''})")
    return run


def main(argv: list[str] | None = None) -> int:
    """Print the comparison table (and draw it with ``--out``)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path, help="a DrQ-v2 reach_duplo run folder")
    parser.add_argument("--out", type=Path, default=None, help="write the figure here (.png)")
    args = parser.parse_args(argv)
    run = find_run(args.run)
    curve = next(c for c in CURVES if c.algo == run.algo and c.task == run.task)
    frames, mean, std, seeds = curve.band()
    ours = run.eval_steps * run.action_repeat
    print(
        f"{run.algo} on {run.task}, seed {run.seed}: {run.steps} agent steps = {run.steps * run.action_repeat} frames"
    )
    print(f"reference: {curve.source}, {seeds} seeds ({curve.licence})")
    print("| frame | this run: mean evaluation return | reference: mean | reference: std |")
    print("|---|---|---|---|")
    for frame, value in zip(ours, run.eval_returns, strict=True):
        ref_mean, ref_std = np.interp(frame, frames, mean), np.interp(frame, frames, std)
        print(f"| {int(frame)} | {value:.1f} | {ref_mean:.1f} | {ref_std:.1f} |")
    differ = curve.differences(run)
    print("settings: the reference's" if not differ else f"settings differ from the reference: {', '.join(differ)}")
    if args.out is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 4))
        keep = frames <= max(float(ours[-1]), float(frames[1]))
        ax.plot(frames[keep], mean[keep], color="black", linestyle="-.", label=curve.label)
        ax.fill_between(frames[keep], (mean - std)[keep], (mean + std)[keep], color="black", alpha=0.1)
        ax.plot(ours, run.eval_returns, marker="o", label=f"this run (seed {run.seed}), evaluation return")
        ax.set_xlabel("frames (control steps)")
        ax.set_ylabel("episode return")
        ax.set_title(f"DrQ-v2 on {run.task}")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(args.out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
