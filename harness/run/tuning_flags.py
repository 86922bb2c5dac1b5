"""The tuning flags of ``harness.train`` and what reads them before a run is resolved.

``-optimize`` and its options (rl-zoo's, plus ``--n-seeds`` and ``--export-best``), their
cheap checks, the study's name and storage, and ``--trial-id``'s replay of a trial's entry:
what :func:`harness.run.resolved.resolve` needs. The study itself (trials, pruning, export) is
:mod:`harness.tuning.tuner`, which builds on resolved runs; this module sits below them both, so
resolving a run never imports the tuner.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from harness.cli.errors import ConfigError, check_int, choice_error
from harness.records.optuna_storage import close_storage, open_storage, redacted_url
from harness.run.args import PRUNERS, SAMPLERS

if TYPE_CHECKING:
    from harness.run.args import TrainArgs

#: The study's setup, compared when another worker joins.
SETUP_ATTR = "setup"


def check_choice(flag: str, value: str, choices: tuple[str, ...]) -> None:
    """Raise ConfigError unless ``value`` is one of ``choices`` (naming ``flag``)."""
    if value not in choices:
        raise choice_error(flag, value, choices)


def check_arguments(args: TrainArgs) -> None:
    """Validate the tuning flags (cheap checks only; nothing is opened or written).

    :raises ConfigError: naming the first bad flag.
    """
    check_choice("--sampler", args.sampler, SAMPLERS)
    check_choice("--pruner", args.pruner, PRUNERS)
    for flag, value, minimum in (
        ("--n-trials", args.n_trials, 0),
        ("--max-total-trials", args.max_total_trials, 1),
        ("--n-jobs", args.n_jobs, 1),
        ("--n-startup-trials", args.n_startup_trials, 0),
        ("--n-evaluations", args.n_evaluations, 1),
        ("--n-seeds", args.n_seeds, 1),
        ("--trial-id", args.trial_id, 0),
    ):
        if value is not None:
            check_int(flag, value, minimum)
    if args.optimize_hyperparameters and args.trial_id is not None:
        raise ConfigError("--trial-id trains with a trial's hyperparameters; it cannot be combined with -optimize")
    if args.optimize_hyperparameters and args.trained_agent:
        raise ConfigError("-i/--trained-agent cannot be combined with -optimize: every trial trains from scratch")
    if args.optimize_hyperparameters and args.track and args.n_jobs > 1:
        raise ConfigError("--track tracks one trial at a time per worker: use --n-jobs 1 (start more workers instead)")
    if args.export_best not in (None, "-") and Path(args.export_best).suffix not in (".yml", ".yaml"):
        raise ConfigError(f"--export-best takes a .yml/.yaml path, got {args.export_best!r}")


def study_name(args: TrainArgs, task: str) -> str:
    """``--study-name``, or ``<algo>-<task>``."""
    return str(args.study_name or f"{args.algo}-{task}")


def storage_url(args: TrainArgs, task: str) -> str:
    """``--storage``, or the SQLite file ``<log folder>/<algo>/<study>.db``."""
    if args.storage:
        return str(args.storage)
    return f"sqlite:///{Path(args.log_folder) / args.algo / study_name(args, task)}.db"


def trial_hyperparams(args: TrainArgs, task: str) -> dict[str, Any]:
    """The full hyperparameter entry trial ``--trial-id`` trained with (for replaying it).

    :raises ConfigError: for a missing storage, study or trial, or a trial of another algorithm.
    """
    url = storage_url(args, task)
    name = study_name(args, task)
    import optuna

    storage = open_storage(url, create=False)
    try:
        try:
            study = optuna.load_study(study_name=name, storage=storage)
        except KeyError:
            known = optuna.get_all_study_names(storage)
            raise choice_error(f"--study-name in {redacted_url(url)}", name, known) from None
        trials = study.get_trials(deepcopy=False)
    finally:
        close_storage(storage)
    if args.trial_id is None:
        raise ConfigError("internal: trial_hyperparams without --trial-id")
    if args.trial_id >= len(trials):
        raise ConfigError(f"study {name!r} has trials 0..{len(trials) - 1}, got --trial-id {args.trial_id}")
    trial = trials[args.trial_id]
    setup = study.user_attrs.get(SETUP_ATTR, {})
    if setup.get("algo") not in (None, args.algo):
        raise ConfigError(f"study {name!r} tunes {setup['algo']}, not {args.algo}")
    if "hyperparams" not in trial.user_attrs:
        raise ConfigError(f"trial {args.trial_id} of study {name!r} has no hyperparameters (state {trial.state.name})")
    hyperparams: dict[str, Any] = dict(trial.user_attrs["hyperparams"])
    print(f"Hyperparameters of trial {args.trial_id} ({trial.state.name}) of study {name!r}")
    return hyperparams
