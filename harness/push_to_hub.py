"""Write a run's Hugging Face hub folder (rl-zoo's layout) and upload it when online.

    python -m harness.push_to_hub --algo sac --env reach_site_features -f logs --exp-id 1 \
        --repo-id ORG/sac-reach_site_features [--output-dir DIR] [--offline]

The folder holds ``<algo>-<task>.zip``, ``config.yml``, ``args.yml``, ``env_kwargs.yml``,
``vec_normalize.pkl`` (the ``VecNormalize`` statistics, when the run normalised),
``run.yml`` (seed, budget, commit, machine), ``results.json`` (a fresh evaluation),
``train_eval_metrics.zip`` (monitor and evaluation logs), ``replay.mp4`` and ``README.md`` (the
model card). ``python -m harness.evaluate --repo-id ORG/NAME --trust-pickles`` loads it back.
With ``--offline`` (or ``HF_HUB_OFFLINE=1``) only the folder is written. ``--without-optimizer-state``
ships the networks without Adam's moments (a DrQ-v2 pixel agent's 105 MB zip becomes 46 MB); the
agent plays the same, and the card says so.

``--output-dir`` must be missing, empty or a folder this command wrote (its ``.harness-hub-folder``
lists the files it wrote, and only those are replaced): a run folder, or any folder with other
files, is refused with one line, so no model, checkpoint or record of a run is ever deleted.
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass
from pathlib import Path

from harness.agents.evaluation import DEFAULT_SEED
from harness.agents.hub import upload, write_hub_folder
from harness.agents.loading import check_repo_id, from_run_folder
from harness.cli import flags, threads
from harness.cli.devices import check_device
from harness.cli.errors import check_episode_seeds, check_int, run_cli
from harness.cli.flags import flag, parse_args


@dataclass(frozen=True, kw_only=True)
class Args:
    """The flags, typed and checked: each field is one flag (rl-zoo's ``push_to_hub`` names where they exist).

    ``output_dir`` ``None``: ``<run>/hub``.
    """

    algo: str = flag("--algo", help="algorithm of the run")
    env: str = flag("--env", help="task of the run")
    folder: str = flag("-f", "--folder", help="log folder of runs (rl-zoo layout)")
    exp_id: int = flag("--exp-id", default=0, help="run number (0: the latest)")
    load_best: bool = flag("--load-best", default=False, help="publish best_model.zip instead of the final model")
    repo_id: str = flag("--repo-id", help="hub repository ORG/NAME")
    output_dir: str | None = flag("--output-dir", default=None, help="where to write the folder (default: <run>/hub)")
    offline: bool = flag("--offline", default=False, help="only write the folder")
    n_eval_episodes: int = flag("--n-eval-episodes", default=10, help="episodes of the evaluation in results.json")
    seed: int = flag("--seed", default=DEFAULT_SEED, help="seed of the first evaluation episode")
    video_length: int = flag("--video-length", default=250, help="frames of replay.mp4 (0: no video)")
    device: str = flag("--device", default="auto", help="torch device")
    num_threads: int = threads.flag()
    commit_message: str = flag("-m", "--commit-message", default="Upload rmbench-sb3 agent", help="hub commit message")
    without_optimizer_state: bool = flag(
        "--without-optimizer-state",
        default=False,
        help="ship the model zip without the optimizers' state (Adam's moments: over half of a DrQ-v2 zip); "
        "it plays the same",
    )

    def __post_init__(self) -> None:
        """Check the repository id and the counts before any run is read."""
        check_repo_id(self.repo_id)
        check_device("--device", self.device)
        check_int("--n-eval-episodes", self.n_eval_episodes)
        check_episode_seeds("--seed", self.seed, self.n_eval_episodes)
        check_int("--video-length", self.video_length, 0)


def build_parser() -> argparse.ArgumentParser:
    """The CLI, generated from :class:`Args`."""
    return flags.build_parser(Args, "python -m harness.push_to_hub", __doc__.splitlines()[0])


def main(argv: list[str] | None = None) -> int:
    """Entry point: exit code 2 with one line on bad input or a failed upload."""

    def body() -> None:
        args = parse_args(Args, build_parser(), argv)
        source = from_run_folder(args.algo, args.env, args.folder, args.exp_id, load_best=args.load_best)
        threads.apply(args.num_threads, source.task)
        output = args.output_dir or Path(str(source.model_path)).parent / "hub"
        folder = write_hub_folder(
            source,
            args.repo_id,
            output,
            n_eval_episodes=args.n_eval_episodes,
            seed=args.seed,
            video_length=args.video_length,
            device=args.device,
            optimizer_state=not args.without_optimizer_state,
        )
        print(f"wrote {folder}")
        if args.offline or os.environ.get("HF_HUB_OFFLINE", "0").lower() in ("1", "true", "yes"):
            print("offline: not uploaded")
            return
        print(f"uploaded: {upload(folder, args.repo_id, args.commit_message)}")

    return run_cli(body)


if __name__ == "__main__":
    sys.exit(main())
