"""Vanilla policy gradient as the RMBench paper runs it (Spinning Up's VPG), on SB3's on-policy base.

:class:`VPG` takes one policy-gradient step per rollout with its own optimizer and fits the value
function with a second optimizer for ``n_vf_steps`` steps at ``vf_learning_rate``.
"""

from vpg.policies import CnnPolicy, MlpPolicy, MultiInputPolicy, VPGPolicy
from vpg.vpg import VPG, lambda_returns

__all__ = ["VPG", "CnnPolicy", "MlpPolicy", "MultiInputPolicy", "VPGPolicy", "lambda_returns"]
