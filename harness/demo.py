"""``make demo``: build every registered task, then play one random-policy episode.

Usage: ``python -m harness.demo [--task reach_site] [--seed 0] [--render-quality default]``.
``make demo`` runs it with ``--skip-build-all`` before a short training run and evaluations.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass

import wrappers  # first: sets MUJOCO_GL and the import order before dm_control loads
from harness.agents.baselines import run_baseline
from harness.cli import flags
from harness.cli.errors import run_cli
from harness.cli.flags import flag


@dataclass(frozen=True)
class Args:
    """The demo's flags: each field is one flag."""

    task: str = flag("--task", default="reach_site", help="task to play an episode of")
    seed: int = flag("--seed", default=0)
    render_quality: str = flag("--render-quality", default="default", choices=["default", "fast"])
    skip_build_all: bool = flag("--skip-build-all", default=False, help="only play the episode")


def build_parser() -> argparse.ArgumentParser:
    """The CLI, generated from :class:`Args`."""
    return flags.build_parser(Args, None, __doc__.splitlines()[0])


def parse_args(argv: list[str] | None = None) -> Args:
    """Parse the demo's flags."""
    return flags.parse_args(Args, build_parser(), argv)


def build_all() -> None:
    """Build and reset every registered task once, printing its spaces and build time."""
    for name, spec in wrappers.TASKS.items():
        start = time.perf_counter()
        env = wrappers.make_env(name, render_quality="fast")
        obs, _ = env.reset(seed=0)
        env.close()
        print(
            f"  {name:42s} {spec.modality.value:8s} obs {tuple(obs.shape)!s:14s} {time.perf_counter() - start:5.2f} s"
        )


def play_episode(task: str, seed: int, render_quality: str) -> float:
    """Run one episode with uniform random actions and return its undiscounted return."""
    start = time.perf_counter()
    stats = run_baseline("random", task, 1, seed, {"render_quality": render_quality})
    total, steps = stats.returns[0], stats.lengths[0]
    rate = steps / (time.perf_counter() - start)  # includes building the env
    # Action repeat 1 here: an agent step is one control step (0.04 s of simulated time).
    print(f"{task}: random policy, seed {seed}: return {total:.3f} over {steps} agent steps ({rate:.1f} agent steps/s)")
    return total


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the process exit code."""
    args = parse_args(argv)

    def body() -> None:
        print(f"MUJOCO_GL={wrappers.select_gl_backend().backend}")
        if not args.skip_build_all:
            print(f"Building all {len(wrappers.TASKS)} tasks:")
            build_all()
        play_episode(args.task, args.seed, args.render_quality)

    return run_cli(body)


if __name__ == "__main__":
    sys.exit(main())
