"""rl-zoo's ``normalize``: SB3's ``VecNormalize`` of observations and rewards, checked and on file.

A hyperparameter entry turns it on as rl-zoo's files do::

    normalize: true                                   # observations and rewards
    normalize: {norm_obs: true, norm_reward: false}   # a mapping of VecNormalize's arguments
    normalize: "dict(norm_obs=True, norm_reward=False)"   # rl-zoo's string, parsed without eval
    normalize_kwargs: {clip_obs: 5.0}                 # optional extra arguments (with normalize: true)

:func:`normalize_kwargs` turns these into the one mapping of ``VecNormalize`` keyword
arguments the run uses (``gamma`` is always the entry's, as in rl-zoo), or ``None`` when off.
What differs from rl-zoo, and why:

- camera images are never normalised: a running mean and variance per pixel would make the
  image no longer an image (SB3 then stops scaling it to [0, 1]) and changes with every frame.
  ``observation: pixels`` allows reward normalisation only (``norm_obs: false``);
  ``pixels_proprio`` normalises the named vector keys (``norm_obs_keys: [proprio]``, the
  default there), never ``pixels``;
- the statistics travel with every model that needs them: ``<run>/<task>/vecnormalize.pkl``
  (rl-zoo's file, the final statistics), ``<run>/<task>/vecnormalize_best.pkl`` (those of
  ``best_model.zip``; rl-zoo overwrites the best model's copy at the end, its issue #278),
  ``vec_normalize.pkl`` in a hub folder (rl-zoo's hub name), and the exact-resume checkpoints;
- a model whose run normalised but whose statistics are missing is refused with the path it
  looked for, never played unnormalised;
- the statistics name their task (:data:`TASK_ATTR`, kept inside SB3's pickle, so every copy
  carries it): another task's statistics are refused even where their shape fits the model.
  Files written before the tag, or by rl-zoo itself, carry none and are checked by shape only.

Monitor files, evaluations and reports always see the env's raw rewards: ``VecNormalize``
sits outside the monitor, and evaluation envs never normalise rewards.
"""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Any

from harness.cli.errors import ConfigError, choice_error

#: rl-zoo's file in ``<run>/<task>/``: the statistics at the end of training.
STATS_FILE = "vecnormalize.pkl"
#: Beside it: the statistics when ``best_model.zip`` was saved.
BEST_STATS_FILE = "vecnormalize_best.pkl"
#: rl-zoo's name in a hub repository.
HUB_STATS_FILE = "vec_normalize.pkl"

#: The attribute of a ``VecNormalize`` that names the task its statistics were gathered on.
TASK_ATTR = "rmbench_task"

#: ``VecNormalize`` arguments an entry may set (``gamma`` comes from the entry, ``training``
#: from the harness: training envs update the statistics, evaluation envs never do).
VEC_NORMALIZE_KEYS = ("norm_obs", "norm_reward", "clip_obs", "clip_reward", "epsilon", "norm_obs_keys")
_BOOL_KEYS = ("norm_obs", "norm_reward")
_POSITIVE_KEYS = ("clip_obs", "clip_reward", "epsilon")


def _as_mapping(key: str, value: Any) -> dict[str, Any]:
    if isinstance(value, str):
        from harness.config.values import parse_value  # the one parser of rl-zoo's dict(...) strings

        value = parse_value(value)
    if not isinstance(value, dict):
        raise ConfigError(
            f"hyperparameter {key} must be true, false or a mapping of VecNormalize arguments, got {value!r}"
        )
    return dict(value)


def normalize_kwargs(normalize: Any, extra: Any, gamma: float | None, observation: str) -> dict[str, Any] | None:
    """The ``VecNormalize`` keyword arguments of an entry, or ``None`` when it does not normalise.

    :param normalize: the entry's ``normalize`` (bool, mapping or rl-zoo's ``dict(...)`` string).
    :param extra: the entry's ``normalize_kwargs`` (a mapping, or ``None``).
    :param gamma: the entry's discount (copied into the reward normalisation, as rl-zoo does).
    :param observation: the env's observation mode (``features``, ``pixels``, ``pixels_proprio``).
    :raises ConfigError: for an unknown argument, a bad value, or normalised camera images.
    """
    if normalize is None or normalize is False:
        if extra:
            raise ConfigError("hyperparameter normalize_kwargs is set but normalize is not: add normalize: true")
        return None
    kwargs: dict[str, Any] = {} if normalize is True else _as_mapping("normalize", normalize)
    if extra is not None:
        kwargs.update(_as_mapping("normalize_kwargs", extra))
    for key, value in kwargs.items():
        if key not in VEC_NORMALIZE_KEYS:
            raise choice_error("a normalize argument", key, VEC_NORMALIZE_KEYS)
        if key in _BOOL_KEYS and not isinstance(value, bool):
            raise ConfigError(f"normalize {key} must be true or false, got {value!r}")
        if key in _POSITIVE_KEYS and (
            isinstance(value, bool) or not isinstance(value, int | float) or not float(value) > 0
        ):
            raise ConfigError(f"normalize {key} must be a number > 0, got {value!r}")
    _check_observation(kwargs, observation)
    if gamma is not None:
        kwargs["gamma"] = float(gamma)
    return kwargs


def _check_observation(kwargs: dict[str, Any], observation: str) -> None:
    norm_obs = kwargs.get("norm_obs", True)
    keys = kwargs.get("norm_obs_keys")
    if observation == "features":
        if keys is not None:
            raise ConfigError("normalize norm_obs_keys applies to dict observations; features are one vector")
        return
    if observation == "pixels":
        if norm_obs or keys is not None:
            raise ConfigError(
                "normalize: camera images are never normalised; with observation pixels use "
                "normalize: {norm_obs: false} (rewards only), or observation pixels_proprio"
            )
        return
    # pixels_proprio: a dict of the image and the proprioception vector.
    if not norm_obs:
        if keys is not None:
            raise ConfigError("normalize norm_obs_keys is set but norm_obs is false")
        return
    if keys is None:
        kwargs["norm_obs_keys"] = ["proprio"]
        return
    if not isinstance(keys, list) or not keys or any(k != "proprio" for k in keys):
        raise ConfigError(
            f"normalize norm_obs_keys must name vector keys only, got {keys!r}; allowed: ['proprio'] "
            "(the camera image is never normalised)"
        )


def load_stats(path: Path, *, origin: str = "", trusted: bool = True) -> Any:
    """Read a ``VecNormalize`` file (SB3's pickle) for evaluation: frozen, rewards raw.

    :param path: a ``vecnormalize.pkl`` (or hub ``vec_normalize.pkl``).
    :param origin: what the statistics belong to, for messages.
    :param trusted: whether unpickling the file is allowed (a downloaded file runs code).
    :raises ConfigError: for a missing, untrusted or unreadable file.
    """
    from stable_baselines3.common.vec_env import VecNormalize

    if not path.is_file():
        raise ConfigError(
            f"{origin or path.parent}: its run normalised observations but {str(path)!r} is missing; "
            "a model cannot be played without its statistics"
        )
    if not trusted:
        raise ConfigError(f"{origin}: loading {path.name} unpickles code from a downloaded file; pass --trust-pickles")
    try:
        with path.open("rb") as handle:
            stats = pickle.load(handle)
    except (pickle.UnpicklingError, EOFError, AttributeError, ImportError, ValueError, OSError) as exc:
        raise ConfigError(f"cannot read normalisation statistics {str(path)!r}: {type(exc).__name__}: {exc}") from None
    if not isinstance(stats, VecNormalize):
        raise ConfigError(f"{str(path)!r} holds a {type(stats).__name__}, not SB3's VecNormalize statistics")
    stats.training = False
    stats.norm_reward = False
    return stats


def stats_path(model: Path, task: str) -> Path:
    """The statistics file that belongs to a model zip, by rl-zoo's layout.

    - ``<run>/best_model.zip``: ``<run>/<task>/vecnormalize_best.pkl``;
    - ``<run>/rl_model_<k>_steps.zip`` (``--save-freq``): SB3's ``<run>/rl_model_vecnormalize_<k>_steps.pkl``;
    - a hub folder (``vec_normalize.pkl`` beside the model, no ``<task>/`` folder): that file;
    - any other zip (the final ``<run>/<task>.zip``): ``<zip folder>/<task>/vecnormalize.pkl``.
    """
    import re

    folder = model.parent
    if model.name == "best_model.zip":
        return folder / task / BEST_STATS_FILE
    checkpoint = re.fullmatch(r"rl_model_(\d+)_steps\.zip", model.name)
    if checkpoint is not None:
        return folder / f"rl_model_vecnormalize_{checkpoint.group(1)}_steps.pkl"
    if (folder / HUB_STATS_FILE).is_file() or not (folder / task).is_dir():
        return folder / HUB_STATS_FILE  # a hub folder: config files beside the model
    return folder / task / STATS_FILE


def tag(vec_normalize: Any, task: str) -> Any:
    """Name ``task`` in ``vec_normalize``: every file its statistics are saved to then says whose they are."""
    setattr(vec_normalize, TASK_ATTR, task)
    return vec_normalize


def check_task(stats: Any, task: str, stats_origin: str, model_origin: str) -> None:
    """Refuse statistics gathered on another task than ``task`` (untagged statistics pass).

    :raises ConfigError: naming both files and both tasks.
    """
    # vars(), not getattr: a VecEnvWrapper looks a missing attribute up in its env, which a
    # loaded file has none of (SB3 recurses until the interpreter gives up).
    theirs = vars(stats).get(TASK_ATTR)
    if theirs is not None and theirs != task:
        raise ConfigError(
            f"{stats_origin} holds statistics of {theirs}, but {model_origin} plays {task}: "
            "these statistics belong to another run"
        )


def check_matches(stats: Any, model: Any, stats_origin: str, model_origin: str, task: str | None = None) -> None:
    """Refuse statistics of another task (``task``, when given) or another observation shape than the model's.

    :raises ConfigError: naming both files and both tasks or shapes.
    """
    if task is not None:
        check_task(stats, task, stats_origin, model_origin)
    mean = getattr(getattr(stats, "obs_rms", None), "mean", None)
    want = getattr(model.observation_space, "shape", None)
    have = getattr(mean, "shape", None)
    if have is not None and want is not None and tuple(have) != tuple(want):
        raise ConfigError(
            f"{stats_origin} normalises observations of shape {tuple(have)}, but {model_origin} takes {tuple(want)}: "
            "these statistics belong to another run"
        )


def run_normalizes(config: dict[str, Any]) -> bool:
    """Whether a run's resolved ``config.yml`` says it trained with normalisation."""
    value = config.get("normalize")
    return value is not None and value is not False


def state_of(vec_normalize: Any) -> dict[str, Any]:
    """Everything of a training ``VecNormalize`` that exact resume must put back (copies)."""
    import copy

    # old_obs and old_reward exist once the env has been reset or stepped.
    names = ("obs_rms", "ret_rms", "returns", "old_obs", "old_reward", "training", "norm_obs", "norm_reward")
    return {name: copy.deepcopy(vars(vec_normalize)[name]) for name in names if name in vars(vec_normalize)}


def set_state(vec_normalize: Any, state: dict[str, Any]) -> None:
    """Put :func:`state_of`'s values back into ``vec_normalize`` (copies, so later updates do not alias)."""
    import copy

    for name, value in state.items():
        setattr(vec_normalize, name, copy.deepcopy(value))
