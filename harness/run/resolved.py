"""One training run, resolved once: ``harness.train``'s flags as a typed, frozen object.

:func:`resolve` checks every flag, resolves the task, the registry entry, the hyperparameter
entry and both envs' settings, and draws the seed when none is given, in that order and only
there. What it returns, a :class:`ResolvedRun`, is what everything downstream takes:
``harness.train``, each tuning trial (:meth:`ResolvedRun.for_trial`), the sweep worker
(:func:`from_hyperparams`, from the runs its sweep file resolved) and the benchmarks. Their envs
and models all come from one factory, :meth:`harness.run.experiment.Experiment.build_model`, which
builds from the resolved values and never looks a name up or checks a setting again.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import uuid
import warnings
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import wrappers
from harness.agents import loading
from harness.algorithms import registry
from harness.algorithms.registry import AlgoSpec
from harness.cli import threads
from harness.cli.devices import check_device
from harness.cli.errors import ConfigError, check_int, check_output_folder, choice_error
from harness.config.entries import (
    PROTOCOLS,
    ResolvedHyperparams,
    constructor_defaults,
    resolve_hyperparams,
    resolve_recorded,
)
from harness.config.values import parse_key_values
from harness.records import run_record
from harness.run import tracking, tuning_flags
from harness.run.args import TrainArgs as TrainArgs  # re-exported: the flags live in train_args
from wrappers.factory import EnvSettings, check_env_kwargs
from wrappers.registry import TaskSpec

if TYPE_CHECKING:
    from stable_baselines3.common.base_class import BaseAlgorithm


class ShortBudgetWarning(UserWarning):
    """A run's budget ends before its algorithm learns anything worth the name.

    Off-policy: ``n_timesteps <= learning_starts``, so the run ends in its seed phase of random
    actions and no update runs (the model is its random initialisation). On-policy: a budget
    shorter than one rollout (``n_steps * n_envs``); SB3 collects whole rollouts, so such a run
    trains one rollout's steps, more than asked, and learns from that rollout only. Either way
    its evaluations are an (all but) untrained policy's, while run folders and reports name the
    algorithm.
    """


@dataclass(frozen=True)
class ResolvedRun:
    """Everything one run of ``harness.train`` means, checked and resolved.

    :param args: the flags as given (``seed`` may be -1: :attr:`seed` is the one used).
    :param algo: the algorithm's registry entry.
    :param algo_cls: its class.
    :param resolved: the validated hyperparameter entry, with where it came from and the
        training envs' settings.
    :param eval_env_kwargs: ``--eval-env-kwargs`` (merged over the entry's for evaluation envs).
    :param eval_env: the evaluation envs' settings.
    :param seed: the training seed (drawn when ``--seed`` is negative).
    :param n_timesteps: the budget in agent steps (``-n``, or the entry's ``n_timesteps``).
    :param uuid_str: the run folder's suffix (``-uuid``), or empty.
    :param params: ``-params`` as given, parsed (already merged into ``resolved``; a tuning
        study pins them in every trial).
    :param env_overrides: ``--env-kwargs`` as given, parsed (likewise).
    """

    args: TrainArgs
    algo: AlgoSpec
    algo_cls: type[BaseAlgorithm]
    resolved: ResolvedHyperparams
    eval_env_kwargs: dict[str, Any]
    eval_env: EnvSettings
    seed: int
    n_timesteps: int
    uuid_str: str = ""
    params: dict[str, Any] = field(default_factory=dict)
    env_overrides: dict[str, Any] = field(default_factory=dict)

    @property
    def task(self) -> TaskSpec:
        """The task."""
        return self.resolved.task

    @property
    def env(self) -> EnvSettings:
        """The training envs' settings."""
        return self.resolved.env

    @property
    def hyperparams(self) -> dict[str, Any]:
        """The validated entry (plain YAML values)."""
        return self.resolved.hyperparams

    def for_trial(self, resolved: ResolvedHyperparams, seed: int) -> ResolvedRun:
        """This run with a tuning trial's entry and seed (its evaluation settings follow the entry).

        :raises ConfigError: when ``--eval-env-kwargs`` do not fit the trial's env settings.
        """
        if resolved.task != self.task or resolved.algo != self.algo.name:
            raise ConfigError(f"internal: a trial of {resolved.algo} on {resolved.task.name} for {self.algo.name}")
        eval_env = _eval_settings(resolved, self.eval_env_kwargs)
        budget = int(resolved.hyperparams["n_timesteps"])
        return dataclasses.replace(self, resolved=resolved, eval_env=eval_env, seed=seed, n_timesteps=budget)


def _eval_settings(resolved: ResolvedHyperparams, eval_env_kwargs: dict[str, Any]) -> EnvSettings:
    if not eval_env_kwargs:
        return resolved.env
    return check_env_kwargs(resolved.task, {**resolved.env_kwargs, **eval_env_kwargs})


#: The largest training seed: the harness derives env and evaluation seeds from it by adding
#: offsets, and numpy and the envs take seeds below 2^32 (a drawn seed is below 2^31 too).
MAX_SEED = 2**31 - 1


def _check_flags(args: TrainArgs, spec: AlgoSpec) -> None:
    """The cheap checks of every flag, the tuning ones last, in the order the CLI reports them."""
    if args.protocol not in PROTOCOLS and not args.conf_file:
        raise choice_error("--protocol", args.protocol, PROTOCOLS)
    if args.seed > MAX_SEED:
        raise ConfigError(f"--seed must be at most {MAX_SEED} (2^31 - 1; negative: draw one), got {args.seed}")
    check_device("--device", args.device)
    check_int("--eval-episodes", args.eval_episodes)
    check_int("--n-eval-envs", args.n_eval_envs)
    threads.check(args.num_threads)
    if args.vec_env not in ("dummy", "subproc"):
        raise choice_error("--vec-env", args.vec_env, ("dummy", "subproc"))
    if args.verbose not in (0, 1, 2):
        raise ConfigError(f"--verbose must be 0, 1 or 2, got {args.verbose}")
    if args.log_interval not in (-1, -2):  # -1: the algorithm's default, -2: no logging
        check_int("--log-interval (or -1: default, -2: none)", args.log_interval)
    if args.n_timesteps != -1:  # -1: the hyperparameter file's budget
        check_int("--n-timesteps", args.n_timesteps)
    # Checked before the run folder is made: a failed start would leave one behind.
    check_output_folder("-f/--log-folder", args.log_folder)
    if args.tensorboard_log:
        check_output_folder("-tb/--tensorboard-log", args.tensorboard_log)
    if args.trained_agent:
        path = Path(args.trained_agent)
        if path.suffix != ".zip" or not path.is_file():
            raise ConfigError(f"-i/--trained-agent must be an existing .zip model, got {args.trained_agent!r}")
        check_model_zip(path, spec)
    tuning_flags.check_arguments(args)


def check_model_zip(path: Path, algo: str | AlgoSpec) -> None:
    """Refuse a model file SB3 could not load, before any run folder exists.

    :param algo: the algorithm's name, or its registry entry (then not looked up again).
    :raises ConfigError: for a file that is not a zip, lacks SB3's ``data`` entry, or was saved
        by another algorithm.
    """
    spec = algo if isinstance(algo, AlgoSpec) else registry.get(algo)
    algo = spec.name

    try:
        with zipfile.ZipFile(path) as archive:
            data = json.loads(archive.read("data"))
            archive.testzip()
    except (zipfile.BadZipFile, KeyError, ValueError, OSError) as exc:
        reason = "not a zip file" if isinstance(exc, zipfile.BadZipFile) else f"{type(exc).__name__}: {exc}"
        raise ConfigError(f"-i/--trained-agent {str(path)!r} is not a readable SB3 model ({reason})") from None
    saved = data.get("policy_class", {}).get("__module__")
    algo_cls: type[BaseAlgorithm] = spec.load_class()
    allowed = {cls.__module__ for cls in algo_cls.policy_aliases.values()}
    if saved is not None and saved not in allowed:
        raise ConfigError(
            f"-i/--trained-agent {str(path)!r} holds a {saved} policy, which {algo} cannot load "
            f"(its policies live in {', '.join(sorted(allowed))})"
        )


def check_continued_task(model: Path, task: str) -> None:
    """Refuse ``-i`` of a model whose run record names another task than ``task``.

    Tasks of the same observation shape (reach_duplo_features and lift_brick_features) load
    each other's models without an error, and the run's hyperparameters and statistics, kept
    under the task's name, would then be silently left behind.

    :raises ConfigError: naming both tasks and the record.
    """
    recorded = loading.recorded_task(model)
    if recorded is not None and recorded[0] != task:
        theirs, record = recorded
        raise ConfigError(
            f"-i {model}: its run trained on {theirs} ({record}), not {task}: continue it with --env {theirs}"
        )


def recorded_config(model: Path, task: str) -> tuple[Path, str] | None:
    """The ``config.yml`` of the run a model zip belongs to, and that run's protocol.

    Found as every reader of a model's records finds them (:func:`loading.records_folder`).
    ``None`` for a bare zip (and for the sweep's resume checkpoints, which rebuild the sweep's
    own settings).
    """
    folder = loading.records_folder(model, "config.yml", task)
    if folder is None:
        return None
    record = run_record.read_mapping(folder / "run.yml", missing_ok=True)
    return folder / "config.yml", str(record.get("protocol") or "custom")


def check_tensorboard() -> None:
    """Import what SB3's TensorBoard output needs, so ``-tb`` fails before anything is built.

    SB3 itself swallows the ImportError at import time and raises only inside ``learn()``,
    after the run folder exists.

    :raises ConfigError: when ``torch.utils.tensorboard`` (the ``tensorboard`` package) cannot be imported.
    """
    try:
        import torch.utils.tensorboard  # noqa: F401
    except ImportError as exc:
        raise ConfigError(f"-tb needs the tensorboard package ({exc}): pip install tensorboard") from None


def resolve(args: TrainArgs) -> ResolvedRun:
    """Check every flag and resolve the run ``args`` describe; nothing is built or written.

    :raises ConfigError: for the first invalid flag or hyperparameter (one line, naming it).
    """
    spec = registry.get(args.algo)
    # --algo TD3 trains td3: its run folder and records use the registered name; everything
    # below takes the entry and the task, never their names to look up again.
    args = dataclasses.replace(args, algo=spec.name)
    algo_cls = spec.load_class()
    if args.tensorboard_log or args.track:
        check_tensorboard()
    tracking.check(args)
    task = wrappers.resolve_task(args.env)
    _check_flags(args, spec)
    params, env_kwargs = _parsed_overrides(args)
    # A tuned trial's entry, with -params still on top (rl-zoo's order).
    overrides = {**tuning_flags.trial_hyperparams(args, task.name), **params} if args.trial_id is not None else params
    if args.trained_agent:
        check_continued_task(Path(args.trained_agent), task.name)
    recorded = recorded_config(Path(args.trained_agent), task.name) if args.trained_agent else None
    if recorded is not None and args.conf_file:
        raise ConfigError(f"-i {args.trained_agent} continues with its run's {recorded[0]}; -conf cannot replace it")
    if recorded is not None:
        config_path, protocol = recorded
        print(f"Continuing with the hyperparameters of {config_path} (-params on top)", file=sys.stderr)
        resolved = resolve_recorded(spec, task, config_path, protocol, overrides, env_kwargs)
    else:
        resolved = resolve_hyperparams(spec, task, args.protocol, args.conf_file, overrides, env_kwargs)
    return _assemble(args, spec, algo_cls, resolved, params, env_kwargs)


def from_hyperparams(args: TrainArgs, resolved: ResolvedHyperparams) -> ResolvedRun:
    """The run of ``args`` whose entry was resolved already (a sweep file's run): flags checked, nothing re-read.

    ``resolved`` must be what ``args``'s ``--protocol``, ``-conf``, ``-params`` and
    ``--env-kwargs`` resolve to (the sweep resolved its runs from the same values); those
    flags are recorded (``args.yml``), not read again.

    :raises ConfigError: for an invalid flag.
    """
    args = dataclasses.replace(args, algo=registry.canonical(args.algo))
    if args.algo != resolved.algo or args.env != resolved.task.name:
        theirs = f"{resolved.algo} on {resolved.task.name}"
        raise ConfigError(f"internal: {args.algo} on {args.env} beside an entry of {theirs}")
    if args.tensorboard_log or args.track:
        check_tensorboard()
    tracking.check(args)
    spec = registry.get(args.algo)
    _check_flags(args, spec)
    return _assemble(args, spec, spec.load_class(), resolved, *_parsed_overrides(args))


def _parsed_overrides(args: TrainArgs) -> tuple[dict[str, Any], dict[str, Any]]:
    """``-params`` and ``--env-kwargs``, parsed (once per run: the ResolvedRun carries them)."""
    return parse_key_values(args.hyperparams, "-params"), parse_key_values(args.env_kwargs, "--env-kwargs")


def _assemble(
    args: TrainArgs,
    spec: AlgoSpec,
    algo_cls: type[BaseAlgorithm],
    resolved: ResolvedHyperparams,
    params: dict[str, Any],
    env_overrides: dict[str, Any],
) -> ResolvedRun:
    import numpy as np

    eval_env_kwargs = parse_key_values(args.eval_env_kwargs, "--eval-env-kwargs")
    eval_env = _eval_settings(resolved, eval_env_kwargs)
    seed = args.seed
    if seed < 0:
        seed = int(np.random.default_rng().integers(2**31 - 1))
        if not args.optimize_hyperparameters:
            print(f"Seed {seed} (drawn; recorded in run.yml; --seed {seed} repeats it)", file=sys.stderr)
    budget = args.n_timesteps if args.n_timesteps > 0 else int(resolved.hyperparams["n_timesteps"])
    run = ResolvedRun(
        args=args,
        algo=spec,
        algo_cls=algo_cls,
        resolved=resolved,
        eval_env_kwargs=eval_env_kwargs,
        eval_env=eval_env,
        seed=seed,
        n_timesteps=budget,
        uuid_str=f"_{uuid.uuid4()}" if args.uuid else "",
        params=params,
        env_overrides=env_overrides,
    )
    # Here, not in harness.train: harness.train and the sweep worker both resolve through
    # _assemble, once per run, before anything is built.
    short = short_budget(run)
    if short is not None:
        warnings.warn(short, ShortBudgetWarning, stacklevel=3)
    return run


def short_budget(run: ResolvedRun) -> str | None:
    """Why ``run``'s budget ends before it learns (:class:`ShortBudgetWarning`), or ``None`` when it does not.

    Not judged for a run that continues a model (``-i``, a sweep's resumed run: the model's step
    counter and replay buffer decide, and the budget is the steps left) or for a tuning study
    (each trial samples its own ``learning_starts`` or ``n_steps``).
    """
    if run.args.trained_agent or run.args.optimize_hyperparameters:
        return None
    defaults = constructor_defaults(run.algo_cls)
    hyperparams = run.hyperparams
    where = f"{run.algo.name} on {run.task.name}: the budget of {run.n_timesteps} agent steps"
    if run.algo.off_policy:
        starts = hyperparams.get("learning_starts", defaults.get("learning_starts"))
        if isinstance(starts, int) and run.n_timesteps <= starts:
            return (
                f"{where} ends before learning starts (learning_starts: {starts}): no update runs, the model stays "
                f"as initialised; raise -n above {starts} or lower learning_starts"
            )
        return None
    n_steps = hyperparams.get("n_steps", defaults.get("n_steps"))
    n_envs = hyperparams.get("n_envs", 1)
    if isinstance(n_steps, int) and isinstance(n_envs, int) and run.n_timesteps < n_steps * n_envs:
        rollout = n_steps * n_envs
        return (
            f"{where} is shorter than one rollout (n_steps {n_steps} x n_envs {n_envs} = {rollout}): SB3 collects "
            f"whole rollouts, so the run trains {rollout} steps and learns from that one rollout only; "
            "raise -n or lower n_steps"
        )
    return None
