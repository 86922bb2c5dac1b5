"""VPG: vanilla policy gradient with GAE and a separately fitted value function.

The algorithm of OpenAI Spinning Up's ``vpg`` (Schulman et al. 2016's GAE policy gradient),
which the RMBench paper runs as its VPG: every update

1. computes GAE(``gae_lambda``) advantages on the rollout and normalises them over the batch
   (``normalize_advantage``);
2. takes **one** gradient step of ``-(log pi(a|s) * A).mean()`` (minus ``ent_coef`` times the
   entropy, 0 in the paper) on the whole rollout, with the policy's own optimizer at
   ``learning_rate`` (paper: Adam, 3e-4);
3. fits the value function to the rollout's returns with its own optimizer, ``n_vf_steps``
   steps (paper: 80) of mean squared error at ``vf_learning_rate`` (paper: 1e-3), full batch
   (``vf_batch_size=None``) or over shuffled minibatches.

The value targets are lambda-returns with ``vf_lambda``: 1.0 (the default) is the discounted
reward-to-go, bootstrapped where the rollout cuts an episode, as Spinning Up fits it; set it to
``gae_lambda`` for SB3's TD(lambda) targets. Differences from Spinning Up, each deliberate:

- time limits are truncations: SB3 bootstraps them with the value of the final observation
  (Spinning Up's ``last_val = 0`` there treats the time limit as the end of the world);
- several envs (``n_envs``) may fill one rollout, as in every SB3 on-policy algorithm;
- the advantage normalisation divides by the batch's standard deviation plus 1e-8 (Spinning
  Up divides by the standard deviation alone);
- gradients are not clipped unless ``max_grad_norm`` is set (Spinning Up clips nothing).

SB3's A2C cannot express this: it takes one step of a combined loss with one optimizer, so the
value function gets a single step per rollout at the policy's learning rate.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, TypeVar, cast

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, Schedule
from stable_baselines3.common.utils import explained_variance, obs_as_tensor, update_learning_rate

from vpg.policies import CnnPolicy, MlpPolicy, MultiInputPolicy, VPGPolicy

SelfVPG = TypeVar("SelfVPG", bound="VPG")


def lambda_returns(
    rewards: np.ndarray,
    values: np.ndarray,
    episode_starts: np.ndarray,
    last_values: np.ndarray,
    dones: np.ndarray,
    gamma: float,
    lam: float,
) -> np.ndarray:
    """TD(lambda) returns of a rollout, by the recursion SB3's rollout buffer uses for GAE.

    ``lam=1`` gives the discounted reward-to-go bootstrapped with ``last_values`` where the
    rollout ends mid-episode; ``lam=0`` gives one-step targets ``r + gamma * V(s')``.

    :param rewards: ``(n_steps, n_envs)`` rewards (time limits already bootstrapped by SB3).
    :param values: ``(n_steps, n_envs)`` value estimates of the visited states.
    :param episode_starts: ``(n_steps, n_envs)``, 1 where a step starts a new episode.
    :param last_values: ``(n_envs,)`` values of the observations after the rollout.
    :param dones: ``(n_envs,)``, whether the rollout's last step ended an episode.
    :return: ``(n_steps, n_envs)`` float32 returns.
    """
    n_steps = rewards.shape[0]
    advantages = np.zeros_like(rewards, dtype=np.float32)
    last = np.zeros(rewards.shape[1:], dtype=np.float32)
    for step in reversed(range(n_steps)):
        if step == n_steps - 1:
            next_non_terminal = 1.0 - dones.astype(np.float32)
            next_values = last_values
        else:
            next_non_terminal = 1.0 - episode_starts[step + 1]
            next_values = values[step + 1]
        delta = rewards[step] + gamma * next_values * next_non_terminal - values[step]
        last = delta + gamma * lam * next_non_terminal * last
        advantages[step] = last
    return np.asarray(advantages + values, dtype=np.float32)


class VPG(OnPolicyAlgorithm):
    """Vanilla policy gradient (Spinning Up's VPG): one policy step and ``n_vf_steps`` value steps per rollout.

    :param policy: ``MlpPolicy``, ``CnnPolicy``, ``MultiInputPolicy`` or a :class:`VPGPolicy` subclass.
    :param env: the environment (or its gym id).
    :param learning_rate: the policy optimizer's learning rate (or schedule of the remaining progress).
    :param n_steps: steps per env per rollout (a rollout is ``n_steps * n_envs`` transitions).
    :param gamma: discount factor.
    :param gae_lambda: the GAE lambda of the advantages.
    :param vf_learning_rate: the value optimizer's learning rate.
    :param n_vf_steps: value-function gradient steps per rollout (each over ``vf_batch_size``).
    :param vf_batch_size: value minibatch size; ``None``: the whole rollout (Spinning Up).
    :param vf_lambda: lambda of the value targets (1.0: discounted reward-to-go).
    :param normalize_advantage: normalise the advantages over the rollout.
    :param ent_coef: weight of the entropy bonus in the policy loss (0: none).
    :param max_grad_norm: clip each gradient step to this norm; ``None``: no clipping.
    :param use_sde: generalized state-dependent exploration (as in SB3).
    :param sde_sample_freq: resample the gSDE noise every this many steps (-1: once per rollout).
    :param rollout_buffer_class: rollout buffer (``None``: SB3's for the observation space).
    :param rollout_buffer_kwargs: its keyword arguments.
    :param stats_window_size: episodes in the logged running means.
    :param tensorboard_log: TensorBoard log folder.
    :param policy_kwargs: keyword arguments of the policy.
    :param verbose: 0 quiet, 1 training statistics, 2 debug.
    :param seed: random seed.
    :param device: torch device.
    :param _init_setup_model: build the networks now.
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {
        "MlpPolicy": MlpPolicy,
        "CnnPolicy": CnnPolicy,
        "MultiInputPolicy": MultiInputPolicy,
    }
    policy: VPGPolicy

    def __init__(
        self,
        policy: str | type[VPGPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 3e-4,
        n_steps: int = 2000,
        gamma: float = 0.99,
        gae_lambda: float = 0.95,
        vf_learning_rate: float = 1e-3,
        n_vf_steps: int = 80,
        vf_batch_size: int | None = None,
        vf_lambda: float = 1.0,
        normalize_advantage: bool = True,
        ent_coef: float = 0.0,
        max_grad_norm: float | None = None,
        use_sde: bool = False,
        sde_sample_freq: int = -1,
        rollout_buffer_class: type[RolloutBuffer] | None = None,
        rollout_buffer_kwargs: dict[str, Any] | None = None,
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
            n_steps=n_steps,
            gamma=gamma,
            gae_lambda=gae_lambda,
            ent_coef=ent_coef,
            vf_coef=0.0,  # no combined loss: the value function has its own optimizer
            max_grad_norm=math.inf if max_grad_norm is None else max_grad_norm,
            use_sde=use_sde,
            sde_sample_freq=sde_sample_freq,
            rollout_buffer_class=rollout_buffer_class,
            rollout_buffer_kwargs=rollout_buffer_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            policy_kwargs=policy_kwargs,
            verbose=verbose,
            seed=seed,
            device=device,
            _init_setup_model=False,
            supported_action_spaces=(spaces.Box, spaces.Discrete, spaces.MultiDiscrete, spaces.MultiBinary),
        )
        if not vf_learning_rate > 0:
            raise ValueError(f"vf_learning_rate must be > 0, got {vf_learning_rate}")
        if n_vf_steps < 1:
            raise ValueError(f"n_vf_steps must be >= 1, got {n_vf_steps}")
        if vf_batch_size is not None and vf_batch_size < 2:
            raise ValueError(f"vf_batch_size must be >= 2 or None (the whole rollout), got {vf_batch_size}")
        if not 0.0 <= vf_lambda <= 1.0:
            raise ValueError(f"vf_lambda must be in [0, 1], got {vf_lambda}")
        self.vf_learning_rate = float(vf_learning_rate)
        self.n_vf_steps = int(n_vf_steps)
        self.vf_batch_size = vf_batch_size
        self.vf_lambda = float(vf_lambda)
        self.normalize_advantage = normalize_advantage
        if _init_setup_model:
            self._setup_model()

    def _setup_model(self) -> None:
        super()._setup_model()
        if not isinstance(self.policy, VPGPolicy):
            raise TypeError(f"VPG needs a VPGPolicy (two optimizers), got {type(self.policy).__name__}")

    def _value_targets(self) -> None:
        # The buffer holds GAE(gae_lambda) returns; replace them by the vf_lambda returns before
        # get() flattens the arrays. The policy has not changed since the rollout, so the last
        # values are those collect_rollouts bootstrapped with.
        buffer = self.rollout_buffer
        if self.vf_lambda == self.gae_lambda:
            return
        with th.no_grad():
            last_values = self.policy.predict_values(obs_as_tensor(self._last_obs, self.device))  # type: ignore[arg-type]
        buffer.returns = lambda_returns(
            buffer.rewards,
            buffer.values,
            buffer.episode_starts,
            last_values.cpu().numpy().flatten(),
            np.asarray(self._last_episode_starts),
            self.gamma,
            self.vf_lambda,
        )

    def policy_loss(self, observations: Any, actions: th.Tensor, advantages: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """The policy-gradient loss ``-(log pi * A).mean() - ent_coef * entropy`` and the mean entropy.

        :param observations: the rollout's observations (tensor or dict of tensors).
        :param actions: the actions taken.
        :param advantages: their advantages (normalised here when ``normalize_advantage``).
        """
        if self.normalize_advantage and len(advantages) > 1:
            advantages = (advantages - advantages.mean()) / (advantages.std(unbiased=False) + 1e-8)
        distribution = self.policy.get_distribution(observations)
        log_prob = distribution.log_prob(actions)
        entropy = distribution.entropy()
        mean_entropy = -log_prob.mean() if entropy is None else entropy.mean()
        return -(log_prob * advantages).mean() - self.ent_coef * mean_entropy, mean_entropy

    def value_loss(self, observations: Any, returns: th.Tensor) -> th.Tensor:
        """Mean squared error of the value function against ``returns``."""
        return th.nn.functional.mse_loss(self.policy.predict_values(observations).flatten(), returns)

    def _step(self, optimizer: th.optim.Optimizer, loss: th.Tensor, params: list[th.nn.Parameter]) -> None:
        optimizer.zero_grad()
        loss.backward()  # type: ignore[no-untyped-call]
        if math.isfinite(self.max_grad_norm):
            th.nn.utils.clip_grad_norm_(params, self.max_grad_norm)
        optimizer.step()

    def train(self) -> None:
        """One policy step on the whole rollout, then ``n_vf_steps`` value steps."""
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        update_learning_rate(self.policy.value_optimizer, self.vf_learning_rate)
        self._value_targets()
        explained = explained_variance(self.rollout_buffer.values.flatten(), self.rollout_buffer.returns.flatten())
        policy_params, value_params = self.policy.parameter_groups()

        data = next(self.rollout_buffer.get(batch_size=None))
        actions = data.actions
        if isinstance(self.action_space, spaces.Discrete):
            actions = actions.long().flatten()
        loss, entropy = self.policy_loss(data.observations, actions, data.advantages)
        self._step(self.policy.optimizer, loss, policy_params)
        with th.no_grad():
            new_log_prob = self.policy.get_distribution(data.observations).log_prob(actions)
            approx_kl = th.mean(data.old_log_prob - new_log_prob).item()

        size = len(data.returns)
        batch = size if self.vf_batch_size is None else min(self.vf_batch_size, size)
        value_losses = []
        for _ in range(self.n_vf_steps):
            order = np.arange(size) if batch == size else np.random.permutation(size)
            for start in range(0, size - batch + 1, batch):
                index = th.as_tensor(order[start : start + batch], device=self.device)
                all_obs = cast(Any, data.observations)  # a dict of tensors for dict observation spaces
                observations = (
                    {key: obs[index] for key, obs in all_obs.items()} if isinstance(all_obs, dict) else all_obs[index]
                )
                value_loss = self.value_loss(observations, data.returns[index])
                self._step(self.policy.value_optimizer, value_loss, value_params)
                value_losses.append(value_loss.item())

        self._n_updates += 1
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/policy_loss", loss.item())
        self.logger.record("train/entropy", entropy.item())
        self.logger.record("train/approx_kl", approx_kl)
        self.logger.record("train/value_loss_first", value_losses[0])
        self.logger.record("train/value_loss", value_losses[-1])
        self.logger.record("train/explained_variance", explained)
        self.logger.record("train/vf_learning_rate", self.vf_learning_rate)
        if hasattr(self.policy, "log_std"):
            self.logger.record("train/std", th.exp(self.policy.log_std).mean().item())

    def learn(
        self: SelfVPG,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 1,
        tb_log_name: str = "VPG",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfVPG:
        """Train for ``total_timesteps`` agent steps (SB3's ``learn``, logged as ``VPG``)."""
        return super().learn(
            total_timesteps=total_timesteps,
            callback=callback,
            log_interval=log_interval,
            tb_log_name=tb_log_name,
            reset_num_timesteps=reset_num_timesteps,
            progress_bar=progress_bar,
        )

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        return ["policy", "policy.optimizer", "policy.value_optimizer"], []
