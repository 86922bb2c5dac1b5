"""Search spaces for ``-optimize``: one sampler per built-in algorithm, named by its registry entry.

A sampler writes hyperparameters in this project's YAML format (``gamma: 0.98``,
``policy_kwargs: {net_arch: [64, 64]}``, ``noise_type: normal``), never raw Optuna values like
rl-zoo's ``one_minus_gamma`` or ``batch_size_pow``: what a trial trained with is exactly what
``harness.config.entries`` validates, what the exported YAML holds and what ``--trial-id`` replays.

Keys given with ``-params`` are *pinned*: they are not searched (no Optuna parameter is
suggested for them) and keep the given value. ``-params policy_kwargs:...`` pins the whole
``policy_kwargs`` mapping, as it replaces the whole mapping when training.

The spaces are meant for this benchmark (125-step Jaco episodes at action repeat 2, small
per-trial budgets): discount factors between 0.9 and 0.999, networks from 64x64 to 400x300,
update-to-data ratio 1 for the off-policy methods (``gradient_steps`` follows ``train_freq``).
The on-policy three also search rl-zoo's ``normalize`` (observations of state vectors, rewards;
never images), the number of envs and the rollout size, and the initial log-std.
Choices that define an algorithm stay fixed: VPG keeps one full-batch policy step per rollout
and its reward-to-go value targets; DrQ-v2 keeps its augmentation and n-step returns of 1 to 5.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import optuna

from wrappers.registry import Modality

CategoricalChoice = bool | int | float | str | None


@dataclass
class Space:
    """What a sampler sees: the trial, the entry being tuned, and the pinned keys.

    :param trial: the Optuna trial (or ``optuna.trial.FixedTrial``).
    :param base: the validated hyperparameter entry the trial starts from.
    :param pinned: hyperparameters given with ``-params``; not searched.
    :param n_timesteps: the per-seed training budget of every trial (agent steps).
    :param modality: pixels or features (some choices depend on it).
    """

    trial: optuna.Trial | optuna.trial.FixedTrial
    base: Mapping[str, Any]
    pinned: Mapping[str, Any]
    n_timesteps: int
    modality: Modality
    values: dict[str, Any] = field(default_factory=dict)

    def free(self, key: str) -> bool:
        """Whether ``key`` is searched (its top-level key was not given with ``-params``)."""
        return key.split(".", 1)[0] not in self.pinned

    def _store(self, key: str, value: Any) -> Any:
        if "." in key:
            outer, inner = key.split(".", 1)
            nested = self.values.setdefault(outer, dict(self.base.get(outer) or {}))
            nested[inner] = value
        else:
            self.values[key] = value
        return value

    def current(self, key: str) -> Any:
        """The value ``key`` has in this trial: sampled, else pinned, else the entry's."""
        if "." in key:
            outer, inner = key.split(".", 1)
            for source in (self.values, self.pinned, self.base):
                if isinstance(source.get(outer), Mapping) and inner in source[outer]:
                    return source[outer][inner]
            return None
        for source in (self.values, self.pinned, self.base):
            if key in source:
                return source[key]
        return None

    def real(self, key: str, low: float, high: float, *, log: bool = False) -> Any:
        """A float in ``[low, high]`` (log-uniform with ``log``), unless ``key`` is pinned."""
        if not self.free(key):
            return self.current(key)
        return self._store(key, self.trial.suggest_float(key, low, high, log=log))

    def one_minus(self, key: str, low: float, high: float) -> Any:
        """``1 - x`` with ``x`` log-uniform in ``[low, high]`` (discounts, GAE lambdas)."""
        if not self.free(key):
            return self.current(key)
        # Rounded so 0.99 stays 0.99 in the YAML (1 - 0.01 is 0.99 exactly only in decimal).
        return self._store(key, round(1.0 - self.trial.suggest_float(f"one_minus_{key}", low, high, log=True), 10))

    def categorical(self, key: str, choices: Sequence[CategoricalChoice]) -> Any:
        """One of ``choices`` (plain values, stored as they are), unless ``key`` is pinned."""
        if not self.free(key):
            return self.current(key)
        return self._store(key, self.trial.suggest_categorical(key, list(choices)))

    def named(self, key: str, options: Mapping[str, Any]) -> Any:
        """One of ``options``' values, searched by name (lists and dicts cannot be Optuna choices)."""
        if not self.free(key):
            return self.current(key)
        name = self.trial.suggest_categorical(key, list(options))
        return self._store(key, options[str(name)])

    def choose(self, name: str, choices: Sequence[CategoricalChoice]) -> Any:
        """Suggest a searched number that is not itself a hyperparameter (not stored)."""
        return self.trial.suggest_categorical(name, list(choices))

    def derived(self, key: str, value: Any) -> None:
        """Set ``key`` from other values of this trial, unless it is pinned."""
        if self.free(key):
            self._store(key, value)


OFF_POLICY_NETS = {"small": [64, 64], "medium": [256, 256], "big": [400, 300]}
#: CrossQ's critic is wide by design; its actor stays at 256 x 256.
CROSSQ_NETS = {
    "medium": {"pi": [256, 256], "qf": [256, 256]},
    "wide": {"pi": [256, 256], "qf": [1024, 1024]},
}
ON_POLICY_NETS = {
    "small": {"pi": [64, 64], "vf": [64, 64]},
    "medium": {"pi": [256, 256], "vf": [256, 256]},
    "big": {"pi": [400, 300], "vf": [400, 300]},
}
#: rl-zoo's ``normalize`` (VecNormalize) choices: state vectors may normalise observations,
#: camera images never (harness.config.normalization), so pixel tasks choose reward scaling only.
NORMALIZE_FEATURES: dict[str, Any] = {
    "off": False,
    "obs": {"norm_obs": True, "norm_reward": False},
    "obs_reward": True,
}
NORMALIZE_PIXELS: dict[str, Any] = {"off": False, "reward": {"norm_obs": False, "norm_reward": True}}
#: Transitions per rollout (all envs together); ``n_steps`` is this divided by ``n_envs``.
ROLLOUT_SIZES = (512, 1024, 2048, 4096, 8192)


def _learning_starts(s: Space) -> None:
    # Choices that leave at least half the budget for learning: a trial whose updates never
    # start only measures the random policy.
    choices = [n for n in (100, 500, 1000, 2000, 5000, 10000) if n <= s.n_timesteps // 2] or [0]
    s.categorical("learning_starts", choices)


def _off_policy_common(s: Space) -> None:
    s.one_minus("gamma", 0.001, 0.1)
    s.real("learning_rate", 1e-4, 3e-3, log=True)
    s.categorical("batch_size", [64, 128, 256, 512])
    s.categorical("tau", [0.005, 0.01, 0.02, 0.05])
    train_freq = s.categorical("train_freq", [1, 2, 4, 8])
    s.derived("gradient_steps", train_freq)  # one update per collected step
    _learning_starts(s)
    s.named("policy_kwargs.net_arch", OFF_POLICY_NETS)


def sample_sac(s: Space) -> None:
    """SAC: rl-zoo's space (gamma, lr, batch, tau, train_freq, net) plus learning_starts and entropy."""
    _off_policy_common(s)
    s.categorical("ent_coef", ["auto", "auto_0.1", "auto_0.01"])


def sample_tqc(s: Space) -> None:
    """TQC: SAC's space plus the quantiles dropped per critic (rl-zoo's TQC space)."""
    sample_sac(s)
    s.categorical("top_quantiles_to_drop_per_net", [0, 1, 2, 3, 5])


def sample_crossq(s: Space) -> None:
    """CrossQ: no target networks (no tau); learning rate, batch, discount, actor delay, critic width."""
    s.one_minus("gamma", 0.001, 0.1)
    s.real("learning_rate", 1e-4, 3e-3, log=True)
    s.categorical("batch_size", [128, 256, 512])
    train_freq = s.categorical("train_freq", [1, 2, 4])
    s.derived("gradient_steps", train_freq)
    _learning_starts(s)
    s.categorical("policy_delay", [1, 3])
    s.named("policy_kwargs.net_arch", CROSSQ_NETS)
    s.categorical("ent_coef", ["auto", "auto_0.1", "auto_0.01"])


def _exploration_noise(s: Space) -> None:
    s.categorical("noise_type", ["normal", "ornstein-uhlenbeck"])
    s.real("noise_std", 0.05, 0.5)


def sample_td3(s: Space) -> None:
    """TD3: the off-policy space plus exploration noise and target-policy smoothing."""
    _off_policy_common(s)
    _exploration_noise(s)
    s.categorical("policy_delay", [1, 2, 3])
    s.categorical("target_policy_noise", [0.1, 0.2, 0.3])


def sample_ddpg(s: Space) -> None:
    """DDPG: the off-policy space plus exploration noise (rl-zoo reuses TD3's sampler)."""
    _off_policy_common(s)
    _exploration_noise(s)


def _rollout(s: Space, rollout_sizes: Sequence[int] = ROLLOUT_SIZES) -> None:
    # What every on-policy learner here shares: normalisation, envs per rollout, rollout size,
    # discounts, network and initial exploration (a larger std explores the reach targets more).
    s.named("normalize", NORMALIZE_FEATURES if s.modality is Modality.FEATURES else NORMALIZE_PIXELS)
    s.categorical("n_envs", [1, 2, 4, 8])
    if s.free("n_steps"):
        rollout = int(s.choose("rollout_size", list(rollout_sizes)))
        s.derived("n_steps", max(1, rollout // int(s.current("n_envs") or 1)))
    s.one_minus("gamma", 0.001, 0.1)
    s.one_minus("gae_lambda", 0.001, 0.1)
    s.named("policy_kwargs.net_arch", ON_POLICY_NETS)
    s.categorical("policy_kwargs.activation_fn", ["Tanh", "ReLU"])
    s.real("policy_kwargs.log_std_init", -2.0, 0.5)


def _batch_size(s: Space) -> None:
    # Minibatches no larger than one rollout (n_steps x n_envs), so every epoch sees all data.
    # The choices are fixed (Optuna cannot change a categorical's choices between trials) and
    # the value is clipped to the rollout; the trial's entry records the clipped value.
    batch_size = s.categorical("batch_size", [32, 64, 128, 256, 512])
    rollout = int(s.current("n_steps") or 1) * int(s.current("n_envs") or 1)
    if batch_size is not None and batch_size > rollout:
        s.derived("batch_size", rollout)


def sample_ppo(s: Space) -> None:
    """PPO: rl-zoo's space plus normalisation, envs, rollout size and initial log-std."""
    _rollout(s)
    _batch_size(s)
    s.real("learning_rate", 1e-5, 2e-3, log=True)
    s.categorical("n_epochs", [5, 10, 20])
    s.categorical("clip_range", [0.1, 0.2, 0.3])
    s.real("ent_coef", 1e-8, 1e-2, log=True)
    s.real("max_grad_norm", 0.3, 2.0)


def sample_trpo(s: Space) -> None:
    """TRPO: rl-zoo's space (critic lr and updates, CG steps, KL limit) plus the on-policy common space.

    sb3-contrib's TRPO has no entropy bonus, so none is searched.
    """
    _rollout(s)
    _batch_size(s)
    s.real("learning_rate", 1e-4, 3e-3, log=True)
    s.categorical("n_critic_updates", [5, 10, 20, 30])
    s.categorical("cg_max_steps", [10, 15, 25])
    s.real("target_kl", 0.001, 0.05, log=True)


def sample_vpg(s: Space) -> None:
    """VPG: the on-policy common space, the two learning rates, value steps and an entropy bonus.

    Not searched, because they make it VPG: one full-batch policy step per rollout, normalised
    advantages, value targets the discounted reward-to-go (``vpg/vpg.py``).
    """
    _rollout(s)
    s.real("learning_rate", 1e-5, 3e-3, log=True)
    s.real("vf_learning_rate", 1e-4, 3e-3, log=True)
    s.categorical("n_vf_steps", [20, 40, 80])
    s.categorical("ent_coef", [0.0, 1e-4, 1e-3, 1e-2])


def sample_drqv2(s: Space) -> None:
    """DrQ-v2 (pixels): step size, batch, n-step, target speed, exploration schedule, encoder width.

    The exploration schedule is ``linear(1.0, final, duration)`` with the duration a fraction of
    the trial budget, so it anneals within the trial at any budget. ``buffer_size`` is not
    searched: it is a memory decision (``hyperparams/default/drqv2.yml``), pin it with
    ``-params buffer_size:N`` for short trials.
    """
    s.real("learning_rate", 3e-5, 1e-3, log=True)
    s.categorical("batch_size", [128, 256, 512])
    s.categorical("n_steps", [1, 3, 5])
    s.categorical("tau", [0.005, 0.01, 0.02])
    s.one_minus("gamma", 0.001, 0.05)
    _learning_starts(s)
    if s.free("stddev_schedule"):
        final = s.choose("stddev_final", [0.05, 0.1, 0.2])
        duration = max(1, int(s.n_timesteps * float(s.choose("stddev_fraction", [0.25, 0.5, 1.0]))))
        s.derived("stddev_schedule", f"linear(1.0,{final},{duration})")
    s.categorical("policy_kwargs.feature_dim", [50, 100])


def sample(algo: str, space: Space) -> dict[str, Any]:
    """Sample one trial's hyperparameters for ``algo``: the searched values only (YAML format).

    :raises ConfigError: for an algorithm without a sampler (its registry entry has none).
    """
    from harness.algorithms import registry

    registry.get(algo).load_sampler()(space)
    return space.values
