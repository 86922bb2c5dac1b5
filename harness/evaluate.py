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

from harness.agents.baselines import BASELINES
from harness.agents.evaluation import DEFAULT_SEED, evaluate, report
from harness.agents.loading import (
    AgentSource,
    baseline_source,
    from_hub,
    from_model_file,
    from_run_folder,
)
from harness.algorithms import registry
from harness.cli import flags, threads
from harness.cli.devices import check_device
from harness.cli.errors import ConfigError, check_episode_seeds, check_int, check_output_file, choice_error, run_cli
from harness.cli.flags import flag, parse_args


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
        check_episode_seeds("--seed", self.seed, self.n_episodes)
        check_device("--device", self.device)
        check_int("--video-episodes", self.video_episodes)
        check_int("--video-size", self.video_size, 16)
        check_int("--fps", self.fps)


def build_parser() -> argparse.ArgumentParser:
    """The CLI, generated from :class:`Args`."""
    return flags.build_parser(Args, "python -m harness.evaluate", __doc__.splitlines()[0])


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
