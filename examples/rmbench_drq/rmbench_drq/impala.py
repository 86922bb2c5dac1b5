"""The IMPALA CNN (Espeholt et al. 2018, https://arxiv.org/abs/1802.01561, Fig. 3 "large") as an SB3 features extractor.

Per stage (channels 16, 32, 32): a 3x3 convolution, a 3x3 max-pool of stride 2, two residual
blocks (relu, conv 3x3, relu, conv 3x3, plus the input); then relu, flatten, a linear layer to
``features_dim`` and relu. Padding keeps the size through each convolution and the pool halves
it, rounding up, as the reference's ``"same"`` padding does (84 -> 42 -> 21 -> 11).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import torch as th
from gymnasium import spaces
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn


class ResidualBlock(nn.Module):
    """IMPALA's pre-activation residual block: ``x + conv(relu(conv(relu(x))))``, shape kept.

    :param channels: input and output channels.
    """

    def __init__(self, channels: int) -> None:
        super().__init__()
        self.conv0 = nn.Conv2d(channels, channels, kernel_size=3, padding=1)
        self.conv1 = nn.Conv2d(channels, channels, kernel_size=3, padding=1)

    def forward(self, x: th.Tensor) -> th.Tensor:
        """Apply the block to an ``(N, channels, H, W)`` batch."""
        # Not in-place: x is also the skip connection.
        out: th.Tensor = x + self.conv1(th.relu(self.conv0(th.relu(x))))
        return out


def impala_stage(in_channels: int, out_channels: int) -> nn.Sequential:
    """One IMPALA stage: conv 3x3, max-pool 3x3 stride 2 (halving H and W), two residual blocks."""
    return nn.Sequential(
        nn.Conv2d(in_channels, out_channels, kernel_size=3, padding=1),
        nn.MaxPool2d(kernel_size=3, stride=2, padding=1),
        ResidualBlock(out_channels),
        ResidualBlock(out_channels),
    )


class ImpalaCNN(BaseFeaturesExtractor):
    """IMPALA's residual CNN encoder for channel-first images.

    It does not scale its input: SB3's policies divide uint8 images by 255 before calling the
    extractor (``normalize_images=True``, their default), so scaling here would do it twice.

    :param observation_space: a ``Box`` of shape ``(C, H, W)`` (SB3 transposes channel-last
        image envs before the policy sees them; frame stacks are channels, ``C = 3 * k``).
    :param features_dim: the width of the output (the linear layer after the stages).
    :param channels: the output channels of each stage; IMPALA's ``(16, 32, 32)``.
    :raises ValueError: for a space that is not a 3-D ``Box``, or empty or non-positive ``channels``.
    """

    def __init__(
        self,
        observation_space: spaces.Box,
        features_dim: int = 256,
        channels: Sequence[int] = (16, 32, 32),
    ) -> None:
        if not isinstance(observation_space, spaces.Box) or len(observation_space.shape) != 3:
            raise ValueError(f"ImpalaCNN needs a (C, H, W) Box observation space, got {observation_space}")
        # A YAML list arrives as a list; stored as a tuple, as the signature documents.
        stages = tuple(int(c) for c in channels)
        if not stages or min(stages) < 1:
            raise ValueError(f"ImpalaCNN channels must be one or more positive integers, got {channels!r}")
        super().__init__(observation_space, features_dim)
        self.channels = stages
        widths = (observation_space.shape[0], *stages)
        self.cnn = nn.Sequential(
            *(impala_stage(a, b) for a, b in itertools.pairwise(widths)),
            nn.ReLU(),
            nn.Flatten(),
        )
        # The flattened size by a dry run, as SB3's NatureCNN does: no pooling arithmetic to drift.
        with th.no_grad():
            n_flatten = self.cnn(th.zeros(1, *observation_space.shape)).shape[1]
        self.linear = nn.Sequential(nn.Linear(n_flatten, features_dim), nn.ReLU())

    def forward(self, observations: th.Tensor) -> th.Tensor:
        """Encode an ``(N, C, H, W)`` float batch (already scaled by the policy) to ``(N, features_dim)``."""
        features: th.Tensor = self.linear(self.cnn(observations))
        return features
