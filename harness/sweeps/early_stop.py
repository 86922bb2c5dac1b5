"""A sweep worker's stop signals from its first instant, before its heavy imports.

A worker spends its first seconds importing torch, dm_control and SB3, checking its lock and
its checkpoints; until :mod:`harness.sweeps.worker` installs the run's own handlers, SIGTERM
would kill it (``exit -15``, "killed or crashed") and SIGINT raise a traceback. :func:`install`,
called before those imports, records such a signal instead; the worker then stops before
training, or hands the request to the run's handlers, and exits as stopped (resumable).
Standard library only, so importing it costs nothing.
"""

from __future__ import annotations

import signal
import sys
from types import FrameType

#: The signals that stop a worker at its next safe point (Slurm's time limit is SIGUSR2).
STOP_SIGNALS = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP, signal.SIGUSR2)
#: The stop signals received before the run's own handlers took over, in order.
RECEIVED: list[int] = []


def _record(signum: int, frame: FrameType | None) -> None:
    print(f"received signal {signum} while starting: stopping before training", file=sys.stderr, flush=True)
    RECEIVED.append(signum)


def install() -> None:
    """Record stop signals from now on (the worker's handlers replace this one later)."""
    for sig in STOP_SIGNALS:
        signal.signal(sig, _record)


def requested() -> bool:
    """Whether a stop signal arrived while the worker was starting."""
    return bool(RECEIVED)
