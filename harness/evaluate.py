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
import dataclasses
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from harness.agents.baselines import BASELINES, baseline_policy
from harness.agents.loading import (
    AgentSource,
    baseline_source,
    check_spaces,
    env_settings,
    from_hub,
    from_model_file,
    from_run_folder,
    load_model,
    load_stats,
    make_env,
)
from harness.agents.rollout import EpisodeStats, FrameRecorder, Policy, check_video_path, play_episodes, write_video
from harness.algorithms import registry
from harness.cli import flags as cli_args
from harness.cli import threads
from harness.cli.devices import check_device
from harness.cli.errors import ConfigError, check_int, check_output_file, choice_error, run_cli
from harness.cli.flags import flag, parse_args

#: Default first episode seed: apart from training seeds (small) and training-time evaluation (+1e6).
DEFAULT_SEED = 2_000_000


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
    :param overridden_keys: the settings ``--env-kwargs`` gave.
    """

    source: AgentSource
    stats: EpisodeStats
    seed: int
    deterministic: bool
    env_kwargs: dict[str, Any]
    video: Path | None = None
    video_frames: int = 0
    overridden: bool = False
    overridden_keys: tuple[str, ...] = ()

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


def model_policy(model: Any, stats: Any, deterministic: bool) -> Policy:
    """``model``'s actions for one observation, normalised by its frozen ``VecNormalize`` ``stats`` when given.

    The statistics are the run's own (``harness.agents.loading.load_stats``), so the model sees what
    its evaluation callback showed it during training.
    """
    if stats is None:
        return lambda obs: model.predict(obs, deterministic=deterministic)[0]
    return lambda obs: model.predict(stats.normalize_obs(obs), deterministic=deterministic)[0]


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
    check_int("-n/--n-episodes", n_episodes)
    video_path = check_video_path(video) if video is not None else None
    env_kwargs = env_settings(source, env_overrides)
    model = load_model(source, device) if source.algo not in BASELINES else None
    stats = load_stats(source) if model is not None else None
    env = make_env(source, env_kwargs, video_size if video_path else None)
    try:
        policy: Policy
        if model is None:
            policy = baseline_policy(source.algo, env, seed)
        else:
            check_spaces(model, env, source)
            if stats is not None:
                from harness.config import normalization

                normalization.check_matches(stats, model, str(source.stats), source.origin)
            policy = model_policy(model, stats, deterministic)
        recorder = FrameRecorder(video_episodes, video_max_frames) if video_path else None
        stats = play_episodes(env, policy, n_episodes, seed, recorder)
    finally:
        env.close()
    frames = 0
    if video_path is not None and recorder is not None:
        write_video(recorder.frames, video_path, fps)
        frames = len(recorder.frames)
    given = tuple(sorted(env_overrides or {}))
    return Evaluation(source, stats, seed, deterministic, env_kwargs, video_path, frames, bool(env_overrides), given)


def _algo_help() -> str:
    # Read when the parser is built: plug-ins register algorithms after this module is imported.
    return f"one of: {', '.join([*registry.names(), *BASELINES])}"


@dataclass(frozen=True)
class Args:
    """The flags, typed and checked: each field is one flag (rl-zoo's ``enjoy`` names where they exist).

    ``None`` means the flag was not given; ``load_checkpoint`` is a step count.
    """

    algo: str | None = flag("--algo", default=None, help=_algo_help)
    env: str | None = flag("--env", default=None, help="task name (required with -f or --algo random/zero)")
    folder: str | None = flag("-f", "--folder", default=None, help="log folder of runs (rl-zoo layout)")
    exp_id: int = flag("--exp-id", default=0, help="run number (0: the latest)")
    load_best: bool = flag("--load-best", default=False, exclusive="which", help="the best model kept by evaluation")
    load_checkpoint: int | None = flag(
        "--load-checkpoint", default=None, exclusive="which", help="the checkpoint at K steps"
    )
    load_last_checkpoint: bool = flag(
        "--load-last-checkpoint", default=False, exclusive="which", help="the latest checkpoint"
    )
    model: str | None = flag("--model", default=None, help="a model zip (its run.yml is read when beside it)")
    repo_id: str | None = flag(
        "--repo-id", default=None, help="a hub repository ORG/NAME (downloaded or from the cache)"
    )
    revision: str | None = flag("--revision", default=None, help="hub revision (branch, tag or commit)")
    trust_pickles: bool = flag("--trust-pickles", default=False, help="allow loading a model downloaded from the hub")
    n_episodes: int = flag("-n", "--n-episodes", default=10, help="number of episodes")
    seed: int = flag("--seed", default=DEFAULT_SEED, help="seed of the first episode")
    stochastic: bool = flag("--stochastic", default=False, help="sample actions instead of the policy's mode")
    env_kwargs: list[str] | None = flag("--env-kwargs", default=None, help="env options, key:value, over the run's")
    device: str = flag("--device", default="auto", help="torch device")
    num_threads: int = threads.flag()
    json: str | None = flag("--json", default=None, help="write the result as JSON to this file ('-': standard output)")
    video: str | None = flag("--video", default=None, help="write the first episodes as .mp4 or .gif")
    video_episodes: int = flag("--video-episodes", default=1, help="episodes to film")
    video_size: int = flag("--video-size", default=256, help="video frame height and width")
    fps: int = flag("--fps", default=25, help="video frames per second")

    def __post_init__(self) -> None:
        """Check the values no other flag decides (those are checked by :func:`source_from_args`)."""
        check_int("-n/--n-episodes", self.n_episodes)
        check_device("--device", self.device)
        check_int("--video-episodes", self.video_episodes)
        check_int("--video-size", self.video_size, 16)
        check_int("--fps", self.fps)


def build_parser() -> argparse.ArgumentParser:
    """The CLI, generated from :class:`Args`."""
    return cli_args.build_parser(Args, "python -m harness.evaluate", __doc__.splitlines()[0])


def _algo_name(algo: str | None) -> str | None:
    # --algo TD3 or RANDOM: the registered (lower-case) spelling, as harness.train takes it.
    if algo is None or algo.lower() in BASELINES:
        return None if algo is None else algo.lower()
    return registry.canonical(algo)


def source_from_args(args: Args) -> AgentSource:
    """Pick the loading path the flags ask for (``--algo`` in any case)."""
    args = dataclasses.replace(args, algo=_algo_name(args.algo))
    given = (("-f", args.folder), ("--model", args.model), ("--repo-id", args.repo_id))
    paths = [name for name, value in given if value]
    if args.algo in BASELINES:
        if paths or not args.env:
            raise ConfigError(f"--algo {args.algo} takes --env TASK and none of -f/--model/--repo-id")
        return baseline_source(args.algo, args.env)
    if len(paths) != 1:
        raise ConfigError(f"give exactly one of -f (with --algo/--env), --model or --repo-id; got {paths or 'none'}")
    if args.algo is not None and args.algo not in registry.names():
        raise choice_error("--algo", args.algo, [*registry.names(), *BASELINES])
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
    # The one path given is neither -f nor --model: it is --repo-id.
    return from_hub(args.repo_id or "", args.revision, trust_pickles=args.trust_pickles)


#: Env settings that change how frames are rendered, not what happens in an episode of a state-vector task.
RENDER_KEYS = {"render_quality", "render_size", "render_mode"}


def _differing(recorded: dict[str, Any], here: dict[str, Any]) -> list[str]:
    # The settings in which two evaluations' episodes can differ (not the video's rendering of a
    # state-vector task).
    ignored = RENDER_KEYS if str(here.get("observation")) == "features" else set()
    return sorted(k for k in {*recorded, *here} - ignored if recorded.get(k) != here.get(k))


def _override_note(result: Evaluation) -> str:
    # On a state-vector task the camera only films the video: saying the settings were
    # "overridden" would suggest the episodes changed, which render settings cannot do there.
    render_only = set(result.overridden_keys) <= RENDER_KEYS
    if render_only and str(result.env_kwargs.get("observation")) == "features":
        keys = ", ".join(result.overridden_keys)
        return f"--env-kwargs {keys}: the video's rendering only; the episodes are the same"
    return "overridden by --env-kwargs"


def report(result: Evaluation) -> str:
    """The lines printed for a human."""
    s = result.stats
    mode = "" if result.source.algo in BASELINES else ("deterministic, " if result.deterministic else "stochastic, ")
    lines = [
        f"{result.source.algo} on {result.source.task} ({result.source.origin}), "
        f"{mode}seeds {result.seed}..{result.seed + len(s.returns) - 1}",
        f"env settings: {result.env_kwargs} (from {result.source.settings_source or '--env-kwargs'}"
        + (f", {_override_note(result)})" if result.overridden else ")"),
        "returns: " + " ".join(f"{r:.2f}" for r in s.returns),
        f"mean {s.mean:.3f} std {s.std:.3f} over {len(s.returns)} episodes (mean length {np.mean(s.lengths):.0f} "
        f"agent steps = {np.mean(s.lengths) * int(result.env_kwargs.get('action_repeat', 1)):.0f} control steps)",
    ]
    if result.video:
        lines.append(f"video: {result.video} ({result.video_frames} frames)")
    note = recorded_note(result)
    if note:
        lines.append(note)
    return "\n".join(lines)


def recorded_note(result: Evaluation) -> str | None:
    """How this evaluation compares with the ``results.json`` a hub folder ships, or ``None`` without one.

    Replays of the recorded episodes match bitwise only on the kind of CPU that recorded them
    (contact dynamics amplify last-bit differences over an episode), so the note says which.
    """
    from harness.records import run_record

    folder = result.source.folder
    path = folder / "results.json" if folder is not None else None
    if path is None or not path.is_file():
        return None
    recorded = json.loads(path.read_text())
    n = min(len(recorded.get("returns", [])), len(result.stats.returns))
    if recorded.get("seed") != result.seed or not n:
        mean = recorded.get("mean_return", float("nan"))
        return (
            f"results.json: {recorded.get('n_episodes')} other episodes (seed {recorded.get('seed')}), mean {mean:.3f}"
        )
    # The settings it replays and the episode lengths first: returns are often 0 on these tasks,
    # so equal returns alone say little (an action repeat of 4 instead of 2 halves the lengths).
    recorded_env = recorded.get("env_kwargs")
    differ = _differing(recorded_env, result.env_kwargs) if isinstance(recorded_env, dict) else []
    if isinstance(recorded_env, dict) and differ:
        here = result.env_kwargs
        shown = ", ".join(f"{k} {recorded_env.get(k)!r} there, {here.get(k)!r} here" for k in differ)
        return f"results.json: recorded with other env settings ({shown}); these episodes are not comparable"
    lengths = recorded.get("lengths")
    if isinstance(lengths, list) and list(lengths[:n]) != list(result.stats.lengths[:n]):
        return (
            f"results.json: the first {n} episodes last {sorted(set(result.stats.lengths[:n]))} agent steps here "
            f"and {sorted(set(lengths[:n]))} there: another model, settings or code"
        )
    same = np.allclose(recorded["returns"][:n], result.stats.returns[:n], rtol=0, atol=1e-6)
    then = recorded.get("eval_machine") or {}
    now = run_record.machine()

    def kind(m: dict[str, Any]) -> str:
        return f"{m.get('cpu', '?')} ({m.get('cpu_capability', '?')})"

    if same:
        return f"results.json: these {n} episodes match the recorded ones (recorded on {kind(then)})"
    where = (
        f"recorded on {kind(then)}, this machine is {kind(now)}: on another CPU kind the episodes differ and only "
        "the distribution of returns is comparable"
        if kind(then) != kind(now)
        else f"recorded on this CPU kind ({kind(now)}) and still different: another model, settings or code?"
    )
    then_mean = float(np.mean(recorded["returns"][:n]))
    return f"results.json: the first {n} episodes differ from the recorded ones (mean {then_mean:.3f}); {where}"


def main(argv: list[str] | None = None) -> int:
    """Entry point: exit code 2 with one line on bad input."""

    def body() -> None:
        from harness.config.values import parse_key_values

        args = parse_args(Args, build_parser(), argv)
        # Checked before the episodes are played: otherwise their result is lost at the end.
        for name, path in (("--json", args.json), ("--video", args.video)):
            if path is not None and path != "-":
                check_output_file(name, path)
        source = source_from_args(args)
        threads.apply(args.num_threads, source.task)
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
