"""The algorithm registry: one entry per algorithm, built-ins and installed plug-ins.

Everything the harness knows about an algorithm is one :class:`AlgoSpec`: its class, display
name, family, whether its policy is stochastic, whether it learns off-policy, the observation
kinds it takes, the rules that check its hyperparameters, its Optuna sampler and where its
hyperparameter files are. ``harness.train``, tuning, sweeps, evaluation, hub folders and reports
all read it; nothing else lists algorithms.

Plug-ins (installed distributions) add entries through Python entry points, as pytest and
Optuna take theirs:

- ``rmbench.algorithms``: ``<name> = "package.module:SPEC"``, an :class:`AlgoSpec` whose
  ``name`` is the entry point's name;
- ``rmbench.features_extractors``: ``<Name> = "package.module:Class"``, a features extractor
  that hyperparameter files name in ``policy_kwargs: {features_extractor_class: Name}``;
- ``rmbench.policies``: ``<Name> = "package.module:Class"``, a policy class that an entry names
  in ``policy: Name`` for an algorithm whose own policies it subclasses.

Classes are named by ``"module:attribute"`` strings and imported only when used, so reading
the registry (``harness.report``) imports neither torch nor a plug-in's algorithm. A
hyperparameter file can only name what is registered here: it never imports a path.

A plug-in entry that does not load (its module raises anything while imported, or the entry
is no :class:`AlgoSpec`, or is named unlike its entry point) breaks only the commands that need
it: it is left out with a :class:`PluginWarning`, and ``--algo <its name>`` is its one-line
error. Two entries of one name are an error for every command (which one would run is unknown).
"""

from __future__ import annotations

import dataclasses
import functools
import importlib
import importlib.metadata
import importlib.resources
import re
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from harness.cli.errors import ConfigError, choice_error

#: Entry-point groups this project reads.
ALGORITHMS_GROUP = "rmbench.algorithms"
FEATURES_EXTRACTORS_GROUP = "rmbench.features_extractors"
POLICIES_GROUP = "rmbench.policies"

#: The paper's two families (its Fig. 3): colour in the report's bar chart.
POLICY_OPTIMIZATION = "policy optimization"
ACTOR_CRITIC = "actor-critic"
FAMILIES = (POLICY_OPTIMIZATION, ACTOR_CRITIC)
#: Observation kinds (``wrappers.registry.Modality`` values): state vectors and camera pixels.
OBSERVATIONS = ("features", "vision")
#: Who registered the built-in entries.
BUILT_IN = "rmbench-sb3 (built-in)"

_NAME = re.compile(r"[a-z][a-z0-9_]*")
_REF = re.compile(r"[A-Za-z_][\w.]*:[A-Za-z_][\w.]*")


class RegistryError(ConfigError):
    """A plug-in's entry is malformed, clashes with another, or names what does not import."""


class PluginWarning(UserWarning):
    """A plug-in entry that does not load was left out; only the commands that need it fail."""


#: The algorithm entries left out by :func:`algorithms`, by name, with why (for :func:`get`).
_BROKEN: dict[str, RegistryError] = {}


def load_ref(ref: str, what: str) -> Any:
    """Import ``"package.module:attribute"`` and return the attribute.

    :raises RegistryError: naming ``what`` and the reference when it does not import.
    """
    if not _REF.fullmatch(ref):
        raise RegistryError(f"{what}: {ref!r} is not a 'package.module:attribute' reference")
    module_name, _, attribute = ref.partition(":")
    try:
        obj: Any = importlib.import_module(module_name)
        for part in attribute.split("."):
            obj = getattr(obj, part)
    except (ImportError, AttributeError) as exc:
        raise RegistryError(f"{what}: cannot load {ref!r} ({type(exc).__name__}: {exc})") from None
    except SystemExit as exc:
        # A module calling sys.exit() at import would end every command silently (a report of
        # built-in runs included), with whatever exit code it chose.
        raise RegistryError(f"{what}: importing {ref!r} called sys.exit({exc.code!r})") from None
    return obj


@dataclass(frozen=True)
class AlgoSpec:
    """One algorithm as the harness knows it.

    :param name: the ``--algo`` name (lower case, digits and ``_``), also the folder of its runs.
    :param algorithm: ``"module:Class"`` of its SB3 ``BaseAlgorithm`` subclass.
    :param display: its name in tables and figures (``"DrQ-v2"``).
    :param family: :data:`POLICY_OPTIMIZATION` or :data:`ACTOR_CRITIC`.
    :param stochastic: whether it acts by sampling a stochastic policy (hatched bars).
    :param off_policy: whether it learns from a replay buffer.
    :param observations: the observation kinds it takes, a subset of :data:`OBSERVATIONS`.
    :param rules: ``"module:MAPPING"`` of hyperparameter key to rule (``harness.algorithms.rules``); keys
        without a rule are checked against the type of the constructor's default.
    :param hyperparams: the package holding ``<protocol>/<name>.yml`` (``"hyperparams"`` for
        the built-ins; a plug-in ships its own files in its package).
    :param sampler: ``"module:function"`` of its Optuna sampler (``harness.algorithms.samplers``), or None
        when it cannot be tuned.
    :param in_paper: one of the RMBench paper's seven algorithms.
    :param source: the distribution that registered it (filled in when the registry loads).
    """

    name: str
    algorithm: str
    display: str
    family: str
    stochastic: bool
    off_policy: bool
    observations: tuple[str, ...]
    rules: str
    hyperparams: str
    sampler: str | None = None
    in_paper: bool = False
    source: str = field(default=BUILT_IN, compare=False)

    def __post_init__(self) -> None:
        """Check the fields, so that a malformed plug-in fails when it loads, not mid-run."""
        where = f"algorithm {self.name!r} ({self.source})"
        if not isinstance(self.name, str) or not _NAME.fullmatch(self.name):
            raise RegistryError(f"{where}: the name must match [a-z][a-z0-9_]*")
        if self.family not in FAMILIES:
            raise RegistryError(f"{where}: family must be one of {list(FAMILIES)}, got {self.family!r}")
        bad = [o for o in self.observations if o not in OBSERVATIONS]
        if not self.observations or bad:
            raise RegistryError(f"{where}: observations must be a non-empty subset of {list(OBSERVATIONS)}, got {bad}")
        for key in ("algorithm", "rules", "sampler"):
            ref = getattr(self, key)
            if ref is not None and not _REF.fullmatch(ref):
                raise RegistryError(f"{where}: {key} {ref!r} is not a 'package.module:attribute' reference")

    def load_class(self) -> type:
        """Import the algorithm class.

        :raises RegistryError: when it does not import or is not an SB3 algorithm.
        """
        from stable_baselines3.common.base_class import BaseAlgorithm

        cls = load_ref(self.algorithm, f"algorithm {self.name!r} ({self.source})")
        if not (isinstance(cls, type) and issubclass(cls, BaseAlgorithm)):
            raise RegistryError(f"algorithm {self.name!r} ({self.source}): {self.algorithm} is not an SB3 algorithm")
        return cls

    def load_rules(self) -> Mapping[str, Callable[[str, Any], Any]]:
        """The hyperparameter rules of this algorithm.

        :raises RegistryError: when the reference does not name a mapping.
        """
        rules = load_ref(self.rules, f"rules of {self.name!r} ({self.source})")
        if not isinstance(rules, Mapping):
            raise RegistryError(f"rules of {self.name!r} ({self.source}): {self.rules} is not a mapping")
        return rules

    def load_sampler(self) -> Callable[[Any], None]:
        """The Optuna sampler of this algorithm.

        :raises ConfigError: when it has none (it cannot be tuned) or it does not load.
        """
        if self.sampler is None:
            raise ConfigError(f"{self.name} ({self.source}) has no Optuna sampler: it cannot be tuned with -optimize")
        sampler = load_ref(self.sampler, f"sampler of {self.name!r} ({self.source})")
        if not callable(sampler):
            raise RegistryError(f"sampler of {self.name!r} ({self.source}): {self.sampler} is not callable")
        return sampler  # type: ignore[no-any-return]

    def hyperparams_dir(self) -> Path:
        """The folder holding this algorithm's ``<protocol>/<name>.yml`` files.

        :raises RegistryError: when the package does not import or is not on the file system.
        """
        return package_dir(self.hyperparams, f" of {self.name!r} ({self.source})")

    def takes(self, modality: str) -> bool:
        """Whether this algorithm runs on tasks observing ``modality`` (``features``, ``vision``)."""
        return modality in self.observations


def package_dir(package: str, whose: str = "") -> Path:
    """The folder of an importable package that holds data files (a hyperparameter package).

    :param whose: appended to the package's name in messages (``" of 'sac' (...)"``).
    :raises RegistryError: when the package does not import or is not on the file system (a zip).
    """
    try:
        root = importlib.resources.files(package)
    except ModuleNotFoundError:
        raise RegistryError(f"hyperparameter package {package!r}{whose} does not import") from None
    if not isinstance(root, Path):
        raise RegistryError(f"hyperparameter package {package!r} must be on the file system, found {root!r}")
    return root


def _builtin(
    name: str, algorithm: str, display: str, family: str, stochastic: bool, off_policy: bool, **kw: Any
) -> AlgoSpec:
    return AlgoSpec(
        name=name,
        algorithm=algorithm,
        display=display,
        family=family,
        stochastic=stochastic,
        off_policy=off_policy,
        observations=kw.pop("observations", OBSERVATIONS),
        rules=f"harness.algorithms.rules:{name.upper()}",
        hyperparams="hyperparams",
        sampler=f"harness.algorithms.samplers:sample_{name}",
        **kw,
    )


#: The built-in algorithms in the paper's column order, then the two beyond it.
BUILTINS: tuple[AlgoSpec, ...] = (
    _builtin("vpg", "vpg:VPG", "VPG", POLICY_OPTIMIZATION, True, False, in_paper=True),
    _builtin("trpo", "sb3_contrib:TRPO", "TRPO", POLICY_OPTIMIZATION, True, False, in_paper=True),
    _builtin("ppo", "stable_baselines3:PPO", "PPO", POLICY_OPTIMIZATION, True, False, in_paper=True),
    _builtin("ddpg", "stable_baselines3:DDPG", "DDPG", ACTOR_CRITIC, False, True, in_paper=True),
    _builtin("td3", "stable_baselines3:TD3", "TD3", ACTOR_CRITIC, False, True, in_paper=True),
    _builtin("sac", "stable_baselines3:SAC", "SAC", ACTOR_CRITIC, True, True, in_paper=True),
    _builtin("drqv2", "drqv2:DrQV2", "DrQ-v2", ACTOR_CRITIC, False, True, in_paper=True, observations=("vision",)),
    # Beyond the paper: today's strong continuous-control methods from sb3-contrib.
    _builtin("tqc", "sb3_contrib:TQC", "TQC", ACTOR_CRITIC, True, True),
    _builtin("crossq", "sb3_contrib:CrossQ", "CrossQ", ACTOR_CRITIC, True, True, observations=("features",)),
)


def _entry_points(group: str) -> list[importlib.metadata.EntryPoint]:
    return sorted(importlib.metadata.entry_points(group=group), key=lambda ep: ep.name)


def _distribution(ep: importlib.metadata.EntryPoint) -> str:
    dist = ep.dist
    return f"{dist.name} {dist.version}" if dist is not None else f"entry point {ep.value}"


@functools.cache
def algorithms() -> dict[str, AlgoSpec]:
    """Every registered algorithm by name: the built-ins in table order, then plug-ins by name.

    :raises RegistryError: for a plug-in entry that does not load, is not an :class:`AlgoSpec`,
        is named unlike its entry point, or clashes with a built-in or another plug-in (naming both).
    """
    found: dict[str, AlgoSpec] = {spec.name: spec for spec in BUILTINS}
    _BROKEN.clear()
    for ep in _entry_points(ALGORITHMS_GROUP):
        source = _distribution(ep)
        if ep.name in found or ep.name in _BROKEN:
            first = found[ep.name].source if ep.name in found else "a plug-in that does not load"
            raise RegistryError(f"algorithm {ep.name!r} is registered twice: by {first} and by {source}")
        try:
            spec = _load_spec(ep, source)
        except RegistryError as exc:
            # Left out, loudly: a report of built-in runs still works; --algo <name> says why.
            _BROKEN[ep.name] = exc
            warnings.warn(f"{exc}; left out", PluginWarning, stacklevel=2)
            continue
        found[spec.name] = dataclasses.replace(spec, source=source)
    return found


def _load_spec(ep: importlib.metadata.EntryPoint, source: str) -> AlgoSpec:
    # One plug-in's AlgoSpec, or a RegistryError naming the entry point and its distribution,
    # whatever its module raised while imported (a plug-in may raise anything there).
    what = f"entry point {ep.name!r} of {source}"
    try:
        spec = load_ref(ep.value, what)
    except RegistryError:
        raise
    except Exception as exc:
        message = " ".join(str(exc).split())
        raise RegistryError(f"{what}: importing {ep.value!r} raised {type(exc).__name__}: {message}") from None
    if not isinstance(spec, AlgoSpec):
        raise RegistryError(f"{what}: {ep.value} is not a harness.algorithms.registry.AlgoSpec")
    if spec.name != ep.name:
        raise RegistryError(f"{what} registers an AlgoSpec named {spec.name!r}")
    return spec


def names() -> list[str]:
    """The registered ``--algo`` names in table order."""
    return list(algorithms())


def canonical(name: str) -> str:
    """The registered spelling of ``--algo name``, matched regardless of case (``TD3`` -> ``td3``).

    Registered names are lower case (:class:`AlgoSpec` checks), so ``TD3`` can only mean
    ``td3``; a name that matches none comes back unchanged, for the caller's check to report.
    """
    lowered = name.lower()
    return lowered if lowered in algorithms() else name


def get(name: str) -> AlgoSpec:
    """The entry of ``--algo name``, in any case (:func:`canonical`); its ``name`` is the registered spelling.

    :raises ConfigError: naming the registered algorithms, with a "did you mean".
    """
    registry = algorithms()
    spec = registry.get(canonical(name))
    if spec is None:
        if name in _BROKEN:
            raise _BROKEN[name]
        raise choice_error("--algo", name, list(registry))
    return spec


def known(name: str) -> AlgoSpec | None:
    """The entry of ``name`` (any case) if it is registered here (a report may read runs of plug-ins not installed)."""
    return algorithms().get(canonical(name))


def _classes(group: str, builtins: dict[str, str], what: str) -> dict[str, str]:
    found = {name: (ref, BUILT_IN) for name, ref in builtins.items()}
    for ep in _entry_points(group):
        source = _distribution(ep)
        if ep.name in found:
            raise RegistryError(f"{what} {ep.name!r} is registered twice: by {found[ep.name][1]} and by {source}")
        found[ep.name] = (ep.value, source)
    return {name: ref for name, (ref, _) in found.items()}


#: The entry-point group of each kind of registered class, by the name messages give it.
_CLASS_GROUPS = {FEATURES_EXTRACTORS_GROUP: "features extractor", POLICIES_GROUP: "policy"}

#: Features extractors a hyperparameter file may name (SB3's own).
BUILTIN_FEATURES_EXTRACTORS = {
    name: f"stable_baselines3.common.torch_layers:{name}"
    for name in ("NatureCNN", "FlattenExtractor", "CombinedExtractor")
}


@functools.cache
def features_extractors() -> dict[str, str]:
    """Features extractors by the name files use: SB3's and the plug-ins' (``"module:Class"``).

    :raises RegistryError: for a name registered twice, naming both distributions.
    """
    return _classes(FEATURES_EXTRACTORS_GROUP, BUILTIN_FEATURES_EXTRACTORS, "features extractor")


#: The names SB3 algorithms give their own policies (``policy_aliases``).
SB3_POLICY_ALIASES = frozenset({"MlpPolicy", "CnnPolicy", "MultiInputPolicy"})


@functools.cache
def policies() -> dict[str, str]:
    """Plug-in policy classes by the name files use in ``policy:`` (``"module:Class"``).

    :raises RegistryError: for a name registered twice, naming both distributions.
    """
    found = _classes(POLICIES_GROUP, {}, "policy")
    if reserved := sorted(set(found) & SB3_POLICY_ALIASES):
        raise RegistryError(f"plug-in policies may not take SB3's alias names {reserved}: choose another name")
    return found


def _load_registered(registry: dict[str, str], name: str, key: str, what: str, base: type) -> type:
    # One registered class by name, or a "must be one of" naming the file key and the registered
    # names; a registered object that is no subclass of ``base`` is refused here, by name, not
    # deep inside Stable-Baselines3 when it is first called.
    if name not in registry:
        raise choice_error(key, name, list(registry))
    ref = registry[name]
    try:
        obj = load_ref(ref, f"{what} {name!r}")
    except RegistryError:
        raise
    except Exception as exc:
        message = " ".join(str(exc).split())
        group = next((g for g, n in _CLASS_GROUPS.items() if n == what), "")
        sources = [_distribution(ep) for ep in _entry_points(group) if ep.name == name]
        where = f" (entry point of {sources[0]})" if sources else ""
        raise RegistryError(
            f"{what} {name!r}{where}: importing {ref!r} raised {type(exc).__name__}: {message}"
        ) from None
    if not (isinstance(obj, type) and issubclass(obj, base)):
        shown = type(obj).__name__ if not isinstance(obj, type) else obj.__name__
        raise RegistryError(f"{what} {name!r}: {ref} is a {shown}, not a subclass of {base.__module__}.{base.__name__}")
    return obj


def load_features_extractor(name: str) -> type:
    """The features extractor class registered as ``name``.

    :raises ConfigError: naming the registered ones when ``name`` is not one, or when what it
        names does not import or is no ``BaseFeaturesExtractor`` subclass.
    """
    from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

    key = "policy_kwargs features_extractor_class"
    return _load_registered(features_extractors(), name, key, "features extractor", BaseFeaturesExtractor)


def load_policy(name: str) -> type:
    """The plug-in policy class registered as ``name``.

    :raises ConfigError: naming the registered ones when ``name`` is not one, or when what it
        names does not import or is no ``BasePolicy`` subclass.
    """
    from stable_baselines3.common.policies import BasePolicy

    return _load_registered(policies(), name, "policy", "policy", BasePolicy)


def clear_cache() -> None:
    """Forget the loaded entry points (after installing or removing a plug-in in this process)."""
    algorithms.cache_clear()
    _BROKEN.clear()
    features_extractors.cache_clear()
    policies.cache_clear()
