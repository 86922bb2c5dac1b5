"""The command line of ``python -m harness.train``: rl-zoo's flag names, with their defaults.

:func:`build_parser` is the parser; :class:`harness.resolved.TrainArgs` types the same flags
(``tests/test_resolved.py`` checks that the two agree), and ``TrainArgs.to_argv`` turns a
resolved run back into this command line. It sits below both the resolved run and the CLI
module, so neither imports the other to read the flags.
"""

from __future__ import annotations

import argparse

from harness import registry, threads, tracking, tuning_flags
from harness.cli_args import HelpFormatter
from harness.config import PROTOCOLS

#: The command's one-line description (its --help and the module docstring of harness.train).
DESCRIPTION = "Train an agent: ``python -m harness.train --algo sac --env reach_site``."


def build_parser() -> argparse.ArgumentParser:
    """The CLI, flag for flag as ``rl_zoo3.train`` where they overlap."""
    p = argparse.ArgumentParser(
        prog="python -m harness.train",
        description=DESCRIPTION,
        formatter_class=HelpFormatter,
    )
    p.add_argument("--algo", required=True, help=f"one of: {', '.join(registry.names())}")
    p.add_argument("--env", required=True, help="task name (reach_site, reach_site_features, ...) or gym id")
    p.add_argument("--protocol", default="default", help=f"bundled hyperparameter set: {', '.join(PROTOCOLS)}")
    p.add_argument("-tb", "--tensorboard-log", default="", help="TensorBoard log dir")
    p.add_argument("-i", "--trained-agent", default="", help="continue training from this .zip")
    p.add_argument(
        "-n", "--n-timesteps", type=int, default=-1, help="budget in agent steps (-1: the entry's n_timesteps)"
    )
    threads.add_argument(p)
    p.add_argument("--log-interval", type=int, default=-1, help="-1: algorithm default, -2: none")
    p.add_argument("--eval-freq", type=int, default=25000, help="evaluate every N steps (<= 0: never)")
    p.add_argument("--eval-episodes", type=int, default=5, help="episodes per evaluation")
    p.add_argument("--n-eval-envs", type=int, default=1, help="number of evaluation envs")
    p.add_argument("--save-freq", type=int, default=-1, help="checkpoint every N steps (<= 0: never)")
    p.add_argument("--save-replay-buffer", action="store_true", help="save the replay buffer at the end")
    p.add_argument("-f", "--log-folder", default="logs", help="root of the run folders")
    p.add_argument("--seed", type=int, default=-1, help="random seed (< 0: draw one and record it)")
    p.add_argument("--vec-env", default="dummy", choices=["dummy", "subproc"], help="VecEnv type")
    p.add_argument("--device", default="auto", help="torch device: auto, cpu, cuda, cuda:1")
    p.add_argument("--verbose", type=int, default=1, help="0, 1 or 2")
    p.add_argument("--env-kwargs", nargs="+", help="env options, key:value (merged over the YAML's)")
    p.add_argument("--eval-env-kwargs", nargs="+", help="options for the evaluation env only, key:value")
    p.add_argument("-params", "--hyperparams", nargs="+", help="override hyperparameters, key:value")
    p.add_argument("-conf", "--conf-file", default=None, help="custom hyperparameter YAML file")
    p.add_argument("-uuid", "--uuid", action="store_true", help="append a uuid to the run folder name")
    p.add_argument("-P", "--progress", action="store_true", help="show a progress bar")
    tuning_flags.add_arguments(p)
    tracking.add_arguments(p)
    return p
