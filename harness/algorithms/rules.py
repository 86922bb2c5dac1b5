"""Hyperparameter rules: how each key of an entry is checked, per algorithm.

A :data:`Rule` takes the key and the value as written and returns the value normalised (``4e5``
to ``400000``) or raises :class:`~harness.cli.errors.ConfigError` naming the key, the value and what
is allowed. Each algorithm's :class:`~harness.algorithms.registry.AlgoSpec` names its rule set here (or in
its plug-in); a constructor argument without a rule is checked against the type of its default
(a bool, int, float or string), and one whose default is None must have a rule, as None says
nothing about the type (``tests/harness/config/test_entries.py`` checks both for every registered algorithm).

Plug-in authors build theirs from :data:`COMMON`, :data:`ON_POLICY` or :data:`OFF_POLICY` and
the rule constructors (:func:`integer`, :func:`number`, :func:`one_of`, :func:`optional`, ...).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import Any

from stable_baselines3.common.buffers import DictRolloutBuffer, ReplayBuffer, RolloutBuffer

from drqv2.buffers import FrameStackReplayBuffer
from drqv2.config import HYPERPARAM_CHECKS
from harness.cli.errors import ConfigError, as_config_error, check_int, choice_error

NOISE_TYPES = ("normal", "ornstein-uhlenbeck")
#: Replay buffers a file may name in ``replay_buffer_class``.
REPLAY_BUFFER_CLASSES: dict[str, type[ReplayBuffer]] = {
    "ReplayBuffer": ReplayBuffer,
    "FrameStackReplayBuffer": FrameStackReplayBuffer,
}
REPLAY_BUFFERS = tuple(REPLAY_BUFFER_CLASSES)
#: Rollout buffers a file may name in ``rollout_buffer_class``.
ROLLOUT_BUFFER_CLASSES: dict[str, type[RolloutBuffer]] = {
    "RolloutBuffer": RolloutBuffer,
    "DictRolloutBuffer": DictRolloutBuffer,
}
ROLLOUT_BUFFERS = tuple(ROLLOUT_BUFFER_CLASSES)


def is_number(value: Any) -> bool:
    """Whether ``value`` is a finite int or float (not a bool)."""
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def as_int(key: str, value: Any, minimum: int | None = None) -> int:
    """``value`` as an int (an integral float too), at least ``minimum``; ConfigError otherwise."""
    # A file's 4e5 is a float; an integral one is the integer it spells.
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    return check_int(f"hyperparameter {key}", value, minimum)


def as_float(
    key: str, value: Any, low: float | None = None, high: float | None = None, open_low: bool = False
) -> float:
    """``value`` as a float in ``[low, high]`` (``(low, high]`` with ``open_low``); ConfigError otherwise."""
    if not is_number(value):
        raise ConfigError(f"hyperparameter {key} must be a number, got {value!r} ({type(value).__name__})")
    x = float(value)
    too_low = low is not None and (x <= low if open_low else x < low)
    if too_low or (high is not None and x > high):
        left = "(" if open_low else "["
        interval = f"{left}{low if low is not None else '-inf'}, {high if high is not None else 'inf'}]"
        raise ConfigError(f"hyperparameter {key} must be in {interval}, got {x}")
    return x


def schedule(key: str, value: Any, open_low: bool = True) -> Any:
    """A positive number or rl-zoo's ``lin_<number>`` schedule string."""
    # rl-zoo's schedule strings: lin_<initial value>, decaying linearly to 0.
    if isinstance(value, str):
        match = re.fullmatch(r"lin_([0-9.eE+-]+)", value)
        if match is None:
            raise ConfigError(f"hyperparameter {key} must be a number or 'lin_<number>', got {value!r}")
        as_float(key, float(match.group(1)), 0.0, None, open_low=open_low)
        return value
    return as_float(key, value, 0.0, None, open_low=open_low)


def auto_or_number(key: str, value: Any) -> Any:
    """SAC-style ``ent_coef``: ``auto``, ``auto_<initial>`` or a number >= 0."""
    # SAC's ent_coef: "auto" or "auto_<initial value>" (learned, SB3 needs the value > 0), or a fixed number.
    if isinstance(value, str):
        match = re.fullmatch(r"auto(?:_([0-9.eE+-]+))?", value)
        if match is None:
            raise ConfigError(f"hyperparameter {key} must be a number, 'auto' or 'auto_<number>', got {value!r}")
        if match.group(1) is not None:
            try:
                initial = float(match.group(1))
            except ValueError:
                raise ConfigError(f"hyperparameter {key} must be 'auto_<number>', got {value!r}") from None
            as_float(key, initial, 0.0, open_low=True)
        return value
    return as_float(key, value, 0.0)


def target_entropy(key: str, value: Any) -> Any:
    """``auto`` or a number."""
    # SAC's target_entropy: "auto" (minus the action dimension) or a number.
    return value if value == "auto" else as_float(key, value)


def train_freq(key: str, value: Any) -> Any:
    """An int >= 1 or ``[n, "step" | "episode"]``."""
    if isinstance(value, list | tuple):
        if len(value) != 2 or value[1] not in ("step", "episode"):
            raise ConfigError(f"hyperparameter {key} must be an int or [n, 'step'|'episode'], got {value!r}")
        return [as_int(key, value[0], 1), value[1]]
    return as_int(key, value, 1)


def choice(key: str, value: Any, choices: tuple[str, ...]) -> str:
    """``value`` if it is one of ``choices``; a "did you mean" error otherwise."""
    if value not in choices:
        raise choice_error(f"hyperparameter {key}", value, choices)
    return str(value)


def mapping(key: str, value: Any) -> dict[str, Any]:
    """``value`` if it is a mapping."""
    if not isinstance(value, dict):
        raise ConfigError(f"hyperparameter {key} must be a mapping, got {value!r}")
    return value


#: A rule checks one hyperparameter: called with the key and the value, it returns the value
#: normalised (``4e5`` to ``400000``) or raises ConfigError naming the key, the value and what is allowed.
Rule = Callable[[str, Any], Any]


def integer(minimum: int | None = None) -> Rule:
    """Rule: an int of at least ``minimum``."""
    return lambda k, v: as_int(k, v, minimum)


def number(low: float | None = None, high: float | None = None, open_low: bool = False) -> Rule:
    """Rule: a finite number in ``[low, high]`` (``(low, high]`` with ``open_low``)."""
    return lambda k, v: as_float(k, v, low, high, open_low=open_low)


def one_of(choices: tuple[str, ...]) -> Rule:
    """Rule: one of ``choices``."""
    return lambda k, v: choice(k, v, choices)


def optional(rule: Rule) -> Rule:
    """Rule: None (SB3's "off"), or a value ``rule`` accepts."""
    # For keys whose SB3 default is None and means "off" (clip_range_vf, target_kl).
    return lambda k, v: None if v is None else rule(k, v)


def from_check(check: Callable[[Any], Any]) -> Rule:
    """Rule from a one-argument check that raises its own error type (DrQ-v2's), as a ConfigError."""

    # A check of drqv2 (its own error type, message unchanged) as a rule.
    def rule(key: str, value: Any) -> Any:
        with as_config_error():
            return check(value)

    return rule


#: Keys every algorithm has (or the harness reads for every algorithm).
COMMON: dict[str, Rule] = {
    "n_timesteps": integer(1),
    "n_envs": integer(1),
    "noise_type": one_of(NOISE_TYPES),
    "noise_std": number(0.0),
    "env_kwargs": optional(mapping),  # its keys are checked by wrappers.factory.check_env_kwargs
    "learning_rate": lambda k, v: schedule(k, v, open_low=False),
    "gamma": number(0.0, 1.0, open_low=True),
}

#: SB3's OnPolicyAlgorithm's keys that VPG, PPO and TRPO all take.
ON_POLICY: dict[str, Rule] = {
    **COMMON,
    "n_steps": integer(1),
    "gae_lambda": number(0.0, 1.0),
    "rollout_buffer_class": one_of(ROLLOUT_BUFFERS),
    "rollout_buffer_kwargs": mapping,
}

#: SB3's OffPolicyAlgorithm's keys (DDPG, TD3, SAC, DrQ-v2).
OFF_POLICY: dict[str, Rule] = {
    **COMMON,
    "batch_size": integer(2),
    "buffer_size": integer(1),
    "learning_starts": integer(0),
    "tau": number(0.0, 1.0),
    "train_freq": train_freq,
    "gradient_steps": integer(-1),
    "replay_buffer_class": one_of(REPLAY_BUFFERS),
    "replay_buffer_kwargs": mapping,  # and by FrameStackReplayBuffer's own check, see _check_replay_buffer
}


VPG: dict[str, Rule] = {
    **ON_POLICY,
    "ent_coef": number(0.0),
    "vf_learning_rate": number(0.0, open_low=True),
    "n_vf_steps": integer(1),
    "vf_batch_size": optional(integer(2)),
    "vf_lambda": number(0.0, 1.0),
    "max_grad_norm": optional(number(0.0, open_low=True)),
}

PPO: dict[str, Rule] = {
    **ON_POLICY,
    "batch_size": integer(2),
    "n_epochs": integer(1),
    "clip_range": schedule,
    "clip_range_vf": optional(schedule),
    "ent_coef": number(0.0),  # a float: "auto" is SAC's learned coefficient
    "vf_coef": number(0.0),
    "max_grad_norm": number(0.0, open_low=True),
    "target_kl": optional(number(0.0, open_low=True)),
}

TRPO: dict[str, Rule] = {
    **ON_POLICY,
    "batch_size": integer(2),
    "n_critic_updates": integer(1),
    "cg_max_steps": integer(1),
    "cg_damping": number(0.0),
    "line_search_shrinking_factor": number(0.0, 1.0, open_low=True),
    "line_search_max_iter": integer(1),
    "target_kl": number(0.0, open_low=True),  # TRPO's trust region: required, unlike PPO's early stop
}

DDPG: dict[str, Rule] = dict(OFF_POLICY)

TD3: dict[str, Rule] = {
    **OFF_POLICY,
    "policy_delay": integer(1),
    "target_policy_noise": number(0.0),
    "target_noise_clip": number(0.0),
}

SAC: dict[str, Rule] = {
    **OFF_POLICY,
    "ent_coef": auto_or_number,
    "target_update_interval": integer(1),
    "target_entropy": target_entropy,
}

DRQV2: dict[str, Rule] = {
    **OFF_POLICY,
    "n_steps": integer(1),
    # DrQ-v2's own keys: its checks, run here so a bad value stops before a run folder exists.
    **{key: from_check(check) for key, check in HYPERPARAM_CHECKS.items()},
}

#: sb3-contrib's TQC: SAC's keys and the quantiles it drops.
TQC: dict[str, Rule] = {
    **SAC,
    "top_quantiles_to_drop_per_net": integer(0),
}

#: sb3-contrib's CrossQ: no target networks (no tau, no target update), a delayed actor.
CROSSQ: dict[str, Rule] = {
    **{k: v for k, v in OFF_POLICY.items() if k != "tau"},
    "ent_coef": auto_or_number,
    "target_entropy": target_entropy,
    "policy_delay": integer(1),
}
