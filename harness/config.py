"""Hyperparameter files: loading, safe parsing of overrides, and validation before training.

The format is rl-baselines3-zoo's (one YAML per algorithm, one entry per task, a ``default``
entry), with three fixes:

- no ``eval()``: ``policy_kwargs`` is a YAML mapping (or rl-zoo's ``"dict(...)"`` string, read
  by :func:`parse_value`, which accepts literals and a whitelist of names only);
- every key is checked against the algorithm's constructor (with "did you mean"), and types and
  ranges are checked, before any env is built or folder written;
- YAML floats like ``3e-4`` parse as numbers (PyYAML's YAML 1.1 reads them as strings).
"""

from __future__ import annotations

import ast
import importlib.resources
import inspect
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.buffers import DictRolloutBuffer, ReplayBuffer, RolloutBuffer

from drqv2 import DrQV2
from drqv2.buffers import FrameStackReplayBuffer, check_buffer_kwargs
from drqv2.config import HYPERPARAM_CHECKS
from harness import normalization
from harness.algos import get_algo
from harness.errors import ConfigError, as_config_error, check_int, choice_error
from harness.run_record import read_yaml
from wrappers.factory import check_env_kwargs
from wrappers.registry import Modality, TaskSpec


def _bundled_hyperparams_dir() -> Path:
    # The files ship as package data of the code-free package ``hyperparams`` (top level in the
    # repo, beside harness/ in a wheel install); a parent-of-harness path breaks in a wheel.
    root = importlib.resources.files("hyperparams")
    if not isinstance(root, Path):
        raise ConfigError(f"the bundled hyperparams package must be on the file system, found {root!r}")
    return root


HYPERPARAMS_DIR = _bundled_hyperparams_dir()
PROTOCOLS = ("default", "paper")

#: Keys the harness consumes itself (the rest go to the algorithm's constructor).
HARNESS_KEYS = frozenset(
    {
        "n_timesteps",
        "n_envs",
        "policy",
        "policy_kwargs",
        "env_kwargs",
        "noise_type",
        "noise_std",
        "normalize",
        "normalize_kwargs",
    }
)

#: rl-zoo keys we do not take, and what to use instead (one place per job).
REJECTED_KEYS = {
    "frame_stack": "set env_kwargs: {frame_stack: k}; frames are stacked inside the env",
    "env_wrapper": "the wrapper stack is fixed by wrappers.make_env; set env_kwargs",
    "vec_env_wrapper": "the wrapper stack is fixed by wrappers.make_env; set env_kwargs",
    "callback": "callbacks come from the CLI flags",
    "monitor_kwargs": "the monitor records every episode already",
    "action_noise": "set noise_type (normal, ornstein-uhlenbeck) and noise_std",
}

#: Constructor arguments the harness sets from CLI flags, never from a hyperparameter file.
_CLI_OWNED = frozenset({"env", "seed", "verbose", "device", "tensorboard_log", "_init_setup_model"})

ACTIVATIONS = ("Tanh", "ReLU", "ELU", "GELU", "LeakyReLU", "SiLU")
OPTIMIZERS = ("Adam", "AdamW", "RMSprop", "SGD")
FEATURES_EXTRACTORS = ("NatureCNN", "FlattenExtractor", "CombinedExtractor")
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


# --------------------------------------------------------------------------- parsing


class _Loader(yaml.SafeLoader):
    """SafeLoader that also reads ``1e-3`` and ``4e5`` as floats (YAML 1.2 behaviour)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+][0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def load_yaml(path: Path) -> Any:
    """Read a hyperparameter or sweep file: :func:`harness.run_record.read_yaml` with the float-friendly loader.

    :raises ConfigError: naming the file when it is missing or not valid YAML.
    """
    return read_yaml(path, _Loader)


_SAFE_NAMES = {"True": True, "False": False, "None": None}


def _literal(node: ast.AST, text: str) -> Any:
    if isinstance(node, ast.Constant):
        return node.value
    if isinstance(node, ast.List | ast.Tuple):
        return [_literal(e, text) for e in node.elts]
    if isinstance(node, ast.Dict):
        return {_literal(k, text): _literal(v, text) for k, v in zip(node.keys, node.values, strict=True) if k}
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        value = _literal(node.operand, text)
        if isinstance(value, int | float) and not isinstance(value, bool):
            return -value if isinstance(node.op, ast.USub) else value
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict" and not node.args:
        return {kw.arg: _literal(kw.value, text) for kw in node.keywords if kw.arg is not None}
    if isinstance(node, ast.Attribute):
        # rl-zoo writes activation_fn=nn.ReLU; keep the class *name*, resolved by a whitelist later.
        return node.attr
    if isinstance(node, ast.Name) and node.id in _SAFE_NAMES:
        return _SAFE_NAMES[node.id]
    raise ConfigError(
        f"unsupported expression {ast.unparse(node)!r} in {text!r}: only literals, dict(...) and nn.<Name>"
    )


def parse_value(text: str) -> Any:
    """Parse a value given on the command line, without ``eval``.

    ``dict(net_arch=[64, 64], activation_fn=nn.ReLU)`` (rl-zoo style) is read as a literal with
    class names kept as strings; anything else is read as YAML (``1e-3``, ``[1, step]``,
    ``{net_arch: [64]}``, ``true``, ``lin_3e-4``).

    :raises ConfigError: for a ``dict(...)`` string that holds anything but literals.
    """
    stripped = text.strip()
    if stripped.startswith("dict("):
        try:
            tree = ast.parse(stripped, mode="eval")
        except SyntaxError:
            raise ConfigError(f"cannot parse {text!r}") from None
        return _literal(tree.body, text)
    try:
        return yaml.load(stripped, Loader=_Loader)
    except yaml.YAMLError:
        return stripped


def parse_key_values(pairs: list[str] | None, flag: str) -> dict[str, Any]:
    """Parse ``key:value`` arguments (``-params``, ``--env-kwargs``) into a dict.

    :raises ConfigError: for an item without ``:``.
    """
    out: dict[str, Any] = {}
    for pair in pairs or []:
        key, sep, value = pair.partition(":")
        if not sep or not key:
            raise ConfigError(f"{flag} takes key:value pairs, got {pair!r}")
        out[key] = parse_value(value)
    return out


# --------------------------------------------------------------------------- validation


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _as_int(key: str, value: Any, minimum: int | None = None) -> int:
    # A file's 4e5 is a float; an integral one is the integer it spells.
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    return check_int(f"hyperparameter {key}", value, minimum)


def _as_float(
    key: str, value: Any, low: float | None = None, high: float | None = None, open_low: bool = False
) -> float:
    if not _is_number(value):
        raise ConfigError(f"hyperparameter {key} must be a number, got {value!r} ({type(value).__name__})")
    number = float(value)
    too_low = low is not None and (number <= low if open_low else number < low)
    if too_low or (high is not None and number > high):
        left = "(" if open_low else "["
        interval = f"{left}{low if low is not None else '-inf'}, {high if high is not None else 'inf'}]"
        raise ConfigError(f"hyperparameter {key} must be in {interval}, got {number}")
    return number


def _schedule(key: str, value: Any, open_low: bool = True) -> Any:
    # rl-zoo's schedule strings: lin_<initial value>, decaying linearly to 0.
    if isinstance(value, str):
        match = re.fullmatch(r"lin_([0-9.eE+-]+)", value)
        if match is None:
            raise ConfigError(f"hyperparameter {key} must be a number or 'lin_<number>', got {value!r}")
        _as_float(key, float(match.group(1)), 0.0, None, open_low=open_low)
        return value
    return _as_float(key, value, 0.0, None, open_low=open_low)


def _auto_or_number(key: str, value: Any) -> Any:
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
            _as_float(key, initial, 0.0, open_low=True)
        return value
    return _as_float(key, value, 0.0)


def _target_entropy(key: str, value: Any) -> Any:
    # SAC's target_entropy: "auto" (minus the action dimension) or a number.
    return value if value == "auto" else _as_float(key, value)


def _train_freq(key: str, value: Any) -> Any:
    if isinstance(value, list | tuple):
        if len(value) != 2 or value[1] not in ("step", "episode"):
            raise ConfigError(f"hyperparameter {key} must be an int or [n, 'step'|'episode'], got {value!r}")
        return [_as_int(key, value[0], 1), value[1]]
    return _as_int(key, value, 1)


def _choice(key: str, value: Any, choices: tuple[str, ...]) -> str:
    if value not in choices:
        raise choice_error(f"hyperparameter {key}", value, choices)
    return str(value)


def _mapping(key: str, value: Any) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise ConfigError(f"hyperparameter {key} must be a mapping, got {value!r}")
    return value


#: A rule checks one hyperparameter: called with the key and the value, it returns the value
#: normalised (``4e5`` to ``400000``) or raises ConfigError naming the key, the value and what is allowed.
Rule = Callable[[str, Any], Any]


def _int(minimum: int | None = None) -> Rule:
    return lambda k, v: _as_int(k, v, minimum)


def _float(low: float | None = None, high: float | None = None, open_low: bool = False) -> Rule:
    return lambda k, v: _as_float(k, v, low, high, open_low=open_low)


def _one_of(choices: tuple[str, ...]) -> Rule:
    return lambda k, v: _choice(k, v, choices)


def _optional(rule: Rule) -> Rule:
    # For keys whose SB3 default is None and means "off" (clip_range_vf, target_kl).
    return lambda k, v: None if v is None else rule(k, v)


def _lower(check: Callable[[Any], Any]) -> Rule:
    # A check of drqv2 (its own error type, message unchanged) as a rule.
    def rule(key: str, value: Any) -> Any:
        with as_config_error():
            return check(value)

    return rule


#: Keys every algorithm has (or the harness reads for every algorithm).
_COMMON: dict[str, Rule] = {
    "n_timesteps": _int(1),
    "n_envs": _int(1),
    "noise_type": _one_of(NOISE_TYPES),
    "noise_std": _float(0.0),
    "env_kwargs": _optional(_mapping),  # its keys are checked by wrappers.factory.check_env_kwargs
    "learning_rate": lambda k, v: _schedule(k, v, open_low=False),
    "gamma": _float(0.0, 1.0, open_low=True),
}

#: SB3's OnPolicyAlgorithm's keys that VPG, PPO and TRPO all take.
_ON_POLICY: dict[str, Rule] = {
    **_COMMON,
    "n_steps": _int(1),
    "gae_lambda": _float(0.0, 1.0),
    "rollout_buffer_class": _one_of(ROLLOUT_BUFFERS),
    "rollout_buffer_kwargs": _mapping,
}

#: SB3's OffPolicyAlgorithm's keys (DDPG, TD3, SAC, DrQ-v2).
_OFF_POLICY: dict[str, Rule] = {
    **_COMMON,
    "batch_size": _int(2),
    "buffer_size": _int(1),
    "learning_starts": _int(0),
    "tau": _float(0.0, 1.0),
    "train_freq": _train_freq,
    "gradient_steps": _int(-1),
    "replay_buffer_class": _one_of(REPLAY_BUFFERS),
    "replay_buffer_kwargs": _mapping,  # and by FrameStackReplayBuffer's own check, see _check_replay_buffer
}

#: Each algorithm's rules, by ``--algo`` name. A constructor argument without a rule is checked
#: against the type of its default (a bool, int, float or string); one whose default is None
#: must have a rule here, as None says nothing about the type (tests/test_config.py checks both).
ALGO_RULES: dict[str, dict[str, Rule]] = {
    "vpg": {
        **_ON_POLICY,
        "ent_coef": _float(0.0),
        "vf_learning_rate": _float(0.0, open_low=True),
        "n_vf_steps": _int(1),
        "vf_batch_size": _optional(_int(2)),
        "vf_lambda": _float(0.0, 1.0),
        "max_grad_norm": _optional(_float(0.0, open_low=True)),
    },
    "ppo": {
        **_ON_POLICY,
        "batch_size": _int(2),
        "n_epochs": _int(1),
        "clip_range": _schedule,
        "clip_range_vf": _optional(_schedule),
        "ent_coef": _float(0.0),  # a float: "auto" is SAC's learned coefficient
        "vf_coef": _float(0.0),
        "max_grad_norm": _float(0.0, open_low=True),
        "target_kl": _optional(_float(0.0, open_low=True)),
    },
    "trpo": {
        **_ON_POLICY,
        "batch_size": _int(2),
        "n_critic_updates": _int(1),
        "cg_max_steps": _int(1),
        "cg_damping": _float(0.0),
        "line_search_shrinking_factor": _float(0.0, 1.0, open_low=True),
        "line_search_max_iter": _int(1),
        "target_kl": _float(0.0, open_low=True),  # TRPO's trust region: required, unlike PPO's early stop
    },
    "ddpg": dict(_OFF_POLICY),
    "td3": {
        **_OFF_POLICY,
        "policy_delay": _int(1),
        "target_policy_noise": _float(0.0),
        "target_noise_clip": _float(0.0),
    },
    "sac": {
        **_OFF_POLICY,
        "ent_coef": _auto_or_number,
        "target_update_interval": _int(1),
        "target_entropy": _target_entropy,
    },
    "drqv2": {
        **_OFF_POLICY,
        "n_steps": _int(1),
        # DrQ-v2's own keys: its checks, run here so a bad value stops before a run folder exists.
        **{key: _lower(check) for key, check in HYPERPARAM_CHECKS.items()},
    },
}


def _generic(key: str, value: Any, default: Any) -> Any:
    # Keys without a rule are checked against the type of the constructor's default.
    if default is None:
        # None gives no type to check against; every such key needs a rule in ALGO_RULES.
        raise ConfigError(f"hyperparameter {key} cannot be set from a hyperparameter file (no check for it)")
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ConfigError(f"hyperparameter {key} must be true or false, got {value!r}")
    elif isinstance(default, int):
        return _as_int(key, value)
    elif isinstance(default, float):
        return _as_float(key, value)
    elif isinstance(default, str) and not isinstance(value, str):
        raise ConfigError(f"hyperparameter {key} must be a string, got {value!r}")
    return value


def constructor_defaults(algo_cls: type[BaseAlgorithm]) -> dict[str, Any]:
    """The algorithm's constructor arguments that a hyperparameter file may set, with defaults."""
    params = inspect.signature(algo_cls.__init__).parameters
    return {
        name: p.default
        for name, p in params.items()
        if name != "self" and name not in _CLI_OWNED and p.kind is not p.VAR_KEYWORD
    }


def policy_arguments(policy_cls: type) -> set[str]:
    """The keyword arguments a policy class takes (``policy_kwargs`` keys).

    A subclass whose ``__init__`` passes ``**kwargs`` on takes its parents' arguments too, so
    the signatures are collected up the MRO until one takes no ``**kwargs``.
    """
    allowed: set[str] = set()
    for cls in policy_cls.__mro__:
        if "__init__" not in vars(cls):
            continue
        params = inspect.signature(vars(cls)["__init__"]).parameters
        allowed |= {
            n
            for n, p in params.items()
            if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
            and n not in ("self", "observation_space", "action_space", "lr_schedule")
        }
        if not any(p.kind is p.VAR_KEYWORD for p in params.values()):
            break
    return allowed


def _check_policy_kwargs(algo: str, algo_cls: type[BaseAlgorithm], policy: str, kwargs: Any) -> dict[str, Any]:
    if not isinstance(kwargs, dict):
        raise ConfigError(f"hyperparameter policy_kwargs must be a mapping, got {kwargs!r}")
    allowed = policy_arguments(algo_cls.policy_aliases[policy])
    choices = {
        "activation_fn": ACTIVATIONS,
        "optimizer_class": OPTIMIZERS,
        "features_extractor_class": FEATURES_EXTRACTORS,
    }
    for key, value in kwargs.items():
        if key not in allowed:
            raise choice_error(f"a policy_kwargs key of {algo} {policy}", key, sorted(allowed))
        if key in choices:
            # rl-zoo writes nn.ReLU; the whitelist holds the class names.
            name = str(value).rsplit(".", 1)[-1]
            if name not in choices[key]:
                raise choice_error(f"policy_kwargs {key}", name, choices[key])
    return kwargs


@dataclass
class ResolvedHyperparams:
    """A validated hyperparameter entry and where it came from.

    :param algo: the ``--algo`` name.
    :param task: the task.
    :param protocol: ``default`` or ``paper`` (``custom`` for ``-conf`` files).
    :param source: the file the entry was read from.
    :param entry: the key of the entry used (the task, ``default_features`` or ``default``).
    :param hyperparams: the merged, validated entry, plain YAML types only.
    """

    algo: str
    task: TaskSpec
    protocol: str
    source: str
    entry: str
    hyperparams: dict[str, Any] = field(default_factory=dict)

    @property
    def env_kwargs(self) -> dict[str, Any]:
        """The env keyword arguments of this entry."""
        kwargs: dict[str, Any] = self.hyperparams.get("env_kwargs") or {}
        return kwargs


def validate_hyperparams(algo: str, task: TaskSpec, hyperparams: dict[str, Any]) -> dict[str, Any]:
    """Check every key, type and range; return the entry with numbers normalised.

    The same check for every source: bundled and ``-conf`` files, ``-params``, tuning trials.

    :raises ConfigError: for the first bad key, naming it, with a "did you mean" for typos.
    """
    algo_cls = get_algo(algo)
    rules = ALGO_RULES[algo]
    defaults = constructor_defaults(algo_cls)
    allowed = set(defaults) | HARNESS_KEYS
    out: dict[str, Any] = {}
    for key, value in hyperparams.items():
        if key.endswith("_kwargs") and isinstance(value, str):
            # rl-zoo's files write policy_kwargs: "dict(net_arch=[400, 300])": read as -params reads it.
            value = parse_value(value)
        if key in REJECTED_KEYS:
            raise ConfigError(f"hyperparameter {key!r} is not supported here: {REJECTED_KEYS[key]}")
        if key not in allowed:
            raise choice_error(f"a hyperparameter of {algo}", key, sorted(allowed - REJECTED_KEYS.keys()))
        if key in rules:
            out[key] = rules[key](key, value)
        elif key in _CHECKED_AFTER:
            out[key] = value
        else:
            out[key] = _generic(key, value, defaults[key])
    if "n_timesteps" not in out:
        raise ConfigError(f"hyperparameters for {algo} on {task.name} lack n_timesteps")
    policy = out.get("policy")
    if policy not in algo_cls.policy_aliases:
        raise choice_error(f"hyperparameter policy for {algo}", policy, sorted(algo_cls.policy_aliases))
    if "policy_kwargs" in out:
        out["policy_kwargs"] = _check_policy_kwargs(algo, algo_cls, policy, out["policy_kwargs"])
    _check_replay_buffer(algo_cls, out)
    with as_config_error():
        settings = check_env_kwargs(task.name, out.get("env_kwargs") or {})
    _check_normalize(out, settings.observation.value, defaults.get("gamma"))
    return out


def _check_normalize(out: dict[str, Any], observation: str, default_gamma: Any) -> None:
    # rl-zoo's normalize (harness.normalization); its string form becomes the mapping it spells.
    if "normalize" not in out and "normalize_kwargs" not in out:
        return
    gamma = out.get("gamma", default_gamma)
    normalization.normalize_kwargs(out.get("normalize"), out.get("normalize_kwargs"), gamma, observation)
    if isinstance(out.get("normalize"), str):
        out["normalize"] = parse_value(out["normalize"])


#: Keys checked after the per-key rules, because their check depends on another key (the policy).
_CHECKED_AFTER = frozenset({"policy", "policy_kwargs", "normalize", "normalize_kwargs"})


def _check_replay_buffer(algo_cls: type[BaseAlgorithm], out: dict[str, Any]) -> None:
    # FrameStackReplayBuffer's kwargs are its own (frame_stack, ...); DrQ-v2 uses it by default.
    named = out.get("replay_buffer_class")
    frame_stack = named == "FrameStackReplayBuffer" or (named is None and issubclass(algo_cls, DrQV2))
    if frame_stack and "replay_buffer_kwargs" in out:
        with as_config_error():
            check_buffer_kwargs(out["replay_buffer_kwargs"])


def hyperparams_file(algo: str, protocol: str) -> Path:
    """The bundled file for ``algo`` under ``protocol``.

    :raises ConfigError: for an unknown protocol.
    """
    if protocol not in PROTOCOLS:
        raise choice_error("--protocol", protocol, PROTOCOLS)
    return HYPERPARAMS_DIR / protocol / f"{algo}.yml"


def _entry_key(entries: dict[str, Any], task: TaskSpec, source: Path) -> str:
    fallbacks = [task.name]
    if task.modality is Modality.FEATURES:
        fallbacks.append("default_features")
    else:
        fallbacks.append("default")
    for key in fallbacks:
        if key in entries:
            return key
    pixels_only = task.modality is Modality.FEATURES and "default" in entries
    hint = (
        f"; its entries are for pixel tasks only (e.g. {task.name.removesuffix('_features')!r})" if pixels_only else ""
    )
    raise ConfigError(f"{str(source)!r} has no entry for {task.name!r} (looked for {fallbacks}){hint}")


def resolve_hyperparams(
    algo: str,
    task: TaskSpec,
    protocol: str = "default",
    conf_file: str | None = None,
    overrides: dict[str, Any] | None = None,
    env_kwargs: dict[str, Any] | None = None,
) -> ResolvedHyperparams:
    """Load the entry for ``algo`` on ``task``, apply overrides, and validate the result.

    Precedence, lowest first: the file's entry, ``overrides`` (``-params``, tuned trials), then
    ``env_kwargs`` merged key by key over the entry's ``env_kwargs``.

    :param conf_file: a custom YAML file (``-conf``); otherwise the protocol's bundled file.
    :raises ConfigError: for anything invalid, before any env or folder is created.
    """
    get_algo(algo)
    source = Path(conf_file) if conf_file else hyperparams_file(algo, protocol)
    if source.suffix not in (".yml", ".yaml"):
        raise ConfigError(f"-conf takes a .yml/.yaml file, got {str(source)!r}")
    entries = load_yaml(source)
    if not isinstance(entries, dict):
        raise ConfigError(f"{str(source)!r} must map task names to hyperparameter entries")
    key = _entry_key(entries, task, source)
    entry = entries[key]
    if not isinstance(entry, dict):
        raise ConfigError(f"entry {key!r} of {str(source)!r} must be a mapping")
    merged = {**entry, **(overrides or {})}
    merged["env_kwargs"] = {**(merged.get("env_kwargs") or {}), **(env_kwargs or {})}
    hyperparams = validate_hyperparams(algo, task, merged)
    return ResolvedHyperparams(algo, task, "custom" if conf_file else protocol, str(source), key, hyperparams)


#: Keys a continued run cannot change: they define the network the model already has.
FIXED_WHEN_CONTINUING = ("policy", "policy_kwargs")


def resolve_recorded(
    algo: str,
    task: TaskSpec,
    config_path: Path,
    protocol: str,
    overrides: dict[str, Any] | None = None,
    env_kwargs: dict[str, Any] | None = None,
) -> ResolvedHyperparams:
    """The hyperparameters a run recorded (its ``config.yml``), with ``overrides`` on top, validated.

    What ``-i`` continues with: the run's own entry, not the protocol's file again (a run tuned
    with ``-conf best.yml`` must not continue with the defaults).

    :raises ConfigError: when ``overrides`` change the network (:data:`FIXED_WHEN_CONTINUING`),
        or for anything invalid.
    """
    recorded = read_yaml(config_path, _Loader)
    if isinstance(recorded, list):  # rl-zoo writes config.yml as a list of [key, value] pairs
        recorded = {str(k): v for k, v in recorded}
    if not isinstance(recorded, dict):
        raise ConfigError(f"{str(config_path)!r} must map hyperparameter names to values")
    for key in FIXED_WHEN_CONTINUING:
        if key in (overrides or {}) and (overrides or {})[key] != recorded.get(key):
            raise ConfigError(
                f"-params {key}: a continued run keeps its network ({key} is {recorded.get(key)!r} in "
                f"{str(config_path)!r}); train a new run to change it"
            )
    merged = {**recorded, **(overrides or {})}
    merged["env_kwargs"] = {**(merged.get("env_kwargs") or {}), **(env_kwargs or {})}
    hyperparams = validate_hyperparams(algo, task, merged)
    return ResolvedHyperparams(algo, task, protocol, str(config_path), "config.yml", hyperparams)


def materialize(hyperparams: dict[str, Any]) -> dict[str, Any]:
    """Turn the validated names in an entry into the classes SB3 expects (a new dict).

    ``policy_kwargs.activation_fn: ReLU`` becomes ``torch.nn.ReLU`` and so on; nothing is
    imported by a user-given path, only looked up in the whitelists above.
    """
    import torch
    from stable_baselines3.common import torch_layers

    out = dict(hyperparams)
    if "policy_kwargs" in out:
        kwargs = dict(out["policy_kwargs"])
        lookups = {
            "activation_fn": torch.nn,
            "optimizer_class": torch.optim,
            "features_extractor_class": torch_layers,
        }
        for key, module in lookups.items():
            if key in kwargs and isinstance(kwargs[key], str):
                kwargs[key] = getattr(module, kwargs[key].rsplit(".", 1)[-1])
        out["policy_kwargs"] = kwargs
    if isinstance(out.get("replay_buffer_class"), str):
        out["replay_buffer_class"] = REPLAY_BUFFER_CLASSES[out["replay_buffer_class"]]
    if isinstance(out.get("rollout_buffer_class"), str):
        out["rollout_buffer_class"] = ROLLOUT_BUFFER_CLASSES[out["rollout_buffer_class"]]
    if isinstance(out.get("train_freq"), list):
        out["train_freq"] = tuple(out["train_freq"])
    return out


#: ``--device`` values besides ``cuda:<index>``.
DEVICES = ("auto", "cpu", "cuda")


def check_device(flag: str, value: str) -> str:
    """Refuse a ``--device`` this machine cannot run on, before anything is built.

    SB3 silently trains on the CPU when asked for CUDA on a machine without it (its
    ``get_device``), so a run meant for a GPU would take days and say nothing; ``auto`` keeps
    SB3's choice (CUDA when present, else CPU).

    :param flag: the flag's name, for the message.
    :param value: ``auto``, ``cpu``, ``cuda`` or ``cuda:<index>``.
    :return: ``value``.
    :raises ConfigError: for another value, for CUDA where torch sees no CUDA device, or for an
        index beyond the devices present.
    """
    import torch

    kind, _, index = value.partition(":")
    if kind not in DEVICES or (index and (kind != "cuda" or not index.isdigit())):
        raise choice_error(flag, value, (*DEVICES, "cuda:<index>"))
    if kind != "cuda":
        return value
    if not torch.cuda.is_available():
        why = "torch was built without CUDA" if torch.version.cuda is None else "no CUDA device is visible"
        raise ConfigError(f"{flag} {value}: CUDA is not available here ({why}, torch {torch.__version__}); "
                          "use --device cpu, or auto to take a GPU when there is one")  # fmt: skip
    count = torch.cuda.device_count()
    if index and int(index) >= count:
        raise ConfigError(f"{flag} {value}: this machine has {count} CUDA device(s), cuda:0 to cuda:{count - 1}")
    return value
