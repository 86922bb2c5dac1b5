"""The algorithm registry: ``--algo`` names and the classes behind them.

``vpg`` is this project's VPG (``vpg/``): the paper's (Spinning Up's) vanilla policy gradient,
one policy step per rollout with its own optimizer and the value function fitted by a second
optimizer for ``n_vf_steps`` steps.

``drqv2`` is this project's DrQ-v2 (``drqv2/``), pixel tasks only.
"""

from __future__ import annotations

from sb3_contrib import TRPO
from stable_baselines3 import A2C, DDPG, PPO, SAC, TD3
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm

from drqv2 import DrQV2
from harness.errors import choice_error
from vpg import VPG

ALGOS: dict[str, type[BaseAlgorithm]] = {
    "vpg": VPG,
    "trpo": TRPO,
    "ppo": PPO,
    "ddpg": DDPG,
    "td3": TD3,
    "sac": SAC,
    "drqv2": DrQV2,
}


def get_algo(name: str) -> type[BaseAlgorithm]:
    """Return the class for ``--algo name``.

    :raises ConfigError: naming the known algorithms when ``name`` is not one.
    """
    try:
        return ALGOS[name]
    except KeyError:
        raise choice_error("--algo", name, sorted(ALGOS)) from None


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


def is_off_policy(name: str) -> bool:
    """Whether ``--algo name`` learns from a replay buffer."""
    return issubclass(get_algo(name), OffPolicyAlgorithm)


def register_with_rl_zoo() -> None:
    """Add our names to rl_zoo3's registry so its experiment code resolves them."""
    from rl_zoo3.utils import ALGOS as ZOO_ALGOS

    ZOO_ALGOS.update(ALGOS)
