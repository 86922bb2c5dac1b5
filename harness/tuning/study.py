"""The Optuna study of ``-optimize``, apart from training: samplers, pruners, trial states, results.

What a study's trials mean (over the budget, stopped and queued again, failed by an error), the
samplers and pruners rl-zoo's flags name, the table of trials and the export of the best one as
a YAML entry ``-conf`` loads. :mod:`harness.tuning.tuner` trains the trials.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import optuna
import yaml
from optuna.pruners import BasePruner, MedianPruner, NopPruner, SuccessiveHalvingPruner
from optuna.samplers import BaseSampler, RandomSampler, TPESampler
from optuna.trial import FrozenTrial, TrialState

from harness.run.args import PRUNERS, SAMPLERS
from harness.run.tuning_flags import SETUP_ATTR, check_choice

#: User attribute of a trial that was created after ``--max-total-trials`` was reached.
OVER_BUDGET = "over_max_total_trials"
#: User attribute of a trial stopped by SIGTERM or Ctrl-C (no result; queued again).
STOPPED = "stopped"
#: User attribute of a trial that failed by an exception (its type and message; not retried).
ERROR = "error"
#: User attribute of a queued retry: the number of the stopped trial it repeats.
RETRY_OF = "retry_of"


def create_sampler(name: str, seed: int, n_startup_trials: int) -> BaseSampler:
    """rl-zoo's samplers: ``random`` or multivariate ``tpe``.

    Kept here rather than reused: rl-zoo's are private methods of ``ExperimentManager`` that read
    the seed and counts from a fully built manager (and ``auto`` would need ``optunahub``).
    """
    check_choice("--sampler", name, SAMPLERS)
    if name == "random":
        return RandomSampler(seed=seed)
    return TPESampler(n_startup_trials=n_startup_trials, seed=seed, multivariate=True)


def create_pruner(name: str, n_startup_trials: int, n_evaluations: int) -> BasePruner:
    """rl-zoo's pruners: ``median`` (warm-up a third of the evaluations), ``halving``, ``none``.

    A copy of ``ExperimentManager._create_pruner``, a private method needing a built manager.
    """
    check_choice("--pruner", name, PRUNERS)
    if name == "halving":
        return SuccessiveHalvingPruner(min_resource=1, reduction_factor=4, min_early_stopping_rate=0)
    if name == "median":
        return MedianPruner(n_startup_trials=n_startup_trials, n_warmup_steps=n_evaluations // 3)
    return NopPruner()


def was_stopped(trial: FrozenTrial) -> bool:
    """A FAIL trial that was stopped, not broken: marked so, or (studies older than the mark) no error recorded."""
    if trial.state != TrialState.FAIL or trial.user_attrs.get(OVER_BUDGET):
        return False
    return bool(trial.user_attrs.get(STOPPED)) or ERROR not in trial.user_attrs


def counted(trials: list[FrozenTrial]) -> list[FrozenTrial]:
    """The trials that count towards ``--max-total-trials``: not over budget, not stopped."""
    return [t for t in trials if not t.user_attrs.get(OVER_BUDGET) and not was_stopped(t)]


def requeue_stopped(study: optuna.Study) -> list[int]:
    """Queue the parameters of every stopped trial that has no retry yet; return their numbers.

    A stopped trial (SIGTERM, Ctrl-C) says nothing about its parameters, so TPE would never come
    back to them; the retry is enqueued once (``retry_of`` on the new trial).
    """
    trials = study.get_trials(deepcopy=False)
    retried = {t.user_attrs.get(RETRY_OF) for t in trials}
    queued = []
    for t in trials:
        if was_stopped(t) and t.number not in retried and t.params:
            study.enqueue_trial(t.params, user_attrs={RETRY_OF: t.number})
            queued.append(t.number)
    return queued


def _format(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def trials_table(study: optuna.Study) -> str:
    """A Markdown table of the study's trials: state, objective, spread, searched values."""
    lines = ["| trial | state | mean | std | seeds | searched values | note |", "|---|---|---|---|---|---|---|"]
    for t in study.get_trials(deepcopy=False):
        value = "" if t.value is None else f"{t.value:.2f}"
        std = t.user_attrs.get("std")
        params = ", ".join(f"{k}={_format(v)}" for k, v in sorted(t.params.items()))
        if t.user_attrs.get(OVER_BUDGET):
            note = "not run: over --max-total-trials"
        elif was_stopped(t):
            note = "stopped (not counted; queued again)"
        elif ERROR in t.user_attrs:
            note = f"error: {t.user_attrs[ERROR]}"
        else:
            note = t.user_attrs.get("pruned_reason", "")
        if RETRY_OF in t.user_attrs:
            note = f"retry of trial {t.user_attrs[RETRY_OF]}" + (f"; {note}" if note else "")
        lines.append(
            f"| {t.number} | {t.state.name} | {value} | {'' if std is None else f'{std:.2f}'} | "
            f"{t.user_attrs.get('seeds', '')} | {params} | {note} |"
        )
    return "\n".join(lines)


def export_best(study: optuna.Study, trial: FrozenTrial, path: Path, task: str) -> None:
    """Write ``trial``'s hyperparameters as a YAML entry for ``task`` that ``-conf`` loads."""
    entry = trial.user_attrs["hyperparams"]
    setup = study.user_attrs.get(SETUP_ATTR, {})
    header = [
        f"# Best trial ({trial.number}) of Optuna study {study.study_name!r}, exported by harness.tuning.",
        f"# Objective: mean over seeds {trial.user_attrs.get('seeds')} of the final evaluation return "
        f"({setup.get('eval_episodes')} deterministic episodes each): {trial.value:.3f}, "
        f"std over seeds {trial.user_attrs.get('std', float('nan')):.3f}.",
        f"# Tuned at n_timesteps {entry.get('n_timesteps')} agent steps per seed (kept below; override with -n).",
        f"# Train: python -m harness.train --algo {setup.get('algo', '<algo>')} --env {task} -conf {path}",
    ]
    body = yaml.safe_dump({task: entry}, sort_keys=False, default_flow_style=None)
    text = "\n".join(header) + "\n" + body
    if str(path) == "-":
        sys.stdout.write(text)  # "-": standard output, as Unix tools do
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
