"""The flags of ``python -m harness.train``, declared once: rl-zoo's names, with their defaults.

:class:`TrainArgs` is the command line as a typed, frozen object, and its fields are the flags:
:func:`build_parser` is generated from them, :meth:`TrainArgs.to_argv` turns an object back into
the command line that parses to it. Code that trains without a command line (the sweep worker)
builds a ``TrainArgs`` directly. It sits below the resolved run, the tuner and the CLI module:
they all read the flags here, and it imports none of them.
"""

from __future__ import annotations

import argparse
import dataclasses
from dataclasses import dataclass
from typing import Any

from harness.algorithms import registry
from harness.cli import flags, threads
from harness.cli.flags import flag
from harness.config.entries import PROTOCOLS

#: The command's one-line description (its --help and the module docstring of harness.train).
DESCRIPTION = "Train an agent: ``python -m harness.train --algo sac --env reach_site``."
#: ``--sampler`` and ``--pruner`` values (harness.tuning.tuner builds them).
SAMPLERS = ("tpe", "random")
PRUNERS = ("median", "halving", "none")
#: The default W&B project of this benchmark's runs (rl-zoo's is "sb3").
DEFAULT_PROJECT = "rmbench"

_TUNING = "hyperparameter tuning (-optimize)"
_TRACKING = "tracking (Weights & Biases, rl-zoo's flags)"


def _algo_help() -> str:
    # Read when the parser is built: plug-ins register algorithms after this module is imported.
    return f"one of: {', '.join(registry.names())}"


@dataclass(frozen=True)
class TrainArgs:
    """The flags of ``harness.train``, typed: each field is one flag (rl-zoo's name and default).

    Tuning flags are :mod:`harness.tuning.tuner`'s, tracking flags :mod:`harness.run.tracking`'s; both
    check their values themselves, when the run is resolved.
    """

    algo: str = flag("--algo", help=_algo_help)
    env: str = flag("--env", help="task name (reach_site, reach_site_features, ...) or gym id")
    protocol: str = flag("--protocol", default="default", help=f"bundled hyperparameter set: {', '.join(PROTOCOLS)}")
    tensorboard_log: str = flag("-tb", "--tensorboard-log", default="", help="TensorBoard log dir")
    trained_agent: str = flag("-i", "--trained-agent", default="", help="continue training from this .zip")
    n_timesteps: int = flag(
        "-n", "--n-timesteps", default=-1, help="budget in agent steps (-1: the entry's n_timesteps)"
    )
    num_threads: int = threads.flag()
    log_interval: int = flag("--log-interval", default=-1, help="-1: algorithm default, -2: none")
    eval_freq: int = flag("--eval-freq", default=25000, help="evaluate every N steps (<= 0: never)")
    eval_episodes: int = flag("--eval-episodes", default=5, help="episodes per evaluation")
    n_eval_envs: int = flag("--n-eval-envs", default=1, help="number of evaluation envs")
    save_freq: int = flag("--save-freq", default=-1, help="checkpoint every N steps (<= 0: never)")
    save_replay_buffer: bool = flag("--save-replay-buffer", default=False, help="save the replay buffer at the end")
    log_folder: str = flag("-f", "--log-folder", default="logs", help="root of the run folders")
    seed: int = flag("--seed", default=-1, help="random seed (< 0: draw one and record it)")
    vec_env: str = flag("--vec-env", default="dummy", choices=["dummy", "subproc"], help="VecEnv type")
    device: str = flag("--device", default="auto", help="torch device: auto, cpu, cuda, cuda:1")
    verbose: int = flag("--verbose", default=1, help="0, 1 or 2")
    env_kwargs: list[str] | None = flag(
        "--env-kwargs", default=None, help="env options, key:value (merged over the YAML's)"
    )
    eval_env_kwargs: list[str] | None = flag(
        "--eval-env-kwargs", default=None, help="options for the evaluation env only, key:value"
    )
    hyperparams: list[str] | None = flag(
        "-params", "--hyperparams", default=None, help="override hyperparameters, key:value"
    )
    conf_file: str | None = flag("-conf", "--conf-file", default=None, help="custom hyperparameter YAML file")
    uuid: bool = flag("-uuid", "--uuid", default=False, help="append a uuid to the run folder name")
    progress: bool = flag("-P", "--progress", default=False, help="show a progress bar")
    # tuning (harness.tuning.tuner)
    optimize_hyperparameters: bool = flag(
        "-optimize", "--optimize-hyperparameters", default=False, group=_TUNING, help="tune with Optuna"
    )
    n_trials: int = flag("--n-trials", default=500, group=_TUNING, help="trials of this process")
    max_total_trials: int | None = flag(
        "--max-total-trials",
        default=None,
        group=_TUNING,
        help="trials of the study, all workers (replaces --n-trials)",
    )
    n_jobs: int = flag("--n-jobs", default=1, group=_TUNING, help="trials run in parallel threads of this process")
    sampler: str = flag("--sampler", default="tpe", group=_TUNING, help=f"one of: {', '.join(SAMPLERS)}")
    pruner: str = flag("--pruner", default="median", group=_TUNING, help=f"one of: {', '.join(PRUNERS)}")
    n_startup_trials: int = flag(
        "--n-startup-trials", default=10, group=_TUNING, help="trials before TPE and the median pruner act"
    )
    n_evaluations: int | None = flag(
        "--n-evaluations", default=None, group=_TUNING, help="evaluations per trial (default: 1 per 100k steps)"
    )
    n_seeds: int = flag("--n-seeds", default=1, group=_TUNING, help="seeds per trial; the objective is their mean")
    storage: str | None = flag(
        "--storage",
        default=None,
        group=_TUNING,
        help="Optuna RDB URL or .log journal (default: SQLite in the log folder)",
    )
    study_name: str | None = flag(
        "--study-name", default=None, group=_TUNING, help="study name (default: <algo>-<task>)"
    )
    trial_id: int | None = flag(
        "--trial-id", default=None, group=_TUNING, help="train with the hyperparameters of this trial"
    )
    export_best: str | None = flag(
        "--export-best", default=None, group=_TUNING, help="where to write the best trial's YAML entry ('-': stdout)"
    )
    # tracking (harness.run.tracking)
    track: bool = flag("--track", default=False, group=_TRACKING, help="track the run with Weights & Biases")
    wandb_project_name: str = flag("--wandb-project-name", default=DEFAULT_PROJECT, group=_TRACKING, help="W&B project")
    wandb_entity: str | None = flag(
        "--wandb-entity", default=None, group=_TRACKING, help="W&B team or user (default: your default entity)"
    )
    wandb_tags: list[str] = flag("-tags", "--wandb-tags", default=[], nargs="*", group=_TRACKING, help="W&B tags")
    wandb_group: str | None = flag(
        "--wandb-group", default=None, group=_TRACKING, help="W&B group (a sweep's name; default: none)"
    )

    @classmethod
    def from_namespace(cls, namespace: argparse.Namespace) -> TrainArgs:
        """The flags argparse parsed (``build_parser().parse_args(argv)``)."""
        return flags.from_namespace(cls, namespace)

    def as_namespace(self, **changes: Any) -> argparse.Namespace:
        """The flags as argparse's ``Namespace`` (what rl-zoo's ``ExperimentManager`` keeps)."""
        return argparse.Namespace(**{**dataclasses.asdict(self), **changes})

    def to_argv(self) -> list[str]:
        """The command-line arguments that parse back to these flags (those off their defaults)."""
        return flags.to_argv(self)


def build_parser() -> argparse.ArgumentParser:
    """The CLI, generated from :class:`TrainArgs`: flag for flag as ``rl_zoo3.train`` where they overlap."""
    return flags.build_parser(TrainArgs, "python -m harness.train", DESCRIPTION)
