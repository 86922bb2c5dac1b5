"""SIGTERM as Ctrl-C: ``kill``, Slurm's time limit and ``timeout`` stop a run the way Ctrl-C does.

A training run (``harness.train``) then saves its model and records itself ``interrupted``; a
tuning study marks its running trial stopped. Without this, SIGTERM ends Python at once, and a
process started in the background by a non-interactive shell ignores SIGINT altogether.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType


class TerminatedError(KeyboardInterrupt):
    """SIGTERM arrived.

    A ``KeyboardInterrupt`` so that whatever handles Ctrl-C handles it too (Optuna marks the
    running trial FAIL before it lets the exception through; ``Experiment.learn`` saves).
    """


@contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """Turn SIGTERM into :class:`TerminatedError` inside the block (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield  # signal handlers can only be set from the main thread
        return

    def on_sigterm(signum: int, _frame: FrameType | None) -> None:
        raise TerminatedError(f"signal {signal.Signals(signum).name}")

    previous = signal.signal(signal.SIGTERM, on_sigterm)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
