"""SAC on randomly shifted replay batches: DrQ with K = M = 1, which is RAD's random translation.

References: Kostrikov, Yarats and Fergus 2020, "Image Augmentation Is All You Need: Regularizing
Deep Reinforcement Learning from Pixels" (DrQ, https://arxiv.org/abs/2004.13649); Laskin et al.
2020, "Reinforcement Learning with Augmented Data" (RAD, https://arxiv.org/abs/2004.14990).

What differs from SB3's SAC, and nothing else: every batch an update samples from the replay
buffer has its image observations and its image next observations shifted before SAC's losses
see it. The shift is DrQ's: replicate-pad by ``augmentation_pad`` pixels (4 for 84x84), crop back
to the original size at a random integer offset, drawn independently per sample, and for the
observations independently of the next observations. The critic, actor and entropy-coefficient
losses of the update all use that one shifted batch (DrQ's K = M = 1: one augmented copy for the
Q-target, one for the Q-estimate). ``augmentation_pad: 0`` is SAC exactly, random draws included.

Where it is not DrQ's reference: SB3's SAC policies give the actor and the critic each their own
encoder (``share_features_extractor=False``), each trained by its own loss, where DrQ shares one
encoder that only the critic trains; the other hyperparameters are the harness's SAC ones.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeAlias, TypeVar, cast

import torch as th
from gymnasium import spaces
from stable_baselines3 import SAC
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.noise import ActionNoise
from stable_baselines3.common.preprocessing import is_image_space, is_image_space_channels_first
from stable_baselines3.common.type_aliases import (
    DictReplayBufferSamples,
    GymEnv,
    MaybeCallback,
    ReplayBufferSamples,
    Schedule,
)
from stable_baselines3.common.vec_env import VecNormalize
from stable_baselines3.sac.policies import SACPolicy

from drqv2.augmentation import RandomShiftsAug, check_pad

SelfDrQSAC = TypeVar("SelfDrQSAC", bound="DrQSAC")
#: What SB3's replay buffers return from ``sample``: flat or dict observations.
Samples: TypeAlias = ReplayBufferSamples | DictReplayBufferSamples
Observations: TypeAlias = th.Tensor | dict[str, th.Tensor]


def is_shiftable(space: spaces.Space[Any]) -> bool:
    """Whether observations of ``space`` are channel-first images, the ``(C, H, W)`` the shift needs.

    SB3 transposes channel-last image envs (``VecTransposeImage``) before the algorithm sees
    them, so an image space here is channel-first unless SB3 could not tell it was an image.
    """
    return is_image_space(space) and is_image_space_channels_first(space)  # type: ignore[arg-type]


class DrQSAC(SAC):
    """SAC whose replay batches are randomly shifted images (see the module docstring).

    Takes SB3's :class:`~stable_baselines3.SAC` arguments, with the same defaults, and one more:

    :param augmentation_pad: the largest shift in pixels, on each axis (DrQ's 4 for 84x84
        images); 0 turns the augmentation off.
    :raises DrQV2ConfigError: for a pad that is not an integer >= 0.
    :raises ValueError: (when the model is set up) for an augmentation on observations without
        a channel-first uint8 image: a ``Box`` image, or a ``Dict`` with at least one.
    """

    def __init__(
        self,
        policy: str | type[SACPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 3e-4,
        buffer_size: int = 1_000_000,
        learning_starts: int = 100,
        batch_size: int = 256,
        tau: float = 0.005,
        gamma: float = 0.99,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = 1,
        action_noise: ActionNoise | None = None,
        replay_buffer_class: type[ReplayBuffer] | None = None,
        replay_buffer_kwargs: dict[str, Any] | None = None,
        optimize_memory_usage: bool = False,
        n_steps: int = 1,
        ent_coef: str | float = "auto",
        target_update_interval: int = 1,
        target_entropy: str | float = "auto",
        augmentation_pad: int = 4,
        use_sde: bool = False,
        sde_sample_freq: int = -1,
        use_sde_at_warmup: bool = False,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "auto",
        _init_setup_model: bool = True,
    ) -> None:
        super().__init__(
            policy,
            env,
            learning_rate=learning_rate,
            buffer_size=buffer_size,
            learning_starts=learning_starts,
            batch_size=batch_size,
            tau=tau,
            gamma=gamma,
            train_freq=train_freq,
            gradient_steps=gradient_steps,
            action_noise=action_noise,
            replay_buffer_class=replay_buffer_class,
            replay_buffer_kwargs=replay_buffer_kwargs,
            optimize_memory_usage=optimize_memory_usage,
            n_steps=n_steps,
            ent_coef=ent_coef,
            target_update_interval=target_update_interval,
            target_entropy=target_entropy,
            use_sde=use_sde,
            sde_sample_freq=sde_sample_freq,
            use_sde_at_warmup=use_sde_at_warmup,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            policy_kwargs=policy_kwargs,
            verbose=verbose,
            seed=seed,
            device=device,
            # Set up below, once the pad it needs is known.
            _init_setup_model=False,
        )
        # A plain attribute, so that save() stores it and load() restores it before _setup_model.
        self.augmentation_pad = check_pad(augmentation_pad)
        if _init_setup_model:
            self._setup_model()

    def _setup_model(self) -> None:
        super()._setup_model()
        # Dict observations keep their vectors as they are; only their image entries shift.
        self._image_keys: tuple[str, ...] = ()
        if isinstance(self.observation_space, spaces.Dict):
            self._image_keys = tuple(k for k, s in self.observation_space.spaces.items() if is_shiftable(s))
            has_image = bool(self._image_keys)
        else:
            has_image = is_shiftable(self.observation_space)
        if self.augmentation_pad > 0 and not has_image:
            # Shifting a state vector would be meaningless; refuse rather than train plain SAC silently.
            raise ValueError(
                f"DrQSAC shifts channel-first uint8 images, and {self.observation_space} has none; "
                "use SAC, or augmentation_pad=0"
            )
        # "crop" is DrQ's exact integer crop of the replicate-padded image, on uint8 (SB3's policy
        # scales to [0, 1] after); DrQ-v2's bilinear "grid_sample" differs by rounding only and
        # is slower on the CPU (drqv2/augmentation.py).
        self.augmentation = RandomShiftsAug(self.augmentation_pad, mode="crop")

    def augment(self, samples: Samples) -> Samples:
        """Shift the images of a replay batch: observations and next observations independently.

        Actions, rewards, dones, discounts and the non-image entries of dict observations are
        returned as they are. With ``augmentation_pad`` 0 the batch is returned unchanged, and no
        random numbers are drawn.
        """
        if self.augmentation_pad == 0:
            return samples
        # Two calls, two independent draws of shifts.
        obs, next_obs = self._shift(samples.observations), self._shift(samples.next_observations)
        # _shift returns the kind it is given (a tensor, or a dict), which mypy cannot follow
        # through the union of the two sample types.
        return samples._replace(observations=obs, next_observations=next_obs)  # type: ignore[arg-type]

    def _shift(self, obs: Observations) -> Observations:
        if isinstance(obs, dict):
            return {k: self.augmentation(v) if k in self._image_keys else v for k, v in obs.items()}
        shifted: th.Tensor = self.augmentation(obs)
        return shifted

    def train(self, gradient_steps: int, batch_size: int = 64) -> None:
        """SAC's update (``SAC.train``), on replay batches shifted by :meth:`augment`."""
        buffer = self.replay_buffer
        if buffer is None:  # _setup_model makes it; a subclass that skips it lands here
            raise RuntimeError("DrQ-SAC trains from the replay buffer that _setup_model makes, and there is none")
        # SAC.train reads its batches only through self.replay_buffer.sample. A stand-in whose
        # samples come back shifted, in place for this update only, augments every buffer
        # class alike (SB3's, FrameStackReplayBuffer, dict buffers) and is never seen by what
        # outlives the update (saving the model or the buffer, checkpoints, load_replay_buffer).
        self.replay_buffer = cast(ReplayBuffer, _AugmentedSampling(buffer, self.augment))
        try:
            super().train(gradient_steps, batch_size)
        finally:
            self.replay_buffer = buffer

    def learn(
        self: SelfDrQSAC,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str = "DrQSAC",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfDrQSAC:
        """Train for ``total_timesteps`` steps (``SAC.learn``; TensorBoard runs named ``DrQSAC``)."""
        return super().learn(
            total_timesteps=total_timesteps,
            callback=callback,
            log_interval=log_interval,
            tb_log_name=tb_log_name,
            reset_num_timesteps=reset_num_timesteps,
            progress_bar=progress_bar,
        )

    def _excluded_save_params(self) -> list[str]:
        # Rebuilt from augmentation_pad and the observation space by _setup_model on load.
        return [*super()._excluded_save_params(), "augmentation", "_image_keys"]


class _AugmentedSampling:
    """A replay buffer as ``SAC.train`` sees it inside :meth:`DrQSAC.train`: shifted samples.

    :param buffer: the model's replay buffer; every other attribute is read from it.
    :param augment: what each sampled batch goes through.
    """

    def __init__(self, buffer: ReplayBuffer, augment: Callable[[Samples], Samples]) -> None:
        self._buffer = buffer
        self._augment = augment

    def sample(self, batch_size: int, env: VecNormalize | None = None) -> Samples:
        """``buffer.sample(batch_size, env)``, augmented."""
        return self._augment(self._buffer.sample(batch_size, env=env))

    def __getattr__(self, name: str) -> Any:
        # Only reached for names this class lacks: a future SAC.train reading, say,
        # replay_buffer.n_steps gets the buffer's.
        return getattr(self._buffer, name)
