"""Trained agents and baselines: loading them, playing their episodes.

:mod:`harness.agents.loading` loads a model with the env it was trained in,
:mod:`harness.agents.rollout` plays episodes, :mod:`harness.agents.baselines` holds the random
and zero-action policies. ``harness.agents`` was one module before the folders by job: its names
are still found here.
"""

from harness._moved import forward

__getattr__ = forward(__name__, "harness.agents.loading")
