"""Algorithm classes behind the ``--algo`` names (the entries are :mod:`harness.algorithms.registry`'s).

``vpg`` is this project's VPG (``vpg/``): the paper's (Spinning Up's) vanilla policy gradient,
one policy step per rollout with its own optimizer and the value function fitted by a second
optimizer for ``n_vf_steps`` steps. ``drqv2`` is this project's DrQ-v2 (``drqv2/``), pixel
tasks only. Installed plug-ins add theirs (``rmbench.algorithms`` entry points).
"""

from __future__ import annotations

import functools

from stable_baselines3 import A2C
from stable_baselines3.common.base_class import BaseAlgorithm

from harness.algorithms import registry


@functools.cache
def get_algo(name: str) -> type[BaseAlgorithm]:
    """Return the class for ``--algo name`` (imported once, from its registry entry).

    :raises ConfigError: naming the registered algorithms when ``name`` is not one, or when a
        plug-in's class does not import.
    """
    cls: type[BaseAlgorithm] = registry.get(name).load_class()
    return cls


#: Models saved by an earlier class behind a name, told apart by the module of the policy class
#: the zip records: until commit 6785fcb, ``vpg`` was SB3's A2C configured as vanilla policy
#: gradient (one shared Adam step per rollout), whose policies are SB3's ``ActorCriticPolicy``.
#: Those models (the first CPU table's published VPG agents among them) still load, with A2C.
LEGACY_CLASSES: dict[tuple[str, str], type[BaseAlgorithm]] = {("vpg", "stable_baselines3.common.policies"): A2C}


def class_for_model(name: str, saved_policy_module: str | None) -> type[BaseAlgorithm]:
    """The class that loads a model of ``--algo name`` whose zip records ``saved_policy_module``.

    :raises ConfigError: naming the known algorithms when ``name`` is not one.
    """
    cls = get_algo(name)
    return LEGACY_CLASSES.get((name, saved_policy_module or ""), cls)


def register_with_rl_zoo() -> None:
    """Add every registered name to rl_zoo3's registry so its experiment code resolves them."""
    from rl_zoo3.utils import ALGOS as ZOO_ALGOS

    ZOO_ALGOS.update({name: get_algo(name) for name in registry.names()})
