"""DrQ-v2's networks as an SB3 policy: encoder, actor, double-Q critic and its target.

The layout is the reference's (facebookresearch/drqv2 ``drqv2.py``):

- :class:`DrQV2Encoder`: ``obs / 255 - 0.5``, then ``Conv(C->32, 3x3, stride 2)`` and three
  ``Conv(32->32, 3x3, stride 1)``, ReLU after each, no padding, flattened (the reference's
  ``(C, H, W)`` order; ``(H, W, C)`` under channels_last, read so by the trunks'
  :class:`FeaturesLinear`). Its output size is computed from the observation space
  (32 * 35 * 35 = 39200 for 84x84), not hard-coded.
- :class:`DrQV2Actor`: its own trunk ``Linear -> LayerNorm -> Tanh`` (``feature_dim``), an MLP
  (``net_arch``, 1024-1024 in the reference), ``tanh`` mean; the std comes from the schedule.
- :class:`DrQV2Critic`: its own trunk and two Q heads on ``cat(h, action)``.
- The target critic holds only trunk and heads: there is no target encoder and no target actor.

The encoder sits outside actor and critic (SB3's ``share_features_extractor`` would train it by
the actor loss, the opposite of DrQ-v2), and each part has its own Adam, so that ``train`` can
step the encoder with the critic loss only. ``normalize_images`` is False because the encoder
scales the pixels itself.
"""

from __future__ import annotations

from typing import Any

import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from torch import nn

from drqv2.errors import DrQV2ConfigError, check_int, did_you_mean

#: Precisions for the convolutions (``compute_dtype``): ``bfloat16`` runs them under autocast;
#: ``auto`` picks bfloat16 where the hardware computes it natively, else float32
#: (:func:`resolve_compute_dtype`).
COMPUTE_DTYPES = ("float32", "bfloat16", "auto")

#: The action clamp of the reference's ``TruncatedNormal`` (``[-1 + eps, 1 - eps]``).
_CLAMP_EPS = 1e-6


def check_compute_dtype(value: object) -> str:
    """Validate a ``compute_dtype`` setting.

    :raises DrQV2ConfigError: naming the value and the allowed ones.
    """
    if value not in COMPUTE_DTYPES:
        hint = did_you_mean(str(value), COMPUTE_DTYPES)
        raise DrQV2ConfigError(f"compute_dtype must be one of {list(COMPUTE_DTYPES)}, got {value!r}.{hint}")
    return str(value)


def native_bfloat16(device: th.device) -> bool:
    """Whether ``device`` computes bfloat16 convolutions natively (fast), not by emulation.

    CUDA: what ``torch.cuda.is_bf16_supported`` says (Ampere and newer). CPU: AMX or AVX-512
    BF16, as oneDNN needs for its bfloat16 kernels; elsewhere (AVX2-only CPUs) torch falls back
    to a reference convolution, measured 9x slower than float32 on one such CPU (an AMD EPYC,
    one 32-channel 3x3 conv at batch 256, channels_last, 1 thread: 1.58 s against 0.17 s).
    """
    if device.type == "cuda":
        return bool(th.cuda.is_bf16_supported())
    if device.type != "cpu":
        return False
    return bool(th.cpu._is_amx_tile_supported() or th.cpu._is_avx512_bf16_supported())


def resolve_compute_dtype(value: str, device: th.device) -> str:
    """``compute_dtype`` as run on ``device``: ``auto`` becomes ``bfloat16`` or ``float32``.

    :raises DrQV2ConfigError: for an unknown value.
    """
    value = check_compute_dtype(value)
    if value != "auto":
        return value
    return "bfloat16" if native_bfloat16(device) else "float32"


def weight_init(module: nn.Module) -> None:
    """The reference's ``utils.weight_init``: orthogonal weights, zero biases.

    Linear layers get gain 1, convolutions the ReLU gain (sqrt 2). Other modules (LayerNorm)
    keep PyTorch's defaults.
    """
    if isinstance(module, nn.Linear):
        nn.init.orthogonal_(module.weight.data)
        if module.bias is not None:
            module.bias.data.fill_(0.0)
    elif isinstance(module, nn.Conv2d | nn.ConvTranspose2d):
        nn.init.orthogonal_(module.weight.data, nn.init.calculate_gain("relu"))
        if module.bias is not None:
            module.bias.data.fill_(0.0)


def straight_through_clamp(x: th.Tensor, low: float, high: float) -> th.Tensor:
    """Clamp values but pass gradients through unchanged (the reference's ``_clamp``)."""
    return x - x.detach() + x.clamp(low, high).detach()


def sample_action(mu: th.Tensor, std: float, clip: float | None = None) -> th.Tensor:
    """Draw from the reference's ``TruncatedNormal(mu, std).sample(clip)``.

    ``mu + clamp(std * N(0, 1), -clip, clip)``, then clamped into ``(-1, 1)`` straight-through,
    so gradients reach ``mu`` as if there were no clamp.

    :param mu: the actor's mean, in [-1, 1].
    :param std: the standard deviation (from the schedule).
    :param clip: the noise clip (``stddev_clip``), or None for unclipped noise (exploration).
    """
    noise = th.randn_like(mu) * std
    if clip is not None:
        noise = noise.clamp(-clip, clip)
    return straight_through_clamp(mu + noise, -1.0 + _CLAMP_EPS, 1.0 - _CLAMP_EPS)


def _conv_output_size(size: int, n_layers: int) -> int:
    size = (size - 3) // 2 + 1  # 3x3, stride 2, no padding
    return size - 2 * (n_layers - 1)  # 3x3, stride 1, no padding


class DrQV2Encoder(BaseFeaturesExtractor):
    """The DrQ-v2 conv encoder on channel-first uint8 (or 0-255 float) images.

    :param observation_space: a channel-first image ``Box`` ``(C, H, W)``.
    :param n_filters: channels of every conv layer (32 in the reference).
    :param n_layers: conv layers: one with stride 2, the rest stride 1 (4 in the reference).
    :raises DrQV2ConfigError: for a non-image space or an image too small for the layers.
    """

    def __init__(self, observation_space: spaces.Space[Any], n_filters: int = 32, n_layers: int = 4) -> None:
        if not isinstance(observation_space, spaces.Box) or len(observation_space.shape) != 3:
            raise DrQV2ConfigError(f"DrQV2Encoder needs a (C, H, W) image Box, got {observation_space}")
        channels, height, width = observation_space.shape
        if channels > min(height, width):
            raise DrQV2ConfigError(
                f"DrQV2Encoder needs channel-first images (C, H, W), got shape {observation_space.shape}"
            )
        for name, value in (("n_filters", n_filters), ("n_layers", n_layers)):
            check_int(f"features_extractor_kwargs {name}", value)
        if min(_conv_output_size(height, n_layers), _conv_output_size(width, n_layers)) < 1:
            raise DrQV2ConfigError(f"images of {height}x{width} are too small for {n_layers} conv layers")
        # In-place ReLUs: the same values and gradients, without a new activation tensor per
        # layer (192 -> 170 ms for one 32-channel conv + ReLU forward and backward at batch 256).
        layers: list[nn.Module] = [nn.Conv2d(channels, n_filters, 3, stride=2), nn.ReLU(inplace=True)]
        for _ in range(n_layers - 1):
            layers += [nn.Conv2d(n_filters, n_filters, 3, stride=1), nn.ReLU(inplace=True)]
        convnet = nn.Sequential(*layers)
        with th.no_grad():  # the output size for these images, never hard-coded
            out_shape = convnet(th.zeros(1, channels, height, width)).shape[1:]
        super().__init__(observation_space, int(out_shape.numel()))
        self.convnet = convnet
        #: ``(C, H, W)`` of the last conv's output, the features before flattening.
        self.output_chw: tuple[int, int, int] = (int(out_shape[0]), int(out_shape[1]), int(out_shape[2]))
        #: Set by :meth:`DrQV2Policy.set_compute`; the defaults are plain fp32, NCHW.
        self.compute_dtype = "float32"
        self.channels_last = False
        self.apply(weight_init)

    def forward(self, observations: th.Tensor) -> th.Tensor:
        """Scale to ``[-0.5, 0.5]`` and encode; returns float32 ``(N, features_dim)``."""
        # One pass from uint8 into the conv's memory format, then the reference's x / 255 - 0.5 in
        # place: the same values bit for bit as float(), /, - and a layout copy, in a third of
        # the time (117 -> 40 ms for a 256 x 9 x 84 x 84 batch, channels_last, 2 threads).
        memory_format = th.channels_last if self.channels_last else th.contiguous_format
        x = observations.to(dtype=th.float32, memory_format=memory_format, copy=True)
        x = x.div_(255.0).sub_(0.5)
        # Autocast covers only the convolutions (nearly all of the FLOPs); trunks, heads and
        # losses stay fp32.
        with th.autocast(device_type=x.device.type, dtype=th.bfloat16, enabled=self.compute_dtype == "bfloat16"):
            h: th.Tensor = self.convnet(x).float()
        if self.channels_last:
            # NHWC memory flattened as it lies, (H, W, C) order: a view, where flatten() in
            # (C, H, W) order would copy the 256 x 39200 batch forward and its gradient backward
            # (38 ms per update here). The trunks' FeaturesLinear reads its weight in this order.
            return h.permute(0, 2, 3, 1).flatten(1)
        return h.flatten(1)

    @property
    def feature_order(self) -> str:
        """``chw`` (the reference's flatten order) or ``hwc`` (channels_last: NHWC memory as it lies)."""
        return "hwc" if self.channels_last else "chw"


class FeaturesLinear(nn.Linear):
    """The trunks' first layer: a Linear on encoder features flattened in either order.

    Its weight is always stored in the reference's order (columns for features flattened from
    ``(C, H, W)``), so checkpoints, the reference's arithmetic and either memory format agree.
    When the encoder hands over ``(H, W, C)``-ordered features (channels_last), it permutes its
    weight to match: one copy of the 50 x 39200 weight instead of one of the 256 x 39200
    activations, forward and backward (a trunk's forward and backward: 94 -> 52 ms here). The
    products are the same up to float32 summation order (about 1e-6 relative).
    """

    def __init__(self, in_features: int, out_features: int) -> None:
        super().__init__(in_features, out_features)
        #: ``(C, H, W)`` when the features arrive in ``(H, W, C)`` order; None for ``(C, H, W)``.
        self.hwc_from: tuple[int, int, int] | None = None

    def forward(self, features: th.Tensor) -> th.Tensor:
        """``features @ W.T + b``, ``W`` read in the order the features arrive in."""
        if self.hwc_from is None:
            return super().forward(features)
        c, h, w = self.hwc_from
        weight = self.weight.view(self.out_features, c, h, w).permute(0, 2, 3, 1).reshape(self.out_features, -1)
        return nn.functional.linear(features, weight, self.bias)


def _trunk(repr_dim: int, feature_dim: int) -> nn.Sequential:
    return nn.Sequential(FeaturesLinear(repr_dim, feature_dim), nn.LayerNorm(feature_dim), nn.Tanh())


class DrQV2Actor(nn.Module):
    """Deterministic mean of the DrQ-v2 policy, on encoder features.

    :param repr_dim: the encoder's output size.
    :param action_dim: the action size.
    :param feature_dim: the trunk's output size (50 in the reference).
    :param net_arch: hidden layer widths of the policy MLP ([1024, 1024] in the reference).
    """

    def __init__(self, repr_dim: int, action_dim: int, feature_dim: int, net_arch: list[int]) -> None:
        super().__init__()
        self.trunk = _trunk(repr_dim, feature_dim)
        self.policy = _mlp(feature_dim, net_arch, action_dim)
        self.apply(weight_init)

    def forward(self, features: th.Tensor) -> th.Tensor:
        """Return the mean action ``tanh(mlp(trunk(features)))``."""
        return th.tanh(self.policy(self.trunk(features)))


class DrQV2Critic(nn.Module):
    """Two Q functions sharing one trunk, on encoder features and an action.

    :param repr_dim: the encoder's output size.
    :param action_dim: the action size.
    :param feature_dim: the trunk's output size.
    :param net_arch: hidden layer widths of each Q head.
    """

    def __init__(self, repr_dim: int, action_dim: int, feature_dim: int, net_arch: list[int]) -> None:
        super().__init__()
        self.trunk = _trunk(repr_dim, feature_dim)
        self.q1 = _mlp(feature_dim + action_dim, net_arch, 1)
        self.q2 = _mlp(feature_dim + action_dim, net_arch, 1)
        self.apply(weight_init)

    def forward(self, features: th.Tensor, actions: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """Return ``(Q1, Q2)``, each ``(N, 1)``."""
        h_action = th.cat([self.trunk(features), actions], dim=-1)
        return self.q1(h_action), self.q2(h_action)


def _mlp(in_dim: int, net_arch: list[int], out_dim: int) -> nn.Sequential:
    layers: list[nn.Module] = []
    for width in net_arch:
        layers += [nn.Linear(in_dim, width), nn.ReLU()]
        in_dim = width
    layers.append(nn.Linear(in_dim, out_dim))
    return nn.Sequential(*layers)


class DrQV2Policy(BasePolicy):
    """Encoder, actor, critic and target critic of DrQ-v2, with one optimizer per part.

    :param observation_space: a channel-first image ``Box`` (SB3 transposes channel-last envs).
    :param action_space: a ``Box``; actions are produced in [-1, 1] and rescaled to its bounds.
    :param lr_schedule: the learning rate schedule (SB3's, of the remaining progress).
    :param net_arch: hidden widths of the actor MLP and of each Q head.
    :param feature_dim: the width of the actor's and the critic's trunk.
    :param features_extractor_class: the encoder class.
    :param features_extractor_kwargs: its keyword arguments (``n_filters``, ``n_layers``).
    :param normalize_images: must stay False: the encoder scales pixels itself.
    :param optimizer_class: the optimizer of each part (Adam, as the reference).
    :param optimizer_kwargs: extra optimizer arguments (the reference uses Adam's defaults).
    :raises DrQV2ConfigError: for ``normalize_images=True`` or a bad width.
    """

    features_extractor: BaseFeaturesExtractor

    def __init__(
        self,
        observation_space: spaces.Space[Any],
        action_space: spaces.Space[Any],
        lr_schedule: Schedule,
        net_arch: list[int] | None = None,
        feature_dim: int = 50,
        features_extractor_class: type[BaseFeaturesExtractor] = DrQV2Encoder,
        features_extractor_kwargs: dict[str, Any] | None = None,
        normalize_images: bool = False,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
    ) -> None:
        if normalize_images:
            raise DrQV2ConfigError(
                "normalize_images must be False for DrQ-v2: its encoder computes obs / 255 - 0.5 itself"
            )
        if not isinstance(action_space, spaces.Box):
            raise DrQV2ConfigError(f"DrQ-v2 needs a continuous Box action space, got {action_space}")
        net_arch = [1024, 1024] if net_arch is None else list(net_arch)
        for width in [feature_dim, *net_arch]:
            check_int("policy_kwargs feature_dim and each net_arch width", width)
        super().__init__(
            observation_space,
            action_space,
            features_extractor_class,
            features_extractor_kwargs,
            normalize_images=False,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
            squash_output=True,  # actions live in [-1, 1]; predict() rescales them to the bounds
        )
        self.net_arch = net_arch
        self.feature_dim = feature_dim
        action_dim = int(action_space.shape[0])
        self.features_extractor = self.make_features_extractor()
        repr_dim = self.features_extractor.features_dim
        self.actor = DrQV2Actor(repr_dim, action_dim, feature_dim, net_arch)
        self.critic = DrQV2Critic(repr_dim, action_dim, feature_dim, net_arch)
        self.critic_target = DrQV2Critic(repr_dim, action_dim, feature_dim, net_arch)
        self.critic_target.load_state_dict(self.critic.state_dict())
        # The target is only ever changed by Polyak averaging, never by an optimizer.
        self.critic_target.requires_grad_(False)
        self.encoder_optimizer = self._make_optimizer(self.features_extractor, lr_schedule)
        self.actor_optimizer = self._make_optimizer(self.actor, lr_schedule)
        self.critic_optimizer = self._make_optimizer(self.critic, lr_schedule)
        #: The exploration std for non-deterministic actions; the algorithm sets it from its
        #: schedule before each rollout step (predict itself never advances a schedule).
        self.exploration_std = 1.0

    def _make_optimizer(self, module: nn.Module, lr_schedule: Schedule) -> th.optim.Optimizer:
        # As SB3's policies: the class is any torch optimizer taking (params, lr=..., **kwargs).
        return self.optimizer_class(  # type: ignore[call-arg]
            module.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs
        )

    @property
    def encoder(self) -> BaseFeaturesExtractor:
        """The shared conv encoder (SB3's ``features_extractor``)."""
        return self.features_extractor

    @property
    def optimizers(self) -> list[th.optim.Optimizer]:
        """The encoder, actor and critic optimizers, in that order."""
        return [self.encoder_optimizer, self.actor_optimizer, self.critic_optimizer]

    def set_compute(self, compute_dtype: str, channels_last: bool) -> None:
        """Choose the convolutions' precision and memory format (numerics only, not the maths).

        :param compute_dtype: ``float32``, ``bfloat16`` (autocast around the convolutions), or
            ``auto`` (bfloat16 where this policy's device computes it natively).
        :param channels_last: keep conv inputs and weights in NHWC memory format (faster with
            oneDNN on CPU, including AMX bfloat16 kernels).
        :raises DrQV2ConfigError: for an unknown ``compute_dtype``.
        """
        encoder = self.features_extractor
        if not isinstance(encoder, DrQV2Encoder):
            return
        encoder.compute_dtype = resolve_compute_dtype(compute_dtype, self.device)
        encoder.channels_last = bool(channels_last)
        # Changes strides only; values, names and optimizer bindings stay the same tensors.
        memory_format = th.channels_last if channels_last else th.contiguous_format
        encoder.to(memory_format=memory_format)  # type: ignore[call-overload]  # torch's stubs omit it
        # The trunks read the features in the order the encoder now flattens them in.
        for critic_or_actor in (self.actor, self.critic, self.critic_target):
            first = critic_or_actor.trunk[0]
            if isinstance(first, FeaturesLinear):
                first.hwc_from = encoder.output_chw if encoder.feature_order == "hwc" else None

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            lr_schedule=self._dummy_schedule,
            net_arch=self.net_arch,
            feature_dim=self.feature_dim,
            features_extractor_class=self.features_extractor_class,
            features_extractor_kwargs=self.features_extractor_kwargs,
            optimizer_class=self.optimizer_class,
            optimizer_kwargs=self.optimizer_kwargs,
        )
        return data

    def forward(self, obs: th.Tensor, deterministic: bool = False) -> th.Tensor:
        """Same as :meth:`_predict`."""
        return self._predict(obs, deterministic=deterministic)

    def _predict(self, observation: PyTorchObs, deterministic: bool = False) -> th.Tensor:
        # The reference acts on the un-augmented observation; evaluation uses the mean.
        if not isinstance(observation, th.Tensor):
            raise TypeError("DrQ-v2 takes image observations, not dicts")
        mu: th.Tensor = self.actor(self.features_extractor(observation))
        if deterministic:
            return mu
        # Exploration noise is not clipped (clip=None), only the action is clamped into (-1, 1).
        return sample_action(mu, self.exploration_std, clip=None)

    def set_training_mode(self, mode: bool) -> None:
        """Train or eval mode for every part (there is no BatchNorm or dropout; kept for SB3)."""
        self.train(mode)


#: The policy name DrQ-v2 takes in ``policy="CnnPolicy"``.
CnnPolicy = DrQV2Policy
