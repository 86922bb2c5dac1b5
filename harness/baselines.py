"""Reference policies every report carries: uniform random actions and the zero action.

RMBench's table sits near these levels on most tasks (PROTOCOL.md), so a number means little
without them. Both run through the same env construction as trained agents.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

import wrappers

BASELINES = ("random", "zero")


@dataclass(frozen=True)
class EpisodeStats:
    """Returns of a set of episodes.

    :param returns: the undiscounted return of each episode.
    :param lengths: the agent steps of each episode.
    """

    returns: tuple[float, ...]
    lengths: tuple[int, ...]

    @property
    def mean(self) -> float:
        """Mean return."""
        return float(np.mean(self.returns))

    @property
    def std(self) -> float:
        """Population standard deviation of the returns."""
        return float(np.std(self.returns))


def run_baseline(
    policy: str, task: str, n_episodes: int, seed: int, env_kwargs: dict[str, Any] | None = None
) -> EpisodeStats:
    """Play ``n_episodes`` of ``task`` with a baseline policy; episode i is seeded ``seed + i``.

    :param policy: ``random`` (uniform in the action box) or ``zero`` (all-zero action).
    :raises ConfigError: for an unknown policy or invalid env kwargs.
    """
    from harness.errors import ConfigError, did_you_mean

    if policy not in BASELINES:
        raise ConfigError(
            f"unknown baseline {policy!r}; choose from {list(BASELINES)}.{did_you_mean(policy, BASELINES)}"
        )
    env = wrappers.make_env(task, **(env_kwargs or {}))
    env.action_space.seed(seed)
    zero = np.zeros_like(env.action_space.sample())
    returns, lengths = [], []
    for episode in range(n_episodes):
        env.reset(seed=seed + episode)
        total, steps, done = 0.0, 0, False
        while not done:
            action = env.action_space.sample() if policy == "random" else zero
            _, reward, terminated, truncated, _ = env.step(action)
            total += float(reward)
            steps += 1
            done = terminated or truncated
        returns.append(total)
        lengths.append(steps)
    env.close()
    return EpisodeStats(tuple(returns), tuple(lengths))
