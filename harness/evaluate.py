"""Evaluate a trained agent (or a baseline policy) for whole episodes, optionally filming it.

    python -m harness.evaluate --algo sac --env reach_site_features -f logs [--exp-id N]
        [--load-best | --load-checkpoint K | --load-last-checkpoint]
    python -m harness.evaluate --model logs/sac/reach_site_features_1/reach_site_features.zip
    python -m harness.evaluate --repo-id ORG/sac-reach_site_features --trust-pickles
    python -m harness.evaluate --algo random --env reach_site_features -n 20

The env is rebuilt from the run's ``run.yml`` (observation preset, frame stack, action repeat,
render quality), so the wrappers match training; a model whose spaces do not match the env is
refused with one line. Episode ``i`` starts from ``reset(seed=seed + i)``; the default seed is
apart from the training seeds and from training-time evaluation (``seed + 1e6``).

A model file unpickles Python objects when loaded, so a file downloaded from the hub is only
loaded with ``--trust-pickles`` (rl-zoo asks for the same explicit trust).
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

import wrappers
from harness.algos import ALGOS, get_algo
from harness.baselines import BASELINES, baseline_policy, check_baseline
from harness.errors import ConfigError, did_you_mean, run_cli
from harness.rollout import EpisodeStats, FrameRecorder, Policy, check_video_path, play_episodes, write_video

#: Default first episode seed: apart from training seeds (small) and training-time evaluation (+1e6).
DEFAULT_SEED = 2_000_000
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


def _read_yaml(path: Path) -> dict[str, Any]:
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ConfigError(f"cannot read {path}: {' '.join(str(exc).split())}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path} does not hold a mapping")
    return data


def wrapper_kwargs(settings: dict[str, Any]) -> dict[str, Any]:
    """The wrapper-selecting part (``WRAPPER_KWARGS``) of a run's recorded env settings."""
    return {k: settings[k] for k in WRAPPER_KWARGS if k in settings}


def protocol_env_kwargs(task: str, protocol: str = "default") -> dict[str, Any]:
    """The env settings every algorithm of ``protocol`` trains ``task`` with (for baselines)."""
    from harness.config import resolve_hyperparams

    spec = wrappers.resolve_task(task)
    # Every algorithm of a protocol shares the env settings of a task; SAC has pixel and
    # features entries in both protocols.
    resolved = resolve_hyperparams("sac", spec, protocol, None, {}, {})
    return dict(resolved.env_kwargs)


def _source_from_run_record(model: Path, folder: Path, origin: str, trusted: bool) -> AgentSource:
    """Describe ``model`` by the ``run.yml`` in ``folder``."""
    record = _read_yaml(folder / "run.yml")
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


class _ZooLoader(yaml.SafeLoader):
    """Reads rl-zoo's ``config.yml``, whose mappings are tagged ``OrderedDict`` lists of pairs."""


def _ordered_dict(loader: yaml.SafeLoader, node: yaml.Node) -> dict[str, Any]:
    # !!python/object/apply:collections.OrderedDict [[[key, value], ...]]: one argument, the pairs.
    if not isinstance(node, yaml.SequenceNode) or not node.value or not isinstance(node.value[0], yaml.SequenceNode):
        raise yaml.constructor.ConstructorError(None, None, "unexpected OrderedDict layout", node.start_mark)
    pairs = loader.construct_sequence(node.value[0], deep=True)
    return {str(k): v for k, v in pairs}


_ZooLoader.add_constructor("tag:yaml.org,2002:python/object/apply:collections.OrderedDict", _ordered_dict)


def _zoo_env_kwargs(model: Path) -> tuple[dict[str, Any], str] | None:
    """Env settings from rl-zoo's ``env_kwargs.yml`` or ``config.yml`` beside the model (or one level in)."""
    for name in ("env_kwargs.yml", "config.yml"):
        candidates = [model.parent / name, *sorted(model.parent.glob(f"*/{name}"))]
        for path in candidates:
            if not path.is_file():
                continue
            try:
                data = yaml.load(path.read_text(), Loader=_ZooLoader)  # a SafeLoader subclass
            except yaml.YAMLError as exc:
                raise ConfigError(f"cannot read {path}: {' '.join(str(exc).split())}") from None
            if isinstance(data, list):  # rl-zoo writes config.yml as a list of [key, value] pairs
                data = {str(k): v for k, v in data}
            if not isinstance(data, dict):
                continue
            settings = data if name == "env_kwargs.yml" else (data.get("env_kwargs") or {})
            if isinstance(settings, dict):
                return wrapper_kwargs(settings), path.name
    return None


def _find_config_folder(model: Path) -> Path | None:
    """The folder with the model's ``run.yml``: beside it (hub layout) or in ``<run>/<task>/`` (rl-zoo)."""
    if (model.parent / "run.yml").is_file():
        return model.parent
    nested = sorted(p.parent for p in model.parent.glob("*/run.yml"))
    return nested[0] if len(nested) == 1 else None


def from_model_file(
    path: str | Path, algo: str | None = None, task: str | None = None, *, origin: str = "", trusted: bool = True
) -> AgentSource:
    """Describe the agent in a model zip, reading its run's settings when they are beside it.

    Without a ``run.yml`` nearby, ``algo`` and ``task`` must be given and the task's own
    observation preset is assumed (override with ``--env-kwargs``).
    """
    model = Path(path)
    if not model.is_file():
        raise ConfigError(f"model file {str(model)!r} does not exist")
    if not zipfile.is_zipfile(model):
        raise ConfigError(f"model file {str(model)!r} is not a zip saved by Stable-Baselines3 (corrupt or truncated?)")
    folder = _find_config_folder(model)
    source = _source_from_run_record(model, folder, origin or str(model), trusted) if folder else None
    if source is None:
        if algo is None or task is None:
            raise ConfigError(
                f"no run.yml beside {str(model)!r} (nor in one sub-folder); pass --algo and --env to say what it is"
            )
        name = wrappers.resolve_task(task).name
        zoo = _zoo_env_kwargs(model)
        if zoo is not None:
            kwargs, where = zoo
            return AgentSource(algo, name, kwargs, model, origin or str(model), trusted, settings_source=where)
        # Nothing records the wrappers it was trained with: evaluate() refuses to guess them.
        return AgentSource(algo, name, {}, model, origin or str(model), trusted, settings_source="")
    if algo is not None and algo != source.algo:
        raise ConfigError(f"--algo {algo!r} does not match {str(model)!r}, which {source.algo!r} trained")
    if task is not None and wrappers.resolve_task(task).name != source.task:
        raise ConfigError(f"--env {task!r} does not match {str(model)!r}, which was trained on {source.task!r}")
    return source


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
    name = wrappers.resolve_task(task).name
    algo_folder = Path(log_folder) / algo
    if exp_id < 0:
        raise ConfigError(f"--exp-id must be >= 0 (0: the latest run), got {exp_id}")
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
        raise ConfigError(f"model file {str(model)!r} does not exist (an unfinished run?)")
    return from_model_file(model, algo, name, origin=str(model))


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


def load_model(source: AgentSource, device: str = "auto") -> Any:
    """Load the model of ``source``; refuse untrusted files and turn load failures into one line."""
    if source.model_path is None:
        raise ConfigError(f"{source.origin} has no model file")
    if not source.trusted:
        raise ConfigError(
            f"{source.origin}: loading {source.model_path.name} unpickles code from a downloaded file; "
            "pass --trust-pickles if you trust its author"
        )
    cls = get_algo(source.algo)
    # Schedules are only used by training; not unpickling them also survives Python upgrades.
    custom_objects = {"learning_rate": 0.0, "lr_schedule": lambda _: 0.0, "clip_range": lambda _: 0.0}
    try:
        return cls.load(source.model_path, device=device, custom_objects=custom_objects)
    except (zipfile.BadZipFile, KeyError, ValueError, RuntimeError, EOFError, OSError, TypeError) as exc:
        raise ConfigError(f"cannot load model {str(source.model_path)!r}: {' '.join(str(exc).split())[:300]}") from None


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


@dataclass(frozen=True)
class Evaluation:
    """The result of :func:`evaluate`.

    :param source: what was evaluated.
    :param stats: episode returns and lengths.
    :param seed: the first episode's seed.
    :param deterministic: whether actions were the policy's mode.
    :param env_kwargs: the env settings used.
    :param video: the video written, if any, and its frame count.
    :param overridden: whether ``--env-kwargs`` changed the recorded settings.
    """

    source: AgentSource
    stats: EpisodeStats
    seed: int
    deterministic: bool
    env_kwargs: dict[str, Any]
    video: Path | None = None
    video_frames: int = 0
    overridden: bool = False

    def as_dict(self) -> dict[str, Any]:
        """The machine-readable form written by ``--json``."""
        return {
            "algo": self.source.algo,
            "task": self.source.task,
            "origin": self.source.origin,
            "model": str(self.source.model_path) if self.source.model_path else None,
            "env_kwargs": self.env_kwargs,
            "env_settings_from": self.source.settings_source or "--env-kwargs",
            "seed": self.seed,
            "deterministic": self.deterministic,
            "n_episodes": len(self.stats.returns),
            "mean_return": self.stats.mean,
            "std_return": self.stats.std,
            "returns": list(self.stats.returns),
            "lengths": list(self.stats.lengths),
            "video": str(self.video) if self.video else None,
            "video_frames": self.video_frames,
        }


def evaluate(
    source: AgentSource,
    n_episodes: int = 10,
    *,
    seed: int = DEFAULT_SEED,
    deterministic: bool = True,
    env_overrides: dict[str, Any] | None = None,
    video: str | Path | None = None,
    video_episodes: int = 1,
    video_size: int = 256,
    video_max_frames: int | None = None,
    fps: int = 25,
    device: str = "auto",
) -> Evaluation:
    """Play ``n_episodes`` with the agent of ``source`` in the env it was trained in."""
    from wrappers.factory import check_env_kwargs

    if n_episodes < 1:
        raise ConfigError(f"-n/--n-episodes must be >= 1, got {n_episodes}")
    video_path = check_video_path(video) if video is not None else None
    if not source.settings_source and not env_overrides:
        raise ConfigError(
            f"the env settings {source.origin} was trained with are unknown: no run.yml, no rl-zoo env_kwargs.yml "
            "or config.yml beside it; state them with --env-kwargs (e.g. action_repeat:2 frame_stack:3)"
        )
    env_kwargs = {**source.env_kwargs, **(env_overrides or {})}
    check_env_kwargs(source.task, env_kwargs)
    model = load_model(source, device) if source.algo not in BASELINES else None
    render: dict[str, Any] = {"render_mode": "rgb_array", "render_size": (video_size, video_size)} if video_path else {}
    env = wrappers.make_env(source.task, **env_kwargs, **render)
    try:
        policy: Policy
        if model is None:
            policy = baseline_policy(source.algo, env, seed)
        else:
            check_spaces(model, env, source)
            policy = lambda obs: model.predict(obs, deterministic=deterministic)[0]  # noqa: E731
        recorder = FrameRecorder(video_episodes, video_max_frames) if video_path else None
        stats = play_episodes(env, policy, n_episodes, seed, recorder)
    finally:
        env.close()
    frames = 0
    if video_path is not None and recorder is not None:
        write_video(recorder.frames, video_path, fps)
        frames = len(recorder.frames)
    return Evaluation(source, stats, seed, deterministic, env_kwargs, video_path, frames, bool(env_overrides))


def build_parser() -> argparse.ArgumentParser:
    """The CLI flags (rl-zoo's ``enjoy`` names where they exist)."""
    p = argparse.ArgumentParser(prog="python -m harness.evaluate", description=__doc__.splitlines()[0])
    p.add_argument("--algo", help=f"one of: {', '.join([*ALGOS, *BASELINES])}")
    p.add_argument("--env", help="task name (required with -f or --algo random/zero)")
    p.add_argument("-f", "--folder", default=None, help="log folder of runs (rl-zoo layout)")
    p.add_argument("--exp-id", type=int, default=0, help="run number (0: the latest)")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--load-best", action="store_true", help="the best model kept by evaluation")
    which.add_argument("--load-checkpoint", type=int, default=None, help="the checkpoint at K steps")
    which.add_argument("--load-last-checkpoint", action="store_true", help="the latest checkpoint")
    p.add_argument("--model", default=None, help="a model zip (its run.yml is read when beside it)")
    p.add_argument("--repo-id", default=None, help="a hub repository ORG/NAME (downloaded or from the cache)")
    p.add_argument("--revision", default=None, help="hub revision (branch, tag or commit)")
    p.add_argument("--trust-pickles", action="store_true", help="allow loading a model downloaded from the hub")
    p.add_argument("-n", "--n-episodes", type=int, default=10, help="number of episodes")
    p.add_argument("--seed", type=int, default=DEFAULT_SEED, help="seed of the first episode")
    p.add_argument("--stochastic", action="store_true", help="sample actions instead of the policy's mode")
    p.add_argument("--env-kwargs", nargs="+", help="env options, key:value, over the run's")
    p.add_argument("--device", default="auto", help="torch device")
    p.add_argument("--num-threads", type=int, default=-1, help="torch threads (-1: torch's default)")
    p.add_argument("--json", default=None, help="write the result as JSON to this file ('-': standard output)")
    p.add_argument("--video", default=None, help="write the first episodes as .mp4 or .gif")
    p.add_argument("--video-episodes", type=int, default=1, help="episodes to film")
    p.add_argument("--video-size", type=int, default=256, help="video frame height and width")
    p.add_argument("--fps", type=int, default=25, help="video frames per second")
    return p


def source_from_args(args: argparse.Namespace) -> AgentSource:
    """Pick the loading path the flags ask for."""
    given = (("-f", args.folder), ("--model", args.model), ("--repo-id", args.repo_id))
    paths = [name for name, value in given if value]
    if args.algo in BASELINES:
        if paths or not args.env:
            raise ConfigError(f"--algo {args.algo} takes --env TASK and none of -f/--model/--repo-id")
        return baseline_source(args.algo, args.env)
    if len(paths) != 1:
        raise ConfigError(f"give exactly one of -f (with --algo/--env), --model or --repo-id; got {paths or 'none'}")
    if args.algo is not None and args.algo not in ALGOS:
        choices = [*ALGOS, *BASELINES]
        raise ConfigError(f"unknown algorithm {args.algo!r}; choose from {choices}.{did_you_mean(args.algo, choices)}")
    if args.folder:
        if not args.algo or not args.env:
            raise ConfigError("-f needs --algo and --env to find the run")
        return from_run_folder(
            args.algo,
            args.env,
            args.folder,
            args.exp_id,
            load_best=args.load_best,
            load_checkpoint=args.load_checkpoint,
            load_last_checkpoint=args.load_last_checkpoint,
        )
    if args.load_best or args.load_checkpoint is not None or args.load_last_checkpoint:
        raise ConfigError("--load-best/--load-checkpoint/--load-last-checkpoint need -f (a run folder)")
    if args.model:
        return from_model_file(args.model, args.algo, args.env)
    return from_hub(args.repo_id, args.revision, trust_pickles=args.trust_pickles)


def report(result: Evaluation) -> str:
    """The lines printed for a human."""
    s = result.stats
    mode = "" if result.source.algo in BASELINES else ("deterministic, " if result.deterministic else "stochastic, ")
    lines = [
        f"{result.source.algo} on {result.source.task} ({result.source.origin}), "
        f"{mode}seeds {result.seed}..{result.seed + len(s.returns) - 1}",
        f"env settings: {result.env_kwargs} (from {result.source.settings_source or '--env-kwargs'}"
        + (", overridden by --env-kwargs)" if result.overridden else ")"),
        "returns: " + " ".join(f"{r:.2f}" for r in s.returns),
        f"mean {s.mean:.3f} std {s.std:.3f} over {len(s.returns)} episodes (mean length {np.mean(s.lengths):.0f})",
    ]
    if result.video:
        lines.append(f"video: {result.video} ({result.video_frames} frames)")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Entry point: exit code 2 with one line on bad input."""
    args = build_parser().parse_args(argv)

    def body() -> None:
        import torch

        from harness.config import parse_key_values

        if args.num_threads > 0:
            torch.set_num_threads(args.num_threads)
        if args.video_episodes < 1 or args.video_size < 16 or args.fps < 1:
            raise ConfigError("--video-episodes and --fps must be >= 1 and --video-size >= 16")
        source = source_from_args(args)
        result = evaluate(
            source,
            args.n_episodes,
            seed=args.seed,
            deterministic=not args.stochastic,
            env_overrides=parse_key_values(args.env_kwargs, "--env-kwargs"),
            video=args.video,
            video_episodes=args.video_episodes,
            video_size=args.video_size,
            fps=args.fps,
            device=args.device,
        )
        text = json.dumps(result.as_dict(), indent=2) + "\n"
        if args.json == "-":
            # JSON on stdout for pipes, the human summary on stderr (as Unix tools do).
            print(report(result), file=sys.stderr)
            sys.stdout.write(text)
            return
        print(report(result))
        if args.json:
            Path(args.json).parent.mkdir(parents=True, exist_ok=True)
            Path(args.json).write_text(text)

    return run_cli(body)


if __name__ == "__main__":
    sys.exit(main())
