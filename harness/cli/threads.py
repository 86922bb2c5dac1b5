"""``--num-threads``: how many torch threads a command uses, one rule for every CLI.

rl-zoo's default (-1) leaves torch's default, one thread per core. On this project's 2-core
machines that is slow for the ``_features`` tasks: their MLPs are too small to gain from a
second thread, and two OpenMP threads spinning beside any other process slow a run, up to
several-fold (``results/benchmarks/threads_features.txt``: a 2048-step PPO run beside two other
training processes took 30-32 s with one thread, 40-95 s with torch's default). So the default
here is ``0``,
*auto*: one thread for ``_features`` tasks, torch's default for pixel tasks (convolutions do
gain from every core when the run is alone). ``-1`` keeps torch's default, ``N > 0`` sets N.
The count used is recorded in ``run.yml`` (``machine.torch_threads``).
"""

from __future__ import annotations

from typing import Any

import wrappers
from harness.cli import flags
from harness.cli.errors import check_int
from wrappers.registry import Modality, TaskSpec

AUTO = 0
TORCH_DEFAULT = -1
HELP = "torch threads: 0 = auto (1 for _features tasks, torch's default for pixel tasks), -1 = torch's default, N"


def flag() -> Any:
    """The ``--num-threads`` field of a CLI's arguments dataclass (default: auto)."""
    return flags.flag("--num-threads", default=AUTO, help=HELP)


def check(value: object) -> int:
    """Refuse a ``--num-threads`` below -1 (a CLI calls this with its other flags, before anything runs).

    :raises ConfigError: naming the value.
    """
    return check_int("--num-threads", value, TORCH_DEFAULT)


def threads_for(value: int, task: str | TaskSpec | None) -> int | None:
    """The torch thread count ``--num-threads value`` means for ``task`` (``None``: torch's default).

    :raises ConfigError: for a value below -1.
    """
    check(value)
    if value > 0:
        return value
    if value == TORCH_DEFAULT or task is None:
        return None
    spec = task if isinstance(task, TaskSpec) else wrappers.resolve_task(task)
    return 1 if spec.modality is Modality.FEATURES else None


def apply(value: int, task: str | TaskSpec | None) -> int:
    """Set torch's threads as ``--num-threads value`` says for ``task``; return the count in use."""
    import torch

    count = threads_for(value, task)
    if count is not None:
        torch.set_num_threads(count)
    return int(torch.get_num_threads())
