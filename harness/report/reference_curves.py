"""Published learning curves drawn beside ours: DrQ-v2's reference run of reach_duplo.

facebookresearch/drqv2 publishes its own curves (``curves/dmc_reach_duplo.csv`` at commit
c0c650b, MIT licence, copied unchanged but for the columns in ``harness/data/reference/``
with the licence beside it): 10 seeds, the mean return of its evaluation episodes every 20k
frames up to 3M. A frame there is a control step here (``frame = agent step x action repeat``),
which is the x axis of the report's curves.

A band is drawn only on a DrQ-v2 panel of reach_duplo whose every run used the reference's
settings (:data:`REFERENCE_SETTINGS`: what ``hyperparams/default/drqv2.yml`` takes from the
reference, read back from each run's ``config.yml`` and ``run.yml``); otherwise the report says
which setting differs. It is an evaluation curve beside training-episode curves, and says so.
"""

from __future__ import annotations

import csv
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

import numpy as np

from harness.records import run_record
from harness.report.runs import Run, row_task

#: The reference's settings as this project writes them: hyperparameters (``config.yml``) ...
REFERENCE_SETTINGS: dict[str, Any] = {
    "batch_size": 256,
    "learning_rate": 1.0e-4,
    "tau": 0.01,
    "gamma": 0.99,
    "n_steps": 3,
    "train_freq": 2,
    "gradient_steps": 1,
    "learning_starts": 2000,  # num_seed_frames 4000 at action repeat 2
    "stddev_schedule": "linear(1.0,0.1,500000)",  # cfgs/task/medium.yaml
    "stddev_clip": 0.3,
    "augmentation_pad": 4,
    "policy_kwargs.feature_dim": 50,
    "policy_kwargs.net_arch": [1024, 1024],
}
#: ... and env settings (``run.yml`` ``env``).
REFERENCE_ENV: dict[str, Any] = {
    "observation": "pixels",
    "frame_stack": 3,
    "action_repeat": 2,
    "render_quality": "default",
}


@dataclass(frozen=True)
class ReferenceCurve:
    """A published curve, its source, and the runs of ours it may be drawn beside.

    :param algo: our algorithm it belongs beside.
    :param task: our task (a pixel task).
    :param label: the legend entry.
    :param source: where the figures come from (repository, commit, file).
    :param licence: their licence (the file beside the data).
    :param file: the data file in ``harness/data/reference/`` (seed, frame, episode_reward).
    :param settings: hyperparameters a run must have (dotted keys reach into mappings).
    :param env: env settings a run must have.
    """

    algo: str
    task: str
    label: str
    source: str
    licence: str
    file: str
    settings: dict[str, Any] = field(default_factory=dict)
    env: dict[str, Any] = field(default_factory=dict)

    def band(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
        """Frames, mean and std over seeds at each frame, and the number of seeds."""
        by_frame: dict[int, list[float]] = defaultdict(list)
        seeds: set[str] = set()
        text = resources.files("harness").joinpath("data", "reference", self.file).read_text()
        for row in csv.DictReader(text.splitlines()):
            by_frame[int(row["frame"])].append(float(row["episode_reward"]))
            seeds.add(row["seed"])
        frames = np.array(sorted(by_frame))
        values = [np.array(by_frame[f]) for f in frames]
        return frames, np.array([v.mean() for v in values]), np.array([v.std() for v in values]), len(seeds)

    def differences(self, run: Run) -> list[str]:
        """How ``run``'s settings differ from the reference's (empty: it may be compared)."""
        config = run_record.read_mapping(run.folder / run.task / "config.yml", missing_ok=True)
        out = []
        for key, want in self.settings.items():
            have: Any = config
            for part in key.split("."):
                have = have.get(part) if isinstance(have, dict) else None
            if _normal(have) != _normal(want):
                out.append(f"{key}={have!r} (reference {want!r})")
        env = run.record.get("env") or {}
        out += [f"{k}={env.get(k)!r} (reference {v!r})" for k, v in self.env.items() if env.get(k) != v]
        return out


def _normal(value: Any) -> Any:
    # YAML's 1e-4 and 0.0001, [1024, 1024] and (1024, 1024): the same setting.
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, int | float):
        return float(value)
    if isinstance(value, list | tuple):
        return [_normal(v) for v in value]
    return value


#: Every published curve the report knows.
CURVES: tuple[ReferenceCurve, ...] = (
    ReferenceCurve(
        algo="drqv2",
        task="reach_duplo",
        label="DrQ-v2 reference (evaluation return, mean and std of 10 seeds)",
        source="facebookresearch/drqv2 @ c0c650b, curves/dmc_reach_duplo.csv",
        licence="MIT (harness/data/reference/LICENSE-drqv2)",
        file="drqv2_reach_duplo.csv",
        settings=REFERENCE_SETTINGS,
        env=REFERENCE_ENV,
    ),
)


def reference_bands(grouped: dict[str, dict[str, list[Run]]]) -> tuple[dict[str, ReferenceCurve], list[str]]:
    """The reference curve to draw on each table row, and a note for each row where one is not drawn.

    A row gets its curve when it has runs of the curve's algorithm on the curve's task and all
    of them match its settings.
    """
    bands: dict[str, ReferenceCurve] = {}
    notes: list[str] = []
    for row, by_algo in grouped.items():
        for curve in CURVES:
            runs: Sequence[Run] = by_algo.get(curve.algo, [])
            if row_task(row) != curve.task or not runs:
                continue
            differ = {d for run in runs for d in curve.differences(run)}
            if differ:
                notes.append(f"{row}: {curve.label} not drawn: the runs differ from it in {', '.join(sorted(differ))}")
            else:
                bands[row] = curve
    return bands, notes
