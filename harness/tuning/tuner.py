"""Hyperparameter tuning with Optuna: ``python -m harness.train --algo sac --env TASK -optimize``.

rl-zoo's flags and flow (``ExperimentManager.hyperparameters_optimization``), with these changes:

- each trial trains ``--n-seeds`` seeds in lockstep; after every one of ``--n-evaluations``
  evaluations the *seed mean* is reported to the pruner, and the objective is the seed mean of
  the final evaluation (rl-zoo: one unseeded run). Mean, std and per-seed returns are trial
  user attributes; trial ``k`` trains on seeds ``k * n_seeds ... k * n_seeds + n_seeds - 1``
  whichever worker runs it (``--seed`` seeds the sampler only);
- a trial whose losses, weights or returns turn non-finite is pruned with the reason recorded
  (rl-zoo turns every ``ValueError``/``AssertionError`` into a prune, bugs included);
- storage: an SQLite file ``<log folder>/<algo>/<study>.db`` by default (rl-zoo: in memory,
  lost on a crash), any Optuna RDB URL or a ``.log`` journal file otherwise; bad or unreachable
  URLs are one-line errors. ``--max-total-trials`` is exact across workers: trials are numbered
  in creation order by the storage, and a trial numbered past the budget is not run;
- the best trial is exported as a YAML entry in this project's format (``--export-best``,
  default ``<log folder>/<algo>/<study>_best.yml``) that ``-conf`` loads and trains; every trial
  stores its full validated entry, which ``--trial-id N`` replays;
- a study remembers its setup (algorithm, task, budget, seeds, evaluations, pinned keys) and
  refuses workers with another one, so one study never mixes budgets;
- SIGTERM (``kill``, Slurm's time limit) stops a worker like Ctrl-C: the running trial is
  marked FAIL and the summary printed (rl-zoo's worker dies and leaves the trial RUNNING for
  good; a background job started by a non-interactive shell ignores Ctrl-C's SIGINT);
- a trial stopped that way, or left RUNNING by a worker that was killed outright (found stale
  by the storage's heartbeats after 3 minutes), has no result, so it does not count towards
  ``--max-total-trials`` and the next worker to open the study queues its parameters again,
  once (the retry is a new trial with its own seeds; ``retry_of`` names the stopped one). A
  trial that failed by an error records it (``error``) and is not retried.

Watch a study live with optuna-dashboard (not a dependency): ``optuna-dashboard sqlite:///PATH``.
"""

from __future__ import annotations

import math
import os
import socket
import sys
import time
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import optuna
from optuna.storages import BaseStorage
from optuna.trial import FrozenTrial, TrialState
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import VecEnv, sync_envs_normalization

from harness.algorithms.samplers import Space, sample
from harness.cli import threads
from harness.cli.errors import ConfigError
from harness.cli.signals import StopOnSignal, TerminatedError, raise_if_terminated, sigterm_as_interrupt
from harness.config.entries import ResolvedHyperparams, resolve_hyperparams
from harness.records import run_record
from harness.records.optuna_storage import close_storage, open_storage, redacted_url
from harness.run import tracking
from harness.run.tuning_flags import SETUP_ATTR, storage_url, study_name
from harness.tuning.study import (
    ERROR,
    OVER_BUDGET,
    STOPPED,
    counted,
    create_pruner,
    create_sampler,
    export_best,
    requeue_stopped,
    trials_table,
)

if TYPE_CHECKING:
    from harness.run.resolved import ResolvedRun

# --------------------------------------------------------------------------- non-finite training


class NonFiniteTrainingError(RuntimeError):
    """A loss, a weight or an evaluation return of a trial became NaN or infinite."""


def non_finite(model: BaseAlgorithm) -> str | None:
    """Name the first non-finite training statistic or policy weight of ``model``, or None."""
    import torch

    # The logger exists once learn() has started; before that there are no statistics.
    logger = getattr(model, "_logger", None)
    for key, value in (logger.name_to_value if logger is not None else {}).items():
        if key.startswith("train/") and isinstance(value, int | float) and not math.isfinite(value):
            return f"{key} = {value}"
    for name, param in model.policy.named_parameters():
        if not bool(torch.isfinite(param).all()):
            return f"weight {name} is not finite"
    return None


class NonFiniteGuard(BaseCallback):
    """Stops training as soon as the last update left a NaN/inf loss or weight."""

    def _on_rollout_start(self) -> None:
        # Called after each update phase, before the next rollout acts with the new weights.
        problem = non_finite(self.model)
        if problem is not None:
            raise NonFiniteTrainingError(f"{problem} at step {self.model.num_timesteps}")

    def _on_step(self) -> bool:
        return True


# --------------------------------------------------------------------------- trials


@dataclass
class _Run:
    """One seed of a trial: its model and evaluation env."""

    seed: int
    model: BaseAlgorithm
    eval_env: VecEnv
    guard: NonFiniteGuard

    def close(self) -> None:
        if self.model.env is not None:
            self.model.env.close()
        self.eval_env.close()


def _schedules_over_budget(model: BaseAlgorithm, total: int) -> None:
    # Trials learn in one learn() call per evaluation, and SB3 measures schedule progress
    # against the end of the current call; measure it against the whole budget instead.
    update = model._update_current_progress_remaining

    def against_budget(num_timesteps: int, _chunk_end: int) -> None:
        update(num_timesteps, total)

    model._update_current_progress_remaining = against_budget  # type: ignore[method-assign,assignment]


def _jsonable(value: Any) -> Any:
    # Trial user attributes go through JSON: tuples become lists, numpy scalars Python numbers.
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


class _OverBudgetError(Exception):
    """This trial was created after the study reached ``--max-total-trials``; it is not run."""


class Tuner:
    """Runs the Optuna study for one algorithm and task.

    :param run: the resolved run of the base entry (:func:`harness.run.resolved.resolve`); each
        trial trains :meth:`~harness.run.resolved.ResolvedRun.for_trial` of it.
    """

    #: The W&B run of the trial in progress (``--track``); one at a time (``--n-jobs 1``).
    _tracked: Any = None

    def __init__(self, run: ResolvedRun) -> None:
        args = run.args
        self.base_run = run
        #: Seeds the sampler (``--seed``, drawn when negative); trials have their own seeds.
        self.sampler_seed = run.seed
        self.args = args
        self.base: ResolvedHyperparams = run.resolved
        self.task = self.base.task
        self.pinned = run.params
        self.cli_env_kwargs = run.env_overrides
        self.budget = run.n_timesteps
        self.n_evaluations = args.n_evaluations or max(1, self.budget // 100_000)
        if self.n_evaluations > self.budget:
            raise ConfigError(f"--n-evaluations {self.n_evaluations} exceeds the budget of {self.budget} steps")
        self.checkpoints = [round(self.budget * k / self.n_evaluations) for k in range(1, self.n_evaluations + 1)]
        self.study_name = study_name(args, self.task.name)
        self.storage_url = storage_url(args, self.task.name)
        #: The storage :meth:`open_study` opened, closed by :meth:`close`.
        self.storage: BaseStorage | None = None
        self.export_path = Path(args.export_best or Path(args.log_folder) / args.algo / f"{self.study_name}_best.yml")
        self.trial_verbose = args.verbose if args.verbose >= 2 else 0

    # ------------------------------------------------------------------ setup

    def setup(self) -> dict[str, Any]:
        """What must match for a worker to join an existing study."""
        return {
            "algo": self.args.algo,
            "task": self.task.name,
            "protocol": self.base.protocol,
            # As run records name it: an absolute path would tie the study to one checkout.
            "hyperparams_file": run_record.project_path(self.base.source),
            "n_timesteps": self.budget,
            "n_seeds": self.args.n_seeds,
            "n_evaluations": self.n_evaluations,
            "eval_episodes": self.args.eval_episodes,
            "pinned": _jsonable(self.pinned),
            "env_kwargs": _jsonable(self.cli_env_kwargs),
        }

    def close(self) -> None:
        """Close the database connections of the storage this tuner opened."""
        if self.storage is not None:
            close_storage(self.storage)
            self.storage = None

    def open_study(self) -> optuna.Study:
        """Create the study, or join it after checking it was set up the same way.

        With ``--n-trials 0`` (summarise a study, train nothing) the storage and the study must
        exist already: a mistyped path would otherwise create an empty study and report nothing.
        """
        summarise_only = self.args.n_trials == 0 and self.args.max_total_trials is None
        self.close()  # a second call replaces the first's connection, and does not leak it
        storage = open_storage(self.storage_url, create=False) if summarise_only else open_storage(self.storage_url)
        self.storage = storage
        if summarise_only and self.study_name not in {s.study_name for s in storage.get_all_studies()}:
            raise ConfigError(
                f"--n-trials 0: no study {self.study_name!r} in {redacted_url(self.storage_url)} to summarise"
            )
        study = optuna.create_study(
            storage=storage,
            study_name=self.study_name,
            sampler=create_sampler(self.args.sampler, self.sampler_seed, self.args.n_startup_trials),
            pruner=create_pruner(self.args.pruner, self.args.n_startup_trials, self.n_evaluations),
            direction="maximize",
            load_if_exists=True,
        )
        existing = len(study.get_trials(deepcopy=False))
        if existing:
            # A worker that joins (or restarts) a study with the same --seed would replay the
            # sampler's first proposals, the ones the study already tried: seed it by the
            # study's size too, so a restart proposes new points (and the same ones every time).
            study.sampler = create_sampler(
                self.args.sampler, self.sampler_seed + 7919 * existing, self.args.n_startup_trials
            )
        mine = self.setup()
        theirs = study.user_attrs.get(SETUP_ATTR)
        self._check_setup(study, mine, theirs)
        # A worker killed outright (SIGKILL, a session's end) leaves its trial RUNNING: heartbeats
        # mark it FAIL once stale, here, so that it is queued again below and not only next time.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            optuna.storages.fail_stale_trials(study)
        queued = requeue_stopped(study)
        if queued and self.args.verbose > 0:
            print(f"Queued again with the same parameters: stopped trial(s) {queued}", flush=True)
        return study

    def _check_setup(self, study: optuna.Study, mine: dict[str, Any], theirs: dict[str, Any] | None) -> None:
        if theirs is None:
            study.set_user_attr(SETUP_ATTR, mine)
            # The interpreter as "python" (as command.txt of a run): a study file names no local path.
            argv = list(getattr(sys, "orig_argv", ["python", *sys.argv]))
            study.set_user_attr("command", " ".join(["python", *argv[1:]]))
        elif theirs != mine:
            diff = ", ".join(
                f"{k}: study {theirs.get(k)!r}, here {mine[k]!r}" for k in mine if theirs.get(k) != mine[k]
            )
            raise ConfigError(f"study {self.study_name!r} was set up differently ({diff}); pass another --study-name")

    # ------------------------------------------------------------------ one trial

    def _build(self, resolved: ResolvedHyperparams, seed: int, trial_number: int) -> _Run:
        from harness.run.experiment import Experiment, sb3_logger

        # The factory of every run (Experiment.build_model), in its trial form: no files.
        experiment = Experiment(self.base_run.for_trial(resolved, seed), trial=True, verbose=self.trial_verbose)
        model, _ = experiment.build_model()
        try:
            eval_env = experiment.create_envs(self.args.n_eval_envs, eval_env=True)
        except BaseException:
            if model.env is not None:
                model.env.close()
            raise
        if self.args.tensorboard_log:
            # -tb: each seed of each trial is one TensorBoard run, its evaluations included.
            from stable_baselines3.common.logger import configure

            folder = Path(self.args.tensorboard_log) / self.study_name / f"trial_{trial_number}_seed_{seed}"
            model.set_logger(configure(str(folder), ["tensorboard", *(["stdout"] if self.trial_verbose else [])]))
        else:
            model.set_logger(sb3_logger(None, self.trial_verbose))
        _schedules_over_budget(model, self.budget)
        return _Run(seed, model, eval_env, NonFiniteGuard())

    def _advance(self, run: _Run, target: int, first: bool) -> float:
        """Train ``run`` up to ``target`` steps, then evaluate it; return the mean return."""
        try:
            if first or run.model.num_timesteps < target:
                run.model.learn(
                    target - (0 if first else run.model.num_timesteps),
                    callback=[run.guard, StopOnSignal()],
                    reset_num_timesteps=first,
                )
            problem = non_finite(run.model)
            if problem is not None:
                raise NonFiniteTrainingError(f"{problem} at step {run.model.num_timesteps}")
            # With normalize, the evaluation env plays with the training env's current statistics
            # (frozen, raw rewards), as EvalCallback does for a training run.
            train_env = run.model.get_env()
            if train_env is not None:
                sync_envs_normalization(train_env, run.eval_env)
            result = evaluate_policy(
                run.model, run.eval_env, n_eval_episodes=self.args.eval_episodes, deterministic=True, warn=False
            )
            mean = float(cast(float, result[0]))
            run.model.logger.record("eval/mean_reward", mean)
            run.model.logger.dump(step=target)
        except NonFiniteTrainingError as exc:
            raise NonFiniteTrainingError(f"seed {run.seed}: {exc}") from None
        except Exception as exc:
            # An error is a prune only when the model demonstrably went non-finite (NaN actions
            # make torch's distributions and the physics raise); anything else is a bug.
            problem = non_finite(run.model)
            if problem is None:
                raise
            raise NonFiniteTrainingError(
                f"seed {run.seed}: {problem} at step {run.model.num_timesteps} ({type(exc).__name__})"
            ) from None
        if not math.isfinite(mean):
            raise NonFiniteTrainingError(f"seed {run.seed}: evaluation return {mean} at step {target}")
        return mean

    def objective(self, trial: optuna.Trial) -> float:
        """Sample, train ``--n-seeds`` seeds with pruning, return the seed mean of the final evaluation.

        Records why a trial ends without a value: ``stopped`` (SIGTERM, Ctrl-C: queued again by
        the next worker) or ``error`` (an exception: not retried).
        """
        outcome = "error"
        try:
            value = self._trial(trial)
            outcome = "complete"
            return value
        except optuna.TrialPruned:
            outcome = "pruned"
            raise
        except _OverBudgetError:  # nothing was sampled or tracked
            raise
        except KeyboardInterrupt as exc:
            outcome = "stopped"
            trial.set_user_attr(STOPPED, str(exc) or "interrupted")
            raise
        except Exception as exc:
            trial.set_user_attr(ERROR, f"{type(exc).__name__}: {exc}")
            raise
        finally:
            if self._tracked is not None:
                self._tracked.summary["trial_state"] = outcome
                tracking.finish(self._tracked, 0 if outcome in ("complete", "pruned") else 1)
                self._tracked = None

    def _trial(self, trial: optuna.Trial) -> float:
        raise_if_terminated()  # a SIGTERM swallowed between two trials stops this one before it starts
        if self._over_budget(trial):
            trial.set_user_attr(OVER_BUDGET, True)
            trial.study.stop()
            raise _OverBudgetError(f"--max-total-trials {self.args.max_total_trials} reached; trial not run")
        started = time.time()
        space = Space(trial, self.base.hyperparams, self.pinned, self.budget, self.task.modality)
        sampled = sample(self.args.algo, space)
        resolved = resolve_hyperparams(
            self.args.algo,
            self.task,
            self.args.protocol,
            self.args.conf_file,
            {**sampled, **self.pinned, "n_timesteps": self.budget},
            self.cli_env_kwargs,
        )
        seeds = [trial.number * self.args.n_seeds + i for i in range(self.args.n_seeds)]
        trial.set_user_attr("hyperparams", _jsonable(resolved.hyperparams))
        trial.set_user_attr("seeds", seeds)
        trial.set_user_attr("worker", f"{socket.gethostname()}:{os.getpid()}")
        if self.args.track:
            self._tracked = self._track(trial, sampled, resolved, seeds)
        runs: list[_Run] = []
        evaluations: list[dict[str, Any]] = []
        try:
            for seed in seeds:
                runs.append(self._build(resolved, seed, trial.number))
            for index, target in enumerate(self.checkpoints, start=1):
                returns = [self._advance(run, target, first=index == 1) for run in runs]
                mean, std = float(np.mean(returns)), float(np.std(returns))
                evaluations.append({"step": target, "mean": mean, "std": std, "returns": returns})
                if self._tracked is not None:
                    self._tracked.log({"eval/mean_reward": mean, "eval/std_over_seeds": std}, step=target)
                trial.set_user_attr("evaluations", evaluations)
                trial.report(mean, index)
                if index < len(self.checkpoints) and trial.should_prune():
                    reason = f"pruned by the {self.args.pruner} pruner at evaluation {index} (step {target})"
                    trial.set_user_attr("pruned_reason", reason)
                    self._print(trial, f"{reason}: mean {mean:.2f}", started)
                    raise optuna.TrialPruned(reason)
        except NonFiniteTrainingError as exc:
            reason = f"non-finite training: {exc}"
            trial.set_user_attr("pruned_reason", reason)
            self._print(trial, f"pruned, {reason}", started)
            raise optuna.TrialPruned(reason) from None
        finally:
            for run in runs:
                run.close()
        trial.set_user_attr("mean", mean)
        trial.set_user_attr("std", std)
        trial.set_user_attr("returns", returns)
        trial.set_user_attr("wall_time_s", round(time.time() - started, 1))
        self._print(trial, f"mean {mean:.2f} +/- {std:.2f} over seeds {seeds}", started)
        return mean

    def _track(
        self, trial: optuna.Trial, sampled: dict[str, Any], resolved: ResolvedHyperparams, seeds: list[int]
    ) -> Any:
        # One W&B run per trial, grouped by study: the searched values and the full entry as config.
        return tracking.start(
            self.args,
            Path(self.args.log_folder) / self.args.algo,
            f"{self.study_name}-trial-{trial.number}",
            {
                "trial": trial.number,
                "seeds": seeds,
                "params": _jsonable(trial.params),
                "sampled": _jsonable(sampled),
                "hyperparams": _jsonable(resolved.hyperparams),
            },
            group=self.study_name,
        )

    def _print(self, trial: optuna.Trial, text: str, started: float) -> None:
        if self.args.verbose > 0:
            print(f"trial {trial.number}: {text} ({time.time() - started:.0f} s)", flush=True)

    def _over_budget(self, trial: optuna.Trial) -> bool:
        if self.args.max_total_trials is None:
            return False
        earlier = [t for t in counted(trial.study.get_trials(deepcopy=False)) if t.number < trial.number]
        return len(earlier) >= int(self.args.max_total_trials)

    def _stop_at_budget(self, study: optuna.Study, _trial: FrozenTrial) -> None:
        if self.args.max_total_trials is not None and len(counted(study.get_trials(deepcopy=False))) >= (
            self.args.max_total_trials
        ):
            study.stop()

    # ------------------------------------------------------------------ the study

    def run(self) -> optuna.Study:
        """Run this worker's share of the study, then print a summary and export the best trial."""
        study = self.open_study()
        if self.args.verbose > 0:
            print(
                f"Study {self.study_name!r} in {redacted_url(self.storage_url)}: {self.args.algo} on {self.task.name}, "
                f"{self.budget} steps x {self.args.n_seeds} seed(s) per trial, evaluations at {self.checkpoints}, "
                f"sampler {self.args.sampler}, pruner {self.args.pruner}",
                flush=True,
            )
        n_trials: int | None = self.args.n_trials
        if self.args.max_total_trials is not None:
            n_trials = None  # rl-zoo: the study's budget replaces the per-process one
            done = len(counted(study.get_trials(deepcopy=False)))
            if done >= self.args.max_total_trials:
                print(f"The study has {done} trials already (--max-total-trials {self.args.max_total_trials})")
                n_trials = 0
        if n_trials != 0:
            try:
                with sigterm_as_interrupt():
                    study.optimize(
                        self.objective,
                        n_trials=n_trials,
                        n_jobs=self.args.n_jobs,
                        catch=(_OverBudgetError,),
                        callbacks=[self._stop_at_budget],
                        gc_after_trial=True,
                    )
            except KeyboardInterrupt as exc:
                why = f"Stopped by {exc}" if isinstance(exc, TerminatedError) else "Interrupted"
                print(f"{why}: finished trials are in the study, one stopped mid-way is marked FAIL", file=sys.stderr)
        self.report(study)
        return study

    def report(self, study: optuna.Study) -> None:
        """Print the trials, export the best one and say how to inspect the study."""
        # With --export-best -, the YAML alone goes to stdout and everything else to stderr.
        out = sys.stderr if str(self.export_path) == "-" else sys.stdout
        print(trials_table(study), file=out)
        completed = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
        if completed:
            best = study.best_trial
            export_best(study, best, self.export_path, self.task.name)
            print(f"Best trial {best.number}: {best.value:.2f}; exported to {self.export_path}", file=out)
            print(
                f"Train with it: python -m harness.train --algo {self.args.algo} --env {self.task.name} "
                f"-conf {self.export_path}",
                file=out,
            )
        else:
            print("No trial completed: nothing exported", file=out)
        if not self.storage_url.endswith(".log"):
            shown = self.storage_url if self.args.storage is None else "<storage URL>"
            print(f"Inspect: optuna-dashboard {shown}", file=out)


def optimize(run: ResolvedRun) -> str:
    """The ``-optimize`` path of ``harness.train``: run the study of ``run``, return the export path."""
    threads.apply(run.args.num_threads, run.task)
    tuner = Tuner(run)
    try:
        tuner.run()
    finally:
        tuner.close()
    return str(tuner.export_path)
