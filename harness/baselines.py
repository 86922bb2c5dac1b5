"""Reference policies every report carries: uniform random actions and the zero action.

RMBench's table sits near these levels on most tasks (docs/protocol.md), so a number means little
without them. Both run through the same env construction and episode loop as trained agents.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

import wrappers
from harness.errors import choice_error
from harness.rollout import EpisodeStats, FrameRecorder, Policy, play_episodes

BASELINES = ("random", "zero")

__all__ = ["BASELINES", "EpisodeStats", "baseline_policy", "check_baseline", "run_baseline"]


def check_baseline(policy: str) -> None:
    """Raise ConfigError unless ``policy`` names a baseline."""
    if policy not in BASELINES:
        raise choice_error("the baseline policy", policy, BASELINES)


def baseline_policy(policy: str, env: gym.Env[Any, Any], seed: int) -> Policy:
    """The ``random`` (uniform in the action box, seeded) or ``zero`` policy for ``env``.

    :raises ConfigError: for an unknown policy name.
    """
    check_baseline(policy)
    space = env.action_space
    space.seed(seed)
    if policy == "random":
        return lambda _obs: np.asarray(space.sample())
    zero = np.zeros_like(space.sample())
    return lambda _obs: zero


def run_baseline(
    policy: str,
    task: str,
    n_episodes: int,
    seed: int,
    env_kwargs: dict[str, Any] | None = None,
    recorder: FrameRecorder | None = None,
) -> EpisodeStats:
    """Play ``n_episodes`` of ``task`` with a baseline policy; episode i is seeded ``seed + i``.

    :param policy: ``random`` or ``zero``.
    :raises ConfigError: for an unknown policy.
    :raises wrappers.errors.EnvConfigError: for invalid env kwargs.
    """
    check_baseline(policy)  # before the (slow) env is built
    env = wrappers.make_env(task, **(env_kwargs or {}))
    try:
        return play_episodes(env, baseline_policy(policy, env, seed), n_episodes, seed, recorder)
    finally:
        env.close()
