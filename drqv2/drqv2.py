"""DrQ-v2 (Yarats et al. 2021) on SB3's ``OffPolicyAlgorithm``.

Reference: facebookresearch/drqv2 @ c0c650b (``drqv2.py``, ``utils.py``). What follows it exactly:

- Each update augments ``obs`` and ``next_obs`` with independent random shifts, encodes ``obs``
  with gradients and ``next_obs`` without, with the same online encoder (no target encoder).
- Critic: target ``r + (1 - done) * gamma^n * min(Q1', Q2')(next, a')`` with ``a'`` from the
  *online* actor at the scheduled std, noise clipped at ``stddev_clip`` (no target actor);
  loss ``MSE(Q1, y) + MSE(Q2, y)``; one backward steps the critic *and the encoder*, which no
  other loss trains.
- Actor: on the detached features of the same batch (computed before the encoder stepped), a
  clipped-noise action, loss ``-min(Q1, Q2)``; only the actor steps.
- Target critic: Polyak update with ``tau`` (0.01) after every update.
- Exploration: uniform random actions for the first ``learning_starts`` agent steps, then the
  actor's mean plus unclipped Gaussian noise of the scheduled std (in agent steps); evaluation
  (``deterministic=True``) uses the mean.
- One update every 2 agent steps (``train_freq=2``, ``gradient_steps=1``), batch 256, three Adams
  at lr 1e-4, n-step 3, gamma 0.99.

``prefetch=True`` draws the next batch on a background thread while the update runs (the
reference overlaps through its DataLoader workers); what that changes is declared in
:mod:`drqv2.prefetch`.

Numerics that differ from the reference's arithmetic (not its maths): ``compute_dtype``
bfloat16 runs the convolutions under autocast; ``channels_last`` flattens the encoder's output in
``(H, W, C)`` order and the trunks read their (reference-ordered) weight in that order
(:class:`~drqv2.policies.FeaturesLinear`), which changes only float32 summation order (trunk
outputs within about 1e-6 relative of the reference's, ``tests/drqv2/test_drqv2.py``).

Where SB3's loop differs by construction: the first update comes at agent step 2002 (SB3 trains
once ``num_timesteps > learning_starts``), the reference's at 2000.
"""

from __future__ import annotations

from typing import Any, ClassVar, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import NStepReplayBuffer, ReplayBuffer
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.noise import ActionNoise
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, ReplayBufferSamples, Schedule
from stable_baselines3.common.utils import polyak_update
from torch.nn import functional

from drqv2.augmentation import RandomShiftsAug
from drqv2.buffers import FrameStackReplayBuffer
from drqv2.config import HYPERPARAM_CHECKS
from drqv2.errors import DrQV2ConfigError, check_int
from drqv2.policies import CnnPolicy, DrQV2Actor, DrQV2Critic, DrQV2Policy, sample_action
from drqv2.prefetch import BatchPrefetcher
from drqv2.schedules import ScheduleSpec, parse_schedule

SelfDrQV2 = TypeVar("SelfDrQV2", bound="DrQV2")


class DrQV2(OffPolicyAlgorithm):
    """DrQ-v2: DDPG-style actor-critic from pixels with random-shift augmentation.

    :param policy: ``"CnnPolicy"`` (or a :class:`~drqv2.policies.DrQV2Policy` subclass).
    :param env: the env (frame-stacked images; SB3 transposes channel-last ones).
    :param learning_rate: the learning rate of all three Adams (a number or SB3 schedule).
    :param buffer_size: replay capacity in transitions.
    :param learning_starts: agent steps of uniform random actions before the first update
        (the reference's 4000 seed frames at action repeat 2).
    :param batch_size: transitions per update.
    :param tau: the Polyak coefficient of the target critic.
    :param gamma: the discount.
    :param train_freq: update every ``train_freq`` agent steps.
    :param gradient_steps: updates each time.
    :param replay_buffer_class: default :class:`~drqv2.buffers.FrameStackReplayBuffer`; SB3's
        ``NStepReplayBuffer`` works too, ``ReplayBuffer`` only with ``n_steps=1``.
    :param replay_buffer_kwargs: its keyword arguments (``frame_stack`` for the default one);
        ``n_steps`` and ``gamma`` are filled in from this algorithm's.
    :param n_steps: the n of n-step returns.
    :param stddev_schedule: the exploration std by agent step: a number, or
        ``"linear(init,final,duration)"`` (see :mod:`drqv2.schedules`).
    :param stddev_clip: the clip of the noise in the critic target and the actor loss.
    :param augmentation_pad: the random shift in pixels (0: no augmentation).
    :param augmentation_mode: ``"grid_sample"`` (the reference's bilinear sampling) or ``"crop"``
        (the same shifts as an exact integer crop on uint8: faster, equal up to rounding).
    :param compute_dtype: ``"float32"``, ``"bfloat16"`` (autocast for the convolutions) or
        ``"auto"``: bfloat16 where the device computes it natively (AMX or AVX-512 BF16 CPUs,
        Ampere and newer GPUs), float32 elsewhere. A saved ``auto`` is resolved again where
        the model is loaded; :attr:`compute_dtype_in_use` says what runs.
    :param channels_last: NHWC memory format for the convolutions (faster on CPU with oneDNN).
    :param prefetch: draw the next replay batch on a background thread during each update
        (needs :class:`~drqv2.buffers.FrameStackReplayBuffer`; see :mod:`drqv2.prefetch`).
    :param stats_window_size: episodes averaged in the rollout logs.
    :param tensorboard_log: the TensorBoard folder, if any.
    :param policy_kwargs: the policy's arguments (``feature_dim``, ``net_arch``, ...).
    :param verbose: 0, 1 or 2.
    :param seed: the random seed.
    :param device: the torch device.
    :param _init_setup_model: build the networks now (SB3's loading sets False).
    :raises DrQV2ConfigError: for invalid settings.
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"CnnPolicy": CnnPolicy}
    policy: DrQV2Policy
    encoder: BaseFeaturesExtractor
    actor: DrQV2Actor
    critic: DrQV2Critic
    critic_target: DrQV2Critic

    def __init__(
        self,
        policy: str | type[DrQV2Policy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 1e-4,
        buffer_size: int = 1_000_000,
        learning_starts: int = 2000,
        batch_size: int = 256,
        tau: float = 0.01,
        gamma: float = 0.99,
        train_freq: int | tuple[int, str] = 2,
        gradient_steps: int = 1,
        replay_buffer_class: type[ReplayBuffer] | None = None,
        replay_buffer_kwargs: dict[str, Any] | None = None,
        n_steps: int = 3,
        stddev_schedule: ScheduleSpec = "linear(1.0,0.1,500000)",
        stddev_clip: float = 0.3,
        augmentation_pad: int = 4,
        augmentation_mode: str = "grid_sample",
        compute_dtype: str = "float32",
        channels_last: bool = False,
        prefetch: bool = False,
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
            learning_rate,
            buffer_size,
            learning_starts,
            batch_size,
            tau,
            gamma,
            train_freq,
            gradient_steps,
            action_noise=None,
            replay_buffer_class=replay_buffer_class,
            replay_buffer_kwargs=replay_buffer_kwargs,
            optimize_memory_usage=False,
            n_steps=n_steps,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            seed=seed,
            sde_support=False,
            supported_action_spaces=(spaces.Box,),
            support_multi_env=True,
        )
        self.stddev_schedule: Any = stddev_schedule
        self.stddev_clip = stddev_clip
        self.augmentation_pad = augmentation_pad
        self.augmentation_mode = augmentation_mode
        self.compute_dtype = compute_dtype
        self.channels_last = channels_last
        self.prefetch = prefetch
        # The indices of the batch drawn ahead, kept through save/load (drqv2.prefetch).
        self._prefetched_indices: np.ndarray | None = None
        self._prefetcher: BatchPrefetcher | None = None
        if _init_setup_model:
            self._setup_model()

    # ------------------------------------------------------------------ setup

    @property
    def compute_dtype_in_use(self) -> str:
        """The convolutions' precision on this device (``compute_dtype`` with ``auto`` resolved)."""
        return str(getattr(self.policy.features_extractor, "compute_dtype", self.compute_dtype))

    def _check_settings(self) -> None:
        # Run on construction *and* on load (SB3's load and rl-zoo's resume overwrite
        # attributes with raw values, e.g. a schedule string, before calling _setup_model).
        for key, check in HYPERPARAM_CHECKS.items():
            setattr(self, key, check(getattr(self, key)))
        self.stddev_schedule = parse_schedule(self.stddev_schedule)
        check_int("n_steps", self.n_steps)

    def _replay_buffer_setup(self) -> tuple[type[ReplayBuffer], dict[str, Any]]:
        buffer_class = self.replay_buffer_class or FrameStackReplayBuffer
        kwargs = dict(self.replay_buffer_kwargs)
        if issubclass(buffer_class, FrameStackReplayBuffer | NStepReplayBuffer):
            # The buffer computes the n-step return, so it must use this algorithm's n and gamma.
            for key, value in (("n_steps", self.n_steps), ("gamma", self.gamma)):
                if kwargs.setdefault(key, value) != value:
                    raise DrQV2ConfigError(
                        f"replay_buffer_kwargs {key}={kwargs[key]!r} differs from the algorithm's {key}={value!r}; "
                        f"set {key} once"
                    )
        elif self.n_steps > 1:
            raise DrQV2ConfigError(
                f"replay_buffer_class {buffer_class.__name__} has no n-step returns; use FrameStackReplayBuffer "
                f"or NStepReplayBuffer, or n_steps=1"
            )
        return buffer_class, kwargs

    def _setup_model(self) -> None:
        # OffPolicyAlgorithm._setup_model, except that the default replay is the frame-storing
        # one and n_steps/gamma reach a custom buffer (SB3 would only warn and drop them).
        self._check_settings()
        self._setup_lr_schedule()
        self.set_random_seed(self.seed)
        buffer_class, buffer_kwargs = self._replay_buffer_setup()
        self.replay_buffer_class = buffer_class
        if self.replay_buffer is None:
            self.replay_buffer = buffer_class(
                self.buffer_size,
                self.observation_space,
                self.action_space,
                device=self.device,
                n_envs=self.n_envs,
                optimize_memory_usage=False,
                **buffer_kwargs,
            )
        self.policy = self.policy_class(  # type: ignore[assignment]
            self.observation_space, self.action_space, self.lr_schedule, **self.policy_kwargs
        )
        self.policy = self.policy.to(self.device)
        self.policy.set_compute(self.compute_dtype, self.channels_last)
        self.policy.exploration_std = float(self.stddev_schedule(self.num_timesteps))
        self._convert_train_freq()
        self._create_aliases()
        self.augmentation = RandomShiftsAug(self.augmentation_pad, self.augmentation_mode)
        if self.prefetch and not issubclass(buffer_class, FrameStackReplayBuffer):
            raise DrQV2ConfigError(
                f"prefetch needs replay_buffer_class FrameStackReplayBuffer, got {buffer_class.__name__}"
            )

    def _create_aliases(self) -> None:
        self.encoder = self.policy.encoder
        self.actor = self.policy.actor
        self.critic = self.policy.critic
        self.critic_target = self.policy.critic_target

    def _setup_learn(
        self,
        total_timesteps: int,
        callback: MaybeCallback = None,
        reset_num_timesteps: bool = True,
        tb_log_name: str = "run",
        progress_bar: bool = False,
    ) -> tuple[int, BaseCallback]:
        # learn() resets the envs in these two cases; tell the replay, so that no n-step window
        # runs from the old episodes into the new ones (the frame buffer would also see it).
        if (reset_num_timesteps or self._last_obs is None) and isinstance(self.replay_buffer, FrameStackReplayBuffer):
            self.replay_buffer.mark_segment_ends()
        return super()._setup_learn(total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar)

    # ------------------------------------------------------------------ acting

    def _sample_action(
        self,
        learning_starts: int,
        action_noise: ActionNoise | None = None,
        n_envs: int = 1,
    ) -> tuple[np.ndarray, np.ndarray]:
        # The std follows the agent-step count here, in the learner, so that predict() calls
        # from evaluation never advance it. Before learning_starts SB3 draws uniform actions.
        self.policy.exploration_std = float(self.stddev_schedule(self.num_timesteps))
        return super()._sample_action(learning_starts, action_noise, n_envs)

    # ------------------------------------------------------------------ learning

    def _target_q(self, replay_data: ReplayBufferSamples, next_obs: th.Tensor, std: float) -> th.Tensor:
        """The TD target ``r + (1 - done) * discount * min(Q1', Q2')(next, a')``, without gradients.

        ``r`` is the n-step return and ``discount`` ``gamma^n`` from the buffer (``gamma`` when
        it gives none); ``a'`` comes from the online actor with clipped noise.
        """
        discounts = replay_data.discounts if replay_data.discounts is not None else self.gamma
        with th.no_grad():
            next_features = self.encoder(next_obs)  # the online encoder: there is no target one
            next_actions = sample_action(self.actor(next_features), std, self.stddev_clip)
            target_q1, target_q2 = self.critic_target(next_features, next_actions)
            target: th.Tensor = replay_data.rewards + (1.0 - replay_data.dones) * discounts * th.min(
                target_q1, target_q2
            )
        return target

    def _critic_step(
        self, obs: th.Tensor, replay_data: ReplayBufferSamples, next_obs: th.Tensor, std: float
    ) -> tuple[th.Tensor, dict[str, float]]:
        """One critic and encoder step on augmented float batches.

        :return: the features of ``obs`` from before the step (for the actor) and the metrics.
        """
        features = self.encoder(obs)
        target_q = self._target_q(replay_data, next_obs, std)
        q1, q2 = self.critic(features, replay_data.actions)
        critic_loss = functional.mse_loss(q1, target_q) + functional.mse_loss(q2, target_q)
        self.policy.encoder_optimizer.zero_grad(set_to_none=True)
        self.policy.critic_optimizer.zero_grad(set_to_none=True)
        th.autograd.backward(critic_loss)
        self.policy.critic_optimizer.step()
        self.policy.encoder_optimizer.step()
        metrics = {
            "critic_loss": critic_loss.item(),
            "critic_q1": q1.mean().item(),
            "critic_target_q": target_q.mean().item(),
        }
        return features, metrics

    def _actor_step(self, features: th.Tensor, std: float) -> dict[str, float]:
        """One actor step on (detached) encoder features."""
        features = features.detach()
        actions = sample_action(self.actor(features), std, self.stddev_clip)
        # The critic's weight gradients from this loss would be discarded (the reference zeroes
        # them before the next critic step); not computing them gives the same result, faster.
        self.critic.requires_grad_(False)
        try:
            q1, q2 = self.critic(features, actions)
        finally:
            self.critic.requires_grad_(True)
        actor_loss = -th.min(q1, q2).mean()
        self.policy.actor_optimizer.zero_grad(set_to_none=True)
        th.autograd.backward(actor_loss)
        self.policy.actor_optimizer.step()
        return {"actor_loss": actor_loss.item()}

    def _batch_prefetcher(self) -> BatchPrefetcher:
        # Built on first use and rebuilt when load_replay_buffer replaced the buffer, which can
        # put any pickled buffer here: _setup_model checked only the class it builds.
        if not isinstance(self.replay_buffer, FrameStackReplayBuffer):
            raise DrQV2ConfigError(
                f"prefetch needs a FrameStackReplayBuffer, the replay buffer is {type(self.replay_buffer).__name__}"
            )
        if self._prefetcher is None or self._prefetcher.buffer is not self.replay_buffer:
            if self._prefetcher is not None:
                self._prefetcher.close()
            self._prefetcher = BatchPrefetcher(self.replay_buffer)
        return self._prefetcher

    def _next_batch(self, batch_size: int) -> ReplayBufferSamples:
        if self.replay_buffer is None:  # _setup_model makes it; a subclass that skips it lands here
            raise RuntimeError("DrQ-v2 samples from the replay buffer that _setup_model makes, and there is none")
        if not self.prefetch:
            return self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)
        saved, self._prefetched_indices = self._prefetched_indices, None
        return self._batch_prefetcher().take(batch_size, self._vec_normalize_env, saved)

    def train(self, gradient_steps: int, batch_size: int = 256) -> None:
        """Do ``gradient_steps`` DrQ-v2 updates from replay (see the module docstring)."""
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizers)
        std = float(self.stddev_schedule(self.num_timesteps))
        totals: dict[str, float] = {}
        for _ in range(gradient_steps):
            self._n_updates += 1
            replay_data = self._next_batch(batch_size)
            if self.prefetch:
                self._batch_prefetcher().start(batch_size, self._vec_normalize_env)
            # uint8 from the replay; the augmentation works on the 0-255 scale before the encoder
            # normalises (grid_sample in float, crop still in uint8). Independent shifts for each.
            obs = self.augmentation(replay_data.observations)
            next_obs = self.augmentation(replay_data.next_observations)
            features, metrics = self._critic_step(obs, replay_data, next_obs, std)
            metrics.update(self._actor_step(features, std))
            polyak_update(self.critic.parameters(), self.critic_target.parameters(), self.tau)
            for key, value in metrics.items():
                totals[key] = totals.get(key, 0.0) + value
        if self.prefetch:
            # Nothing may read the buffer while the env steps add to it; the waiting batch's
            # indices are what a checkpoint saves.
            self._prefetched_indices = self._batch_prefetcher().wait()
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/stddev", std)
        for key, value in totals.items():
            self.logger.record(f"train/{key}", value / max(gradient_steps, 1))

    def learn(
        self: SelfDrQV2,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str = "DrQV2",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfDrQV2:
        """Train for ``total_timesteps`` agent steps (see ``OffPolicyAlgorithm.learn``)."""
        return super().learn(
            total_timesteps=total_timesteps,
            callback=callback,
            log_interval=log_interval,
            tb_log_name=tb_log_name,
            reset_num_timesteps=reset_num_timesteps,
            progress_bar=progress_bar,
        )

    # ------------------------------------------------------------------ saving

    def _excluded_save_params(self) -> list[str]:
        # Aliases of policy parts (saved in the policy's state dict) and the stateless augmenter.
        # The prefetcher (a thread) is rebuilt on use; the indices of its waiting batch are saved.
        excluded = ["encoder", "actor", "critic", "critic_target", "augmentation", "_prefetcher"]
        return [*super()._excluded_save_params(), *excluded]

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        state_dicts = ["policy", "policy.encoder_optimizer", "policy.actor_optimizer", "policy.critic_optimizer"]
        return state_dicts, []
