"""Agents and the envs they were trained in, for every CLI that loads one (evaluate, push_to_hub).

An :class:`AgentSource` says where a model zip is and which wrapper settings it was trained
with, read from (in this order) the run's ``run.yml``, rl-zoo's ``env_kwargs.yml`` or
``config.yml`` beside the model, or the protocol (baselines); ``--env-kwargs`` go on top
(:func:`env_settings`). Sources: a run folder in rl-zoo's layout (:func:`from_run_folder`), a
model file (:func:`from_model_file`), a hub repository (:func:`from_hub`) or a baseline policy
(:func:`baseline_source`). :func:`load_model` loads the model (refusing untrusted pickles),
:func:`make_env` builds its env and :func:`check_spaces` refuses a model that does not fit it.
"""

from __future__ import annotations

import pickle
import re
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import wrappers
from harness.agents.baselines import check_baseline
from harness.algorithms import registry
from harness.algorithms.classes import class_for_model, get_algo
from harness.cli.errors import ConfigError, check_int
from harness.records import run_record

#: Env kwargs that select the wrappers (render options are chosen per evaluation).
WRAPPER_KWARGS = ("observation", "frame_stack", "action_repeat", "render_quality")


@dataclass(frozen=True)
class AgentSource:
    """Where an agent comes from and the env it was trained in.

    :param algo: algorithm name (``random``/``zero`` for baselines).
    :param task: short task name.
    :param env_kwargs: the wrapper settings of training (``WRAPPER_KWARGS``).
    :param model_path: the model zip (``None`` for baselines).
    :param origin: a human-readable description (run folder, file or hub repository).
    :param trusted: whether unpickling the file is allowed.
    :param folder: the folder holding the model's config files, if any.
    :param record: the run's ``run.yml`` (empty for baselines and bare model files).
    :param settings_source: where ``env_kwargs`` come from: ``run.yml``, rl-zoo's
        ``env_kwargs.yml``/``config.yml``, ``protocol`` (baselines), or ``""`` (nothing recorded).
    :param stats: the ``VecNormalize`` statistics the model needs, when its run normalised
        (``harness.config.normalization``; the file may be missing, which :func:`load_stats` refuses).
    """

    algo: str
    task: str
    env_kwargs: dict[str, Any]
    model_path: Path | None = None
    origin: str = ""
    trusted: bool = True
    folder: Path | None = None
    record: dict[str, Any] = field(default_factory=dict)
    settings_source: str = "run.yml"
    stats: Path | None = None


def wrapper_kwargs(settings: dict[str, Any]) -> dict[str, Any]:
    """The wrapper-selecting part (``WRAPPER_KWARGS``) of a run's recorded env settings."""
    return {k: settings[k] for k in WRAPPER_KWARGS if k in settings}


def protocol_env_kwargs(task: str, protocol: str = "default") -> dict[str, Any]:
    """The env settings every algorithm of ``protocol`` trains ``task`` with (for baselines)."""
    from harness.config.entries import resolve_hyperparams

    spec = wrappers.resolve_task(task)
    # Every algorithm of a protocol shares the env settings of a task; SAC has pixel and
    # features entries in both protocols.
    resolved = resolve_hyperparams("sac", spec, protocol, None, {}, {})
    return dict(resolved.env_kwargs)


def _source_from_run_record(model: Path, folder: Path, origin: str, trusted: bool) -> AgentSource:
    """Describe ``model`` by the ``run.yml`` in ``folder``."""
    record = run_record.read_mapping(folder / "run.yml")
    missing = [key for key in ("algo", "task", "env") if key not in record]
    if missing:
        raise ConfigError(f"{folder / 'run.yml'} lacks {missing}")
    return AgentSource(
        algo=str(record["algo"]),
        task=str(record["task"]),
        env_kwargs=wrapper_kwargs(record["env"] or {}),
        model_path=model,
        origin=origin,
        trusted=trusted,
        folder=folder,
        record=record,
    )


def _zoo_env_kwargs(model: Path, task: str) -> tuple[dict[str, Any], str] | None:
    """Env settings from rl-zoo's ``env_kwargs.yml`` or ``config.yml`` of the model's run."""
    for name in ("env_kwargs.yml", "config.yml"):
        folder = records_folder(model, name, task)
        if folder is None:
            continue
        data = run_record.read_zoo_config(folder / name)
        if not isinstance(data, dict):
            continue
        settings = data if name == "env_kwargs.yml" else (data.get("env_kwargs") or {})
        if isinstance(settings, dict):
            return wrapper_kwargs(settings), name
    return None


def records_folder(model: Path, name: str = "run.yml", task: str | None = None) -> Path | None:
    """The folder holding the records file ``name`` of the run ``model`` belongs to (``None``: none).

    The one rule every reader of a model's records follows: beside the model (a hub folder),
    else in one sub-folder (rl-zoo's ``<run>/<task>/`` beside ``<run>/<task>.zip``,
    ``best_model.zip`` and ``rl_model_<k>_steps.zip``), the one named after the model or
    ``task`` when there are several. A sub-folder that holds a model of its own is a hub folder
    written into the run (``push_to_hub``'s default ``<run>/hub/``), not the run's records.
    """
    if (model.parent / name).is_file():
        return model.parent
    nested = [p.parent for p in sorted(model.parent.glob(f"*/{name}")) if not any(p.parent.glob("*.zip"))]
    for preferred in (model.stem, task):
        if preferred and model.parent / preferred in nested:
            return model.parent / preferred
    return nested[0] if len(nested) == 1 else None


def recorded_task(model: Path) -> tuple[str, Path] | None:
    """The task the run of ``model`` trained on and the ``run.yml`` that says so (``None``: no record)."""
    folder = records_folder(model)
    if folder is None:
        return None
    task = run_record.read_mapping(folder / "run.yml").get("task")
    return (str(task), folder / "run.yml") if task else None


def from_model_file(
    path: str | Path, algo: str | None = None, task: str | None = None, *, origin: str = "", trusted: bool = True
) -> AgentSource:
    """Describe the agent in a model zip, reading its run's settings when they are beside it.

    Without a ``run.yml`` nearby, ``algo`` and ``task`` must be given and the task's own
    observation preset is assumed (override with ``--env-kwargs``).
    """
    model = Path(path)
    if model.is_dir():
        raise ConfigError(f"model file {str(model)!r} is a folder: name the .zip in it, or use -f, --algo and --env")
    if not model.is_file():
        raise ConfigError(f"model file {str(model)!r} does not exist")
    if not zipfile.is_zipfile(model):
        raise ConfigError(f"model file {str(model)!r} is not a zip saved by Stable-Baselines3 (corrupt or truncated?)")
    with zipfile.ZipFile(model) as archive:
        names = archive.namelist()
    if "data" not in names:
        shown = ", ".join(names[:4]) + (", ..." if len(names) > 4 else "")
        raise ConfigError(
            f"model file {str(model)!r} is a zip but not a Stable-Baselines3 model (no 'data' entry; it holds {shown})"
        )
    folder = records_folder(model)
    source = _source_from_run_record(model, folder, origin or str(model), trusted) if folder else None
    if source is None:
        if algo is None or task is None:
            raise ConfigError(
                f"no run.yml beside {str(model)!r} (nor in one sub-folder); pass --algo and --env to say what it is"
            )
        name = wrappers.resolve_task(task).name
        zoo = _zoo_env_kwargs(model, name)
        if zoo is not None:
            kwargs, where = zoo
            return _with_stats(
                AgentSource(algo, name, kwargs, model, origin or str(model), trusted, settings_source=where)
            )
        # Nothing records the wrappers it was trained with: evaluate() refuses to guess them.
        return AgentSource(algo, name, {}, model, origin or str(model), trusted, settings_source="")
    if algo is not None and algo != source.algo:
        raise ConfigError(f"--algo {algo!r} does not match {str(model)!r}, which {source.algo!r} trained")
    if task is not None and wrappers.resolve_task(task).name != source.task:
        raise ConfigError(f"--env {task!r} does not match {str(model)!r}, which was trained on {source.task!r}")
    return _with_stats(source)


def _config_of(model: Path, task: str) -> dict[str, Any]:
    # The resolved hyperparameters: config.yml of the model's run (ours and rl-zoo's alike).
    folder = records_folder(model, "config.yml", task)
    if folder is None:
        return {}
    data = run_record.read_zoo_config(folder / "config.yml")
    return data if isinstance(data, dict) else {}


def _with_stats(source: AgentSource) -> AgentSource:
    """``source`` with the path of its normalisation statistics, when its run normalised."""
    from dataclasses import replace

    from harness.config import normalization

    if source.model_path is None:
        return source
    config = _config_of(source.model_path, source.task)
    stats = normalization.stats_path(source.model_path, source.task)
    if not normalization.run_normalizes(config):
        if not stats.is_file():
            return source
        # What plays a model is what trained it: statistics beside it mean it saw normalised
        # observations, and playing it raw gives other returns without a word.
        if "normalize" in config:
            raise ConfigError(
                f"{source.origin}: its config says normalize: {config['normalize']!r}, but {str(stats)!r} sits beside "
                "the model; one of the two files is not this run's: remove the wrong one"
            )
        import sys

        print(f"note: no config says whether {source.origin} normalised; using {stats} beside it", file=sys.stderr)
        return replace(source, stats=stats)
    if source.model_path.name == "best_model.zip" and not stats.is_file():
        # A run written by rl-zoo keeps one file for the best and the final model (its #278).
        fallback = stats.with_name(normalization.STATS_FILE)
        if fallback.is_file():
            import sys

            print(
                f"note: no {stats.name}; using {fallback} (rl-zoo keeps one file for best and final)", file=sys.stderr
            )
            stats = fallback
    return replace(source, stats=stats)


def load_stats(source: AgentSource) -> Any:
    """The frozen ``VecNormalize`` statistics of ``source``'s model, or ``None`` when it needs none.

    :raises ConfigError: when its run normalised and the file is missing or unreadable.
    """
    from harness.config import normalization

    if source.stats is None:
        return None
    return normalization.load_stats(source.stats, origin=source.origin, trusted=source.trusted)


def _checkpoint_steps(path: Path) -> int:
    match = re.fullmatch(r"rl_model_(\d+)_steps\.zip", path.name)
    return int(match.group(1)) if match else -1


def from_run_folder(
    algo: str,
    task: str,
    log_folder: str | Path,
    exp_id: int = 0,
    *,
    load_best: bool = False,
    load_checkpoint: int | None = None,
    load_last_checkpoint: bool = False,
) -> AgentSource:
    """Find a run in rl-zoo's layout ``<log folder>/<algo>/<task>_<exp id>/`` (exp id 0: the latest)."""
    from rl_zoo3.utils import get_latest_run_id

    get_algo(algo)
    algo = registry.canonical(algo)  # --algo TD3 finds logs/td3/
    name = wrappers.resolve_task(task).name
    algo_folder = Path(log_folder) / algo
    if exp_id < 0:
        check_int("--exp-id (0: the latest run)", exp_id, 0)
    if exp_id == 0:
        exp_id = get_latest_run_id(str(algo_folder), name)
    run = algo_folder / f"{name}_{exp_id}"
    if not run.is_dir():
        existing = sorted(p.name for p in algo_folder.glob(f"{name}_*")) if algo_folder.is_dir() else []
        raise ConfigError(f"no run folder {str(run)!r}; runs of {algo} on {name} there: {existing or 'none'}")
    if load_best:
        model = run / "best_model.zip"
    elif load_checkpoint is not None:
        model = run / f"rl_model_{load_checkpoint}_steps.zip"
        if not model.is_file():
            have = sorted(_checkpoint_steps(p) for p in run.glob("rl_model_*_steps.zip"))
            raise ConfigError(
                f"no checkpoint at {load_checkpoint} steps in {str(run)!r}; checkpoints: {have or 'none'}"
            )
    elif load_last_checkpoint:
        checkpoints = sorted(run.glob("rl_model_*_steps.zip"), key=_checkpoint_steps)
        if not checkpoints:
            raise ConfigError(f"no checkpoints (rl_model_*_steps.zip) in {str(run)!r}; train with --save-freq")
        model = checkpoints[-1]
    else:
        model = run / f"{name}.zip"
    if not model.is_file():
        raise _missing_model(run, name, model, load_best)
    return from_model_file(model, algo, name, origin=str(model))


def _missing_model(run: Path, name: str, model: Path, load_best: bool) -> ConfigError:
    """Why ``model`` is not in ``run``: no best model yet, a collected run's records only, or unfinished."""
    if load_best and (run / f"{name}.zip").is_file():
        args = run_record.read_mapping(run / name / "args.yml", missing_ok=True)
        return ConfigError(
            f"{str(run)!r} finished without a best_model.zip: it is written at each new best evaluation, "
            f"every --eval-freq steps (this run: {args.get('eval_freq', '?')}, budget "
            f"{args.get('n_timesteps', '?')}); leave out --load-best for its final model"
        )
    status = run_record.read_mapping(run / name / "run.yml", missing_ok=True).get("status")
    if status == "finished":
        # Collected run folders (results/*/runs) keep records, not models (sweep collect).
        why = "the run finished, but its models were not kept here (a collected run's records only?)"
    elif status in ("running", "interrupted", "failed"):
        why = f"the run is {status}: it writes {model.name} when it finishes"
    else:
        why = "no run.yml says what became of this run"
    return ConfigError(f"model file {str(model)!r} does not exist: {why}")


def check_repo_id(repo_id: str) -> None:
    """Raise ConfigError unless ``repo_id`` looks like a hub repository ``ORG/NAME``."""
    if not re.fullmatch(r"[\w.-]+/[\w.-]+", repo_id):
        raise ConfigError(f"--repo-id must look like ORG/NAME, got {repo_id!r}")


def from_hub(repo_id: str, revision: str | None = None, *, trust_pickles: bool = False) -> AgentSource:
    """Download (or take from the local cache) a repository in the layout ``harness.push_to_hub`` writes."""
    from huggingface_hub import snapshot_download
    from huggingface_hub.errors import HfHubHTTPError, LocalEntryNotFoundError

    check_repo_id(repo_id)
    try:
        folder = Path(snapshot_download(repo_id, revision=revision))
    except LocalEntryNotFoundError:
        raise ConfigError(
            f"{repo_id!r} is not in the local hub cache and the hub cannot be reached (offline?)"
        ) from None
    except (HfHubHTTPError, OSError, ValueError) as exc:
        raise ConfigError(f"cannot download {repo_id!r}: {' '.join(str(exc).split())}") from None
    models = sorted(p for p in folder.glob("*.zip") if p.name != "train_eval_metrics.zip")
    if len(models) != 1:
        raise ConfigError(f"{repo_id!r} should hold exactly one model zip, found {[p.name for p in models]}")
    origin = f"hub:{repo_id}" + (f"@{revision}" if revision else "")
    return from_model_file(models[0], origin=origin, trusted=trust_pickles)


def baseline_source(policy: str, task: str, env_kwargs: dict[str, Any] | None = None) -> AgentSource:
    """A baseline policy on ``task`` with the default protocol's env settings (or ``env_kwargs``)."""
    check_baseline(policy)
    name = wrappers.resolve_task(task).name
    settings = env_kwargs if env_kwargs is not None else protocol_env_kwargs(name)
    return AgentSource(policy, name, dict(settings), origin=f"baseline:{policy}", settings_source="protocol")


def _saved_data(path: Path) -> dict[str, Any] | None:
    # The JSON of an SB3 zip's "data" entry, without loading its parameters (None when unreadable).
    import json

    try:
        with zipfile.ZipFile(path) as archive:
            data = json.loads(archive.read("data"))
    except (zipfile.BadZipFile, KeyError, ValueError, OSError):
        return None
    return data if isinstance(data, dict) else None


def saved_policy_module(path: Path) -> str | None:
    """The module of the policy class an SB3 zip records (``None`` when unreadable: loading then says why)."""
    data = _saved_data(path)
    module = data.get("policy_class", {}).get("__module__") if data is not None else None
    return str(module) if module else None


def saved_observation_space(path: Path) -> Any:
    """The observation space an SB3 zip records, read without its parameters (``None`` when unreadable)."""
    import json

    from stable_baselines3.common.save_util import json_to_data

    data = _saved_data(path)
    if data is None or "observation_space" not in data:
        return None
    return json_to_data(json.dumps({"observation_space": data["observation_space"]})).get("observation_space")


def load_model(source: AgentSource, device: str = "auto") -> Any:
    """Load the model of ``source``; refuse untrusted files and turn load failures into one line."""
    if source.model_path is None:
        raise ConfigError(f"{source.origin} has no model file")
    if not source.trusted:
        raise ConfigError(
            f"{source.origin}: loading {source.model_path.name} unpickles code from a downloaded file; "
            "pass --trust-pickles if you trust its author"
        )
    saved = saved_policy_module(source.model_path)
    cls = class_for_model(source.algo, saved)
    policies = {policy.__module__ for policy in getattr(cls, "policy_aliases", {}).values()}
    if saved and policies and saved not in policies:
        # The record beside the zip (an edited or mixed-up run.yml), or --algo for a bare zip,
        # names another algorithm than the one that saved it: SB3 would fail deep inside.
        said_by, verdict = (
            ("the record beside it", "the model and its record disagree")
            if source.folder is not None
            else ("--algo", "pass the --algo that trained it")
        )
        raise ConfigError(
            f"{str(source.model_path)!r} holds a {saved} policy, but {said_by} says {source.algo} "
            f"(whose policies live in {', '.join(sorted(policies))}): {verdict}"
        )
    if cls is not get_algo(source.algo):
        import sys

        print(f"note: {source.model_path.name} was saved by the earlier {source.algo} ({cls.__name__}); loaded with it",
              file=sys.stderr)  # fmt: skip
    # Schedules are only used by training; not unpickling them also survives Python upgrades.
    custom_objects = {"learning_rate": 0.0, "lr_schedule": lambda _: 0.0, "clip_range": lambda _: 0.0}
    try:
        return cls.load(source.model_path, device=device, custom_objects=custom_objects)
    except MODEL_LOAD_ERRORS as exc:
        raise ConfigError(f"cannot load model {str(source.model_path)!r}: {load_error_text(exc)}") from None


#: What SB3's ``load`` raises for a damaged zip: a torn archive, a missing entry, garbage in the
#: parameters' ``.pth`` files (torch's unpickler), parameters of other shapes.
MODEL_LOAD_ERRORS = (
    zipfile.BadZipFile,
    pickle.UnpicklingError,
    KeyError,
    ValueError,
    RuntimeError,
    EOFError,
    OSError,
    TypeError,
)


def load_error_text(exc: BaseException) -> str:
    """One line (at most 300 characters) of a model-loading error, with its type when the text is bare."""
    text = " ".join(str(exc).split())[:300]
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def check_spaces(model: Any, env: Any, source: AgentSource) -> None:
    """Raise ConfigError unless ``model`` was trained on ``env``'s spaces (images as SB3 transposes them)."""
    from stable_baselines3.common.base_class import BaseAlgorithm

    seen = BaseAlgorithm._wrap_env(env, verbose=0, monitor_wrapper=False)
    for kind, expected in (("observation", seen.observation_space), ("action", seen.action_space)):
        trained = getattr(model, f"{kind}_space")
        if trained != expected:
            raise ConfigError(
                f"model {str(source.model_path)!r} was trained on {kind} space {trained}, "
                f"but {source.task} with {source.env_kwargs or 'its preset'} gives {expected}"
            )


def env_settings(source: AgentSource, overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """The env kwargs to play ``source`` with: the recorded settings with ``overrides`` (``--env-kwargs``) on top.

    :raises ConfigError: when nothing recorded the settings and no override states them (the
        wrappers are never guessed), or when the result is not a valid set of env kwargs.
    """
    from wrappers.factory import check_env_kwargs

    if not source.settings_source and not overrides:
        raise ConfigError(
            f"the env settings {source.origin} was trained with are unknown: no run.yml, no rl-zoo env_kwargs.yml "
            "or config.yml beside it; state them with --env-kwargs (e.g. action_repeat:2 frame_stack:3)"
        )
    env_kwargs = {**source.env_kwargs, **(overrides or {})}
    check_env_kwargs(source.task, env_kwargs)
    return env_kwargs


def make_env(source: AgentSource, env_kwargs: dict[str, Any], render_size: int | None = None) -> Any:
    """The env of ``source``'s task with ``env_kwargs`` (from :func:`env_settings`), rendering frames if sized."""
    render: dict[str, Any] = {}
    if render_size:
        render = {"render_mode": "rgb_array", "render_size": (render_size, render_size)}
    return wrappers.make_env(source.task, **env_kwargs, **render)
