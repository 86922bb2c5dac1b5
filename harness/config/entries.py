"""Hyperparameter entries: finding a task's entry, validating it, and handing it to SB3.

The format is rl-baselines3-zoo's (one YAML per algorithm, one entry per task, a ``default``
entry), with these fixes: no ``eval()`` (``harness.config.values`` parses rl-zoo's ``"dict(...)"``
strings as literals); every key is checked against the algorithm's constructor (with "did you
mean"), and types and ranges by its rules (``harness.algorithms.rules``) before any env is built or folder
written; classes are named, never imported by path, and resolved through whitelists and the
registry (``harness.algorithms.registry``).
"""

from __future__ import annotations

import inspect
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from stable_baselines3.common.base_class import BaseAlgorithm

from drqv2 import DrQV2
from drqv2.buffers import check_buffer_kwargs
from harness.algorithms import registry
from harness.algorithms.classes import get_algo
from harness.algorithms.rules import REPLAY_BUFFER_CLASSES, ROLLOUT_BUFFER_CLASSES, as_float, as_int
from harness.cli.errors import ConfigError, as_config_error, choice_error
from harness.cli.suggest import suggestion
from harness.config import normalization
from harness.config.values import Loader, load_yaml, parse_value
from harness.records.run_record import read_yaml
from wrappers.factory import EnvSettings, check_env_kwargs
from wrappers.registry import Modality, TaskSpec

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


def _generic(key: str, value: Any, default: Any) -> Any:
    # Keys without a rule are checked against the type of the constructor's default.
    if default is None:
        # None gives no type to check against; every such key needs a rule (harness.algorithms.rules).
        raise ConfigError(f"hyperparameter {key} cannot be set from a hyperparameter file (no check for it)")
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ConfigError(f"hyperparameter {key} must be true or false, got {value!r}")
    elif isinstance(default, int):
        return as_int(key, value)
    elif isinstance(default, float):
        return as_float(key, value)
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


def policy_class(algo: str, algo_cls: type[BaseAlgorithm], policy: Any) -> type:
    """The policy class an entry's ``policy`` names: one of the algorithm's aliases, or a plug-in's.

    A plug-in policy (entry point group ``rmbench.policies``) serves an algorithm whose own
    policies it subclasses (a ``SACPolicy`` subclass serves SAC and its subclasses).

    :raises ConfigError: for an unknown name, or a plug-in policy of another algorithm.
    """
    if policy in algo_cls.policy_aliases:
        return algo_cls.policy_aliases[policy]
    plugins = registry.policies()
    if isinstance(policy, str) and policy in plugins:
        cls = registry.load_policy(policy)
        bases = tuple(algo_cls.policy_aliases.values())
        if not (isinstance(cls, type) and issubclass(cls, bases)):
            names = sorted({b.__name__ for b in bases})
            raise ConfigError(
                f"policy {policy!r} ({plugins[policy]}) is not a policy of {algo}: it subclasses none of {names}"
            )
        return cls
    raise choice_error(f"hyperparameter policy for {algo}", policy, [*sorted(algo_cls.policy_aliases), *plugins])


def _check_policy_kwargs(algo: str, policy: str, policy_cls: type, kwargs: Any) -> dict[str, Any]:
    if not isinstance(kwargs, dict):
        raise ConfigError(f"hyperparameter policy_kwargs must be a mapping, got {kwargs!r}")
    allowed = policy_arguments(policy_cls)
    choices = {
        "activation_fn": ACTIVATIONS,
        "optimizer_class": OPTIMIZERS,
        "features_extractor_class": tuple(registry.features_extractors()),
    }
    for key, value in kwargs.items():
        if key not in allowed:
            # The suggestion first: the list of a policy's arguments runs to hundreds of characters.
            takes = sorted(allowed)
            near = suggestion(key, takes)
            raise ConfigError(f"unknown policy_kwargs key {key!r} for {algo} {policy}.{near} {policy} takes: {takes}")
        if key in choices:
            # rl-zoo writes nn.ReLU; the whitelist holds the class names.
            name = str(value).rsplit(".", 1)[-1]
            if name not in choices[key]:
                raise choice_error(f"policy_kwargs {key}", name, choices[key])
    if "net_arch" in kwargs:
        _check_net_arch(algo, policy_cls, kwargs["net_arch"])
    return kwargs


def _check_net_arch(algo: str, policy_cls: type, value: Any) -> None:
    """Refuse a ``net_arch`` SB3 (or torch, at the first layer) would reject only with a traceback.

    SB3's forms: a list of layer widths shared by every network, or a mapping of one list per
    network: ``pi`` and ``vf`` for actor-critic policies, ``pi`` and ``qf`` for the off-policy ones.
    """
    from stable_baselines3.common.policies import ActorCriticPolicy

    def widths(layers: Any) -> bool:
        positive = (isinstance(w, int) and not isinstance(w, bool) and w >= 1 for w in layers)
        return isinstance(layers, list) and all(positive)

    if widths(value):
        return
    heads = ("pi", "vf") if issubclass(policy_cls, ActorCriticPolicy) else ("pi", "qf")
    if isinstance(value, dict) and set(value) == set(heads) and all(widths(v) for v in value.values()):
        return
    raise ConfigError(
        f"policy_kwargs net_arch for {algo} must be a list of layer widths (integers >= 1), or a mapping "
        f"{{{heads[0]}: [...], {heads[1]}: [...]}} of one such list per network; got {value!r}"
    )


@dataclass(frozen=True)
class ResolvedHyperparams:
    """A validated hyperparameter entry and where it came from.

    :param algo: the ``--algo`` name.
    :param task: the task.
    :param protocol: ``default`` or ``paper`` (``custom`` for ``-conf`` files).
    :param source: the file the entry was read from.
    :param entry: the key of the entry used (the task, ``default_features`` or ``default``).
    :param hyperparams: the merged, validated entry, plain YAML types only.
    :param env: the entry's ``env_kwargs``, resolved (what the training envs are built from).
    """

    algo: str
    task: TaskSpec
    protocol: str
    source: str
    entry: str
    hyperparams: dict[str, Any]
    env: EnvSettings

    @property
    def env_kwargs(self) -> dict[str, Any]:
        """The env keyword arguments of this entry."""
        kwargs: dict[str, Any] = self.hyperparams.get("env_kwargs") or {}
        return kwargs


def validate_hyperparams(algo: str | registry.AlgoSpec, task: TaskSpec, hyperparams: dict[str, Any]) -> dict[str, Any]:
    """Check every key, type and range; return the entry with numbers normalised.

    The same check for every source: bundled and ``-conf`` files, ``-params``, tuning trials.

    :raises ConfigError: for the first bad key, naming it, with a "did you mean" for typos.
    """
    return _validate(_spec(algo), task, hyperparams)[0]


def _spec(algo: str | registry.AlgoSpec) -> registry.AlgoSpec:
    # The registry entry, looked up only when the caller passed a name (resolve() passes the entry).
    return algo if isinstance(algo, registry.AlgoSpec) else registry.get(algo)


def _validate(
    spec: registry.AlgoSpec, task: TaskSpec, hyperparams: dict[str, Any]
) -> tuple[dict[str, Any], EnvSettings]:
    # validate_hyperparams, with the env settings its env_kwargs resolve to.
    algo = spec.name
    algo_cls = spec.load_class()
    rules = spec.load_rules()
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
            raise unknown_hyperparameter(algo, key, allowed - REJECTED_KEYS.keys())
        if key in rules:
            out[key] = rules[key](key, value)
        elif key in _CHECKED_AFTER:
            out[key] = value
        else:
            out[key] = _generic(key, value, defaults[key])
    if "n_timesteps" not in out:
        raise ConfigError(f"hyperparameters for {algo} on {task.name} lack n_timesteps")
    policy = out.get("policy")
    policy_cls = policy_class(algo, algo_cls, policy)
    if "policy_kwargs" in out:
        out["policy_kwargs"] = _check_policy_kwargs(algo, str(policy), policy_cls, out["policy_kwargs"])
    _check_replay_buffer(algo_cls, out)
    _check_batch_fits(algo, {**defaults, **out})
    with as_config_error():
        settings = check_env_kwargs(task, out.get("env_kwargs") or {})
    _check_normalize(out, settings.observation.value, defaults.get("gamma"))
    return out, settings


def unknown_hyperparameter(algo: str, key: str, allowed: Iterable[str]) -> ConfigError:
    """The error for a hyperparameter ``algo`` does not take: what the key is first, then what ``algo`` takes.

    A key another registered algorithm takes (``n_epochs`` on ``td3``) says which ones take it
    (and that they learn on-policy when ``algo`` does not, or the reverse); any other key gets the
    allowed keys nearest by edit distance (:func:`harness.cli.suggest.closest`), when one is near.
    The allowed keys come last: the list runs to hundreds of characters.

    :param algo: the ``--algo`` name.
    :param key: the key given.
    :param allowed: the keys ``algo`` takes.
    """
    takes = sorted(allowed)
    others = _algorithms_taking(key, algo)
    if others:
        # "on-policy ppo takes it, not td3": the kind is named when it is what sets them apart.
        opposite = {other.off_policy for other in others} == {not registry.get(algo).off_policy}
        kind = ("off-policy " if others[0].off_policy else "on-policy ") if opposite else ""
        verb = "takes" if len(others) == 1 else "take"
        what = f": {kind}{', '.join(other.name for other in others)} {verb} it, not {algo}."
    else:
        what = "." + suggestion(key, takes)
    return ConfigError(f"unknown hyperparameter {key!r} for {algo}{what} {algo} takes: {takes}")


def _algorithms_taking(key: str, algo: str) -> list[registry.AlgoSpec]:
    # The other registered algorithms whose constructor takes key. Only on the error's path: it
    # imports their classes; one that does not import (a broken plug-in) cannot be asked.
    found = []
    for spec in registry.algorithms().values():
        if spec.name == algo:
            continue
        try:
            takes = key in constructor_defaults(get_algo(spec.name))
        except ConfigError:
            continue
        if takes:
            found.append(spec)
    return found


def _check_normalize(out: dict[str, Any], observation: str, default_gamma: Any) -> None:
    # rl-zoo's normalize (harness.config.normalization); its string form becomes the mapping it spells.
    if "normalize" not in out and "normalize_kwargs" not in out:
        return
    gamma = out.get("gamma", default_gamma)
    normalization.normalize_kwargs(out.get("normalize"), out.get("normalize_kwargs"), gamma, observation)
    if isinstance(out.get("normalize"), str):
        out["normalize"] = parse_value(out["normalize"])


#: Keys checked after the per-key rules, because their check depends on another key (the policy).
_CHECKED_AFTER = frozenset({"policy", "policy_kwargs", "normalize", "normalize_kwargs"})


def _check_batch_fits(algo: str, values: dict[str, Any]) -> None:
    # A batch larger than the replay buffer can hold samples the same transitions over and over
    # (SB3 draws with replacement and says nothing): refused, naming both.
    batch, buffer = values.get("batch_size"), values.get("buffer_size")
    if isinstance(batch, int) and isinstance(buffer, int) and not isinstance(batch, bool) and batch > buffer:
        raise ConfigError(
            f"{algo}: batch_size {batch} is larger than buffer_size {buffer}: every batch would repeat transitions; "
            f"lower batch_size or raise buffer_size"
        )


def _check_replay_buffer(algo_cls: type[BaseAlgorithm], out: dict[str, Any]) -> None:
    # FrameStackReplayBuffer's kwargs are its own (frame_stack, ...); DrQ-v2 uses it by default.
    named = out.get("replay_buffer_class")
    frame_stack = named == "FrameStackReplayBuffer" or (named is None and issubclass(algo_cls, DrQV2))
    if frame_stack and "replay_buffer_kwargs" in out:
        with as_config_error():
            check_buffer_kwargs(out["replay_buffer_kwargs"])


def hyperparams_file(algo: str | registry.AlgoSpec, protocol: str) -> Path:
    """The hyperparameter file of ``algo`` (a name or its entry) under ``protocol``, from its entry's package.

    :raises ConfigError: for an unknown protocol, or one the algorithm has no file for.
    """
    if protocol not in PROTOCOLS:
        raise choice_error("--protocol", protocol, PROTOCOLS)
    spec = _spec(algo)
    algo = spec.name
    path = spec.hyperparams_dir() / protocol / f"{algo}.yml"
    if not path.is_file():
        have = [p for p in PROTOCOLS if (spec.hyperparams_dir() / p / f"{algo}.yml").is_file()]
        why = " (not one of the paper's algorithms)" if protocol == "paper" and not spec.in_paper else ""
        raise ConfigError(f"{algo} has no {protocol!r} hyperparameters{why}; its protocols: {have}")
    return path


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


def check_observations(algo: str | registry.AlgoSpec, task: TaskSpec) -> None:
    """Refuse a task whose observations the algorithm (a name or its entry) does not take.

    :raises ConfigError: naming the algorithm, what it takes and the task variant to use.
    """
    spec = _spec(algo)
    algo = spec.name
    if spec.takes(task.modality.value):
        return
    other = f"{task.name}_features" if task.modality is Modality.VISION else task.name.removesuffix("_features")
    kinds = " and ".join("state vectors (_features tasks)" if o == "features" else "pixels" for o in spec.observations)
    raise ConfigError(f"{algo} learns from {kinds} only, and {task.name!r} is not one: try {other!r}")


def resolve_hyperparams(
    algo: str | registry.AlgoSpec,
    task: TaskSpec,
    protocol: str = "default",
    conf_file: str | None = None,
    overrides: dict[str, Any] | None = None,
    env_kwargs: dict[str, Any] | None = None,
) -> ResolvedHyperparams:
    """Load the entry for ``algo`` on ``task``, apply overrides, and validate the result.

    Precedence, lowest first: the file's entry, ``overrides`` (``-params``, tuned trials), then
    ``env_kwargs`` merged key by key over the entry's ``env_kwargs``.

    :param algo: the algorithm's name, or its registry entry (then not looked up again).
    :param conf_file: a custom YAML file (``-conf``); otherwise the protocol's bundled file.
    :raises ConfigError: for anything invalid, before any env or folder is created.
    """
    spec = _spec(algo)
    check_observations(spec, task)
    source = Path(conf_file) if conf_file else hyperparams_file(spec, protocol)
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
    hyperparams, env = _validate(spec, task, merged)
    protocol_used = "custom" if conf_file else protocol
    return ResolvedHyperparams(spec.name, task, protocol_used, str(source), key, hyperparams, env)


#: Keys a continued run cannot change: they define the network the model already has.
FIXED_WHEN_CONTINUING = ("policy", "policy_kwargs")


def resolve_recorded(
    algo: str | registry.AlgoSpec,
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
    recorded = read_yaml(config_path, Loader)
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
    spec = _spec(algo)
    hyperparams, env = _validate(spec, task, merged)
    return ResolvedHyperparams(spec.name, task, protocol, str(config_path), "config.yml", hyperparams, env)


def materialize(hyperparams: dict[str, Any]) -> dict[str, Any]:
    """Turn the validated names in an entry into the classes SB3 expects (a new dict).

    ``policy_kwargs.activation_fn: ReLU`` becomes ``torch.nn.ReLU`` and so on; nothing is
    imported by a user-given path, only looked up in the whitelists above and the registry
    (plug-in policies and features extractors).
    """
    import torch

    out = dict(hyperparams)
    if isinstance(out.get("policy"), str) and out["policy"] in registry.policies():
        out["policy"] = registry.load_policy(out["policy"])
    if "policy_kwargs" in out:
        kwargs = dict(out["policy_kwargs"])
        for key, module in (("activation_fn", torch.nn), ("optimizer_class", torch.optim)):
            if key in kwargs and isinstance(kwargs[key], str):
                kwargs[key] = getattr(module, kwargs[key].rsplit(".", 1)[-1])
        if isinstance(kwargs.get("features_extractor_class"), str):
            name = kwargs["features_extractor_class"].rsplit(".", 1)[-1]
            kwargs["features_extractor_class"] = registry.load_features_extractor(name)
        out["policy_kwargs"] = kwargs
    if isinstance(out.get("replay_buffer_class"), str):
        out["replay_buffer_class"] = REPLAY_BUFFER_CLASSES[out["replay_buffer_class"]]
    if isinstance(out.get("rollout_buffer_class"), str):
        out["rollout_buffer_class"] = ROLLOUT_BUFFER_CLASSES[out["rollout_buffer_class"]]
    if isinstance(out.get("train_freq"), list):
        out["train_freq"] = tuple(out["train_freq"])
    return out
