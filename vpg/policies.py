"""VPG's policies: SB3's actor-critic policies with one optimizer for the policy, one for the value.

SB3's :class:`~stable_baselines3.common.policies.ActorCriticPolicy` builds one optimizer over
all parameters, because A2C and PPO minimise one combined loss. Spinning Up's VPG (and TRPO)
keeps the two apart: the policy takes its own steps, the value function its own. Here
``optimizer`` holds the policy's parameters (features extractor of the policy, policy MLP,
action head, log-std) and ``value_optimizer`` the value function's (its features extractor,
value MLP, value head), both of ``optimizer_class`` with ``optimizer_kwargs``.

The features extractor is not shared by default (``share_features_extractor=False``): a
shared extractor with parameters would be moved by both optimizers, which is neither
algorithm; asking for one (a CNN) is refused.
"""

from __future__ import annotations

from typing import Any

import torch as th
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.torch_layers import CombinedExtractor, NatureCNN
from stable_baselines3.common.type_aliases import Schedule


class VPGPolicy(ActorCriticPolicy):
    """An actor-critic policy whose policy and value parameters have separate optimizers.

    Takes :class:`ActorCriticPolicy`'s arguments, with ``share_features_extractor`` False by
    default.

    :raises ValueError: for a shared features extractor that has parameters.
    """

    value_optimizer: th.optim.Optimizer

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("share_features_extractor", False)
        super().__init__(*args, **kwargs)

    def _build(self, lr_schedule: Schedule) -> None:
        super()._build(lr_schedule)
        if self.share_features_extractor and any(True for _ in self.features_extractor.parameters()):
            raise ValueError(
                "VPG trains its policy and value function with separate optimizers, so they cannot share "
                f"a features extractor with parameters ({type(self.features_extractor).__name__}); "
                "set policy_kwargs share_features_extractor: false"
            )
        policy_params, value_params = self.parameter_groups()
        self.optimizer = self.optimizer_class(policy_params, lr=lr_schedule(1), **self.optimizer_kwargs)  # type: ignore[call-arg]
        self.value_optimizer = self.optimizer_class(value_params, lr=lr_schedule(1), **self.optimizer_kwargs)  # type: ignore[call-arg]

    def parameter_groups(self) -> tuple[list[th.nn.Parameter], list[th.nn.Parameter]]:
        """The policy's parameters and the value function's, disjoint and together all of them."""
        value_modules: list[th.nn.Module] = [self.mlp_extractor.value_net, self.value_net]
        if not self.share_features_extractor:
            value_modules.append(self.vf_features_extractor)
        value_ids = {id(p) for module in value_modules for p in module.parameters()}
        value_params = [p for p in self.parameters() if id(p) in value_ids]
        policy_params = [p for p in self.parameters() if id(p) not in value_ids]
        return policy_params, value_params


MlpPolicy = VPGPolicy


class CnnPolicy(VPGPolicy):
    """:class:`VPGPolicy` with SB3's NatureCNN on images (one per network: not shared)."""

    def __init__(self, *args: Any, features_extractor_class: type = NatureCNN, **kwargs: Any) -> None:
        super().__init__(*args, features_extractor_class=features_extractor_class, **kwargs)


class MultiInputPolicy(VPGPolicy):
    """:class:`VPGPolicy` for dict observations (SB3's CombinedExtractor, one per network)."""

    def __init__(self, *args: Any, features_extractor_class: type = CombinedExtractor, **kwargs: Any) -> None:
        super().__init__(*args, features_extractor_class=features_extractor_class, **kwargs)
