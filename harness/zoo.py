"""Run one of rl-baselines3-zoo's own tools on this project's run folders.

``python -m harness.zoo enjoy --algo vpg --env reach_site_features -f logs`` is
``python -m rl_zoo3.enjoy ...`` after two registrations rl-zoo cannot make itself: the tasks as
gymnasium ids (its ``--gym-packages wrappers`` does this for ``enjoy`` only; ``record_video``
has no such flag) and every algorithm of this project's registry in rl-zoo's ``ALGOS`` (VPG,
DrQ-v2, TQC's and CrossQ's names as ours, installed plug-ins). The tools then find run folders
by their short task names (``logs/vpg/reach_site_features_1``) and rebuild the env from the
run's ``args.yml`` (``env_kwargs``: the settings the run's envs were built with).

Tools: ``enjoy``, ``record_video``, ``record_training``, ``push_to_hub`` (rl-zoo's own upload;
this project's ``harness.push_to_hub`` writes the same layout and checks more).
"""

from __future__ import annotations

import runpy
import sys

import wrappers  # noqa: F401  (registers the tasks with gymnasium; MUJOCO_GL before dm_control)
from harness.algorithms.classes import register_with_rl_zoo
from harness.cli.errors import ConfigError, choice_error, run_cli

TOOLS = ("enjoy", "record_video", "record_training", "push_to_hub")


def main(argv: list[str] | None = None) -> int:
    """Entry point: ``python -m harness.zoo TOOL [rl-zoo's flags]``; exit code 2 on a bad tool name."""
    args = list(sys.argv[1:] if argv is None else argv)

    def check() -> None:
        if not args or args[0] in ("-h", "--help"):
            raise ConfigError(f"usage: python -m harness.zoo {{{','.join(TOOLS)}}} [rl-zoo's flags]")
        if args[0] not in TOOLS:
            raise choice_error("the rl-zoo tool", args[0], TOOLS)

    code = run_cli(check)
    if code:
        return code
    register_with_rl_zoo()
    tool, rest = args[0], args[1:]
    sys.argv = [f"rl_zoo3.{tool}", *rest]
    try:
        runpy.run_module(f"rl_zoo3.{tool}", run_name="__main__", alter_sys=True)
    except SystemExit as exc:  # argparse's --help and errors, and the tools' own exits
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
