"""SIGTERM stops training even where Python swallows the handler's exception."""

from __future__ import annotations

import gc
import os
import signal
import weakref

import pytest
from stable_baselines3 import PPO

from harness.cli.signals import StopOnSignal, TerminatedError, raise_if_terminated, sigterm_as_interrupt


class _Target:
    """Something to hold a weak reference to."""


def _sigterm_inside_a_weakref_callback() -> None:
    """SIGTERM delivered while a weakref callback runs: Python prints the exception and drops it."""

    def callback(_ref: object) -> None:
        os.kill(os.getpid(), signal.SIGTERM)
        for _ in range(10_000):  # the handler runs between two of these bytecodes
            pass

    target = _Target()
    ref = weakref.ref(target, callback)
    del target
    gc.collect()
    del ref


def test_a_swallowed_sigterm_is_raised_again_by_the_check() -> None:
    with sigterm_as_interrupt():
        _sigterm_inside_a_weakref_callback()  # no exception reaches here
        with pytest.raises(TerminatedError, match="SIGTERM"):
            raise_if_terminated()
    raise_if_terminated()  # outside the block the record is gone


def test_stop_on_signal_ends_learn_at_its_next_step() -> None:
    model = PPO("MlpPolicy", "Pendulum-v1", n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu")
    with sigterm_as_interrupt():
        _sigterm_inside_a_weakref_callback()
        with pytest.raises(TerminatedError):
            model.learn(10_000, callback=StopOnSignal())
    assert model.num_timesteps <= 1  # stopped at the first step, not after the budget


def test_no_signal_no_stop() -> None:
    model = PPO("MlpPolicy", "Pendulum-v1", n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu")
    with sigterm_as_interrupt():
        model.learn(128, callback=StopOnSignal())
    assert model.num_timesteps == 128
