"""SIGTERM as Ctrl-C: ``kill``, Slurm's time limit and ``timeout`` stop a run the way Ctrl-C does.

A training run (``harness.train``) then saves its model and records itself ``interrupted``; a
tuning study marks its running trial stopped. Without this, SIGTERM ends Python at once, and a
process started in the background by a non-interactive shell ignores SIGINT altogether.

An exception raised by a signal handler is not always delivered: Python runs the handler
between two bytecodes of whatever code is executing, and where that is a weakref callback, a
``__del__`` or a finaliser, the exception is printed as "Exception ignored in ..." and
discarded. So the handler also records the signal, and :class:`StopOnSignal` raises it again at
the next environment step of a training loop; without that, a swallowed SIGTERM leaves a tuning
worker running its trial to the end, long past a scheduler's grace period.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

from stable_baselines3.common.callbacks import BaseCallback


class TerminatedError(KeyboardInterrupt):
    """SIGTERM arrived.

    A ``KeyboardInterrupt`` so that whatever handles Ctrl-C handles it too (Optuna marks the
    running trial FAIL before it lets the exception through; ``Experiment.learn`` saves).
    """


class _Received:
    """The signal received inside the current :func:`sigterm_as_interrupt` block, if any."""

    name: str | None = None


def raise_if_terminated() -> None:
    """Raise :class:`TerminatedError` if SIGTERM arrived in the current block (swallowed or not)."""
    if _Received.name is not None:
        raise TerminatedError(f"signal {_Received.name}")


class StopOnSignal(BaseCallback):
    """Stop ``learn`` at the next step once SIGTERM has arrived, even if its exception was swallowed."""

    def _on_step(self) -> bool:
        raise_if_terminated()
        return True


@contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """Turn SIGTERM into :class:`TerminatedError` inside the block (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield  # signal handlers can only be set from the main thread
        return

    def on_sigterm(signum: int, _frame: FrameType | None) -> None:
        _Received.name = signal.Signals(signum).name
        raise TerminatedError(f"signal {_Received.name}")

    _Received.name = None
    previous = signal.signal(signal.SIGTERM, on_sigterm)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
        _Received.name = None
