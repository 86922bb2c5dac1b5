"""rl-zoo's experiment flow, with the small changes this benchmark needs.

:class:`Experiment` subclasses ``rl_zoo3.exp_manager.ExperimentManager`` and overrides only:

- ``__init__``: built from one :class:`~harness.run.resolved.ResolvedRun` (flags, registry entry,
  hyperparameters, env settings, seed: resolved once, by :func:`harness.run.resolved.resolve`);
- ``read_hyperparameters``: the entry was already loaded and validated by ``harness.config.entries``
  (no ``eval``, unknown keys rejected before anything is built), and the envs are built from
  the resolved settings;
- ``setup_experiment`` (:meth:`Experiment.build_model`, the one factory of envs and models,
  for runs and tuning trials alike) and ``_load_pretrained_agent``: the class is the run's,
  not a name looked up in rl-zoo's table;
- ``_preprocess_hyperparams``: whitelisted names become classes before rl-zoo sees them, and
  ``normalize``/``normalize_kwargs`` become the checked ``VecNormalize`` arguments
  (:mod:`harness.config.normalization`; rl-zoo ``eval``s a string);
- ``_maybe_normalize``: statistics are loaded only for a model that continues (rl-zoo also
  loads a ``vecnormalize.pkl`` it finds relative to the working directory), and a continued
  model whose run normalised but whose statistics are missing is an error, not a fresh start;
- ``create_callbacks``: the best model's statistics are kept apart (``vecnormalize_best.pkl``;
  rl-zoo's ``vecnormalize.pkl`` is overwritten at the end) and checkpoints save theirs;
- ``create_envs``: evaluation envs get their own seeds (rl-zoo reuses the training seed, so
  evaluation episodes replayed the training env's first starts);
- ``learn``: continuing with ``-i`` keeps the step counter (rl-zoo restarts it, and with it
  every schedule);
- ``_save_config``: plain-YAML ``config.yml``/``args.yml`` (rl-zoo writes Python-tagged YAML)
  and ``run.yml`` with seed, protocol, budget, env settings, versions, commit and machine.
"""

from __future__ import annotations

import datetime as dt
import shutil
import sys
import time
from pathlib import Path
from typing import Any, cast

import yaml
from huggingface_sb3 import EnvironmentName
from rl_zoo3.exp_manager import ExperimentManager
from rl_zoo3.utils import get_latest_run_id
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, CheckpointCallback, EvalCallback
from stable_baselines3.common.logger import HumanOutputFormat, KVWriter, Logger
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

from harness.agents import loading
from harness.cli import threads
from harness.cli.errors import ConfigError
from harness.cli.signals import StopOnSignal
from harness.config import normalization
from harness.config.entries import ResolvedHyperparams, constructor_defaults, materialize
from harness.records import run_record
from harness.run import tracking
from harness.run.resolved import ResolvedRun
from harness.run.resume import RecordEpisodes
from wrappers.registry import TaskSpec

#: Flags of ``harness.train`` that name files or folders (recorded without local paths).
PATH_ARGS = ("log_folder", "tensorboard_log", "trained_agent", "conf_file", "export_best")
#: Added to the training seed for evaluation envs, so they never replay training starts.
EVAL_SEED_OFFSET = 1_000_000


def sb3_logger(folder: str | None, verbose: int) -> Logger:
    """SB3's logger for a model without TensorBoard: the console at ``verbose >= 1``, and no files.

    SB3's default (``configure(None, ...)``, built by every ``learn()``) creates an empty
    ``<tmp>/SB3-<date>`` folder each time; this one belongs to ``folder`` (the run folder, or
    ``None`` for a tuning trial) and writes nothing there either.
    """
    outputs: list[KVWriter] = [HumanOutputFormat(sys.stdout)] if verbose >= 1 else []
    return Logger(folder, outputs)


class TaskName(EnvironmentName):  # type: ignore[misc]
    """rl-zoo's env name, spelled as our short task name (``logs/sac/reach_site_1``)."""

    def __new__(cls, task: TaskSpec) -> TaskName:  # noqa: D102
        name = str.__new__(cls, task.name)
        name._gym_id = task.gym_id
        return name


class SaveBestStats(BaseCallback):
    """Called on each new best evaluation: save the training env's ``VecNormalize`` statistics.

    Writes rl-zoo's ``vecnormalize.pkl`` (which the final save overwrites, as in rl-zoo) and
    ``vecnormalize_best.pkl``, which stays the statistics of ``best_model.zip``.

    :param params_path: the run's ``<run>/<task>/`` folder.
    """

    def __init__(self, params_path: Path) -> None:
        super().__init__(verbose=0)
        self.params_path = params_path

    def _on_step(self) -> bool:
        stats = self.model.get_vec_normalize_env()
        if stats is not None:
            self.params_path.mkdir(parents=True, exist_ok=True)
            stats.save(str(self.params_path / normalization.STATS_FILE))
            stats.save(str(self.params_path / normalization.BEST_STATS_FILE))
        return True


class Experiment(ExperimentManager):
    """One training run in rl-zoo's layout (``<log folder>/<algo>/<task>_<N>/``), or a tuning trial's model.

    :param run: the resolved run (:func:`harness.run.resolved.resolve`): everything is built from it.
    :param run_folder: the run folder (the sweep's); default: rl-zoo's next ``<task>_<N>``.
    :param resuming: continuing the same run folder from a checkpoint (the sweep runner).
    :param extra_record: more keys for ``run.yml`` (the sweep's).
    :param trial: a tuning trial's model: no folder, files or callbacks, and console output only
        as ``verbose`` asks.
    :param verbose: the model's (and this manager's) verbosity; default ``--verbose`` for a run,
        0 for a trial (the tuner passes 2 when ``--verbose 2`` asks for the trials' output).
    """

    def __init__(
        self,
        run: ResolvedRun,
        run_folder: str | None = None,
        resuming: bool = False,
        extra_record: dict[str, Any] | None = None,
        trial: bool = False,
        verbose: int | None = None,
    ) -> None:
        args = run.args
        if verbose is None:
            verbose = 0 if trial else args.verbose
        super().__init__(
            # args.yml records the seed this run uses, drawn or given.
            args.as_namespace(seed=run.seed),
            run.algo.name,
            run.task.gym_id,
            log_folder=args.log_folder,
            tensorboard_log="" if trial else args.tensorboard_log,
            n_timesteps=run.n_timesteps,
            eval_freq=-1 if trial else args.eval_freq,
            n_eval_episodes=args.eval_episodes,
            save_freq=-1 if trial else args.save_freq,
            trained_agent=args.trained_agent,
            seed=run.seed,
            log_interval=args.log_interval,
            save_replay_buffer=args.save_replay_buffer,
            verbose=verbose,
            vec_env_type=args.vec_env,
            n_eval_envs=args.n_eval_envs,
            device=args.device,
            show_progress=False if trial else args.progress,
            uuid_str=run.uuid_str,
        )
        self.run = run
        self.trial = trial
        #: Continuing the same run folder from a checkpoint (the sweep runner): the monitor
        #: appends, and config.yml/args.yml/command.txt of the first start are kept.
        self.resuming = resuming
        self.extra_record = dict(extra_record or {})
        self.interrupted = False
        # rl-zoo derives folder names from the gym id ("rmbench-reach_site-v0"); use the task name.
        self.env_name = TaskName(run.task)
        #: Whether this Experiment picks (and so owns) its run folder: rl-zoo's next number.
        self._own_folder = run_folder is None
        if run_folder is not None:
            self.save_path = str(run_folder)
        else:
            run_id = get_latest_run_id(self.log_path, self.env_name) + 1
            self.save_path = str(Path(self.log_path) / f"{self.env_name}_{run_id}{run.uuid_str}")
        self.params_path = f"{self.save_path}/{self.env_name}"
        if self.tensorboard_log is not None:
            self.tensorboard_log = str(Path(args.tensorboard_log) / self.env_name)
        elif args.track and not trial:
            # W&B takes a tracked run's metrics from its TensorBoard events (rl-zoo's way).
            self.tensorboard_log = str(Path(self.save_path) / "tensorboard" / self.env_name)
        #: The W&B run of a tracked run (``harness.run.tracking``), set by ``harness.train``.
        self.tracked: Any = None
        self.started = time.time()
        # Captured once, at the start: the code that runs is the code checked out now, even if
        # the checkout changes before the run ends.
        self._provenance: dict[str, Any] = (
            {}
            if trial
            else {
                "git": run_record.git_state(),
                "machine": run_record.machine(),
                "versions": run_record.package_versions(),
            }
        )

    @property
    def resolved(self) -> ResolvedHyperparams:
        """The run's validated hyperparameter entry."""
        return self.run.resolved

    def read_hyperparameters(self) -> tuple[dict[str, Any], dict[str, Any]]:
        """Return the already-validated entry (and the copy that ``config.yml`` records).

        The envs are built from the resolved settings (``make_env(settings=...)``), never from
        the entry's ``env_kwargs`` again.
        """
        saved = {key: self.resolved.hyperparams[key] for key in sorted(self.resolved.hyperparams)}
        hyperparams = {**self.resolved.hyperparams, "env_kwargs": {"settings": self.run.env}}
        self.eval_env_kwargs = {"settings": self.run.eval_env}
        if self.verbose > 0:
            print(f"Hyperparameters: {self.resolved.source} [{self.resolved.entry}]")
            print(yaml.safe_dump(saved, sort_keys=True, default_flow_style=None), end="")
        return hyperparams, saved

    def setup_experiment(self) -> tuple[BaseAlgorithm, dict[str, Any]]:
        """rl-zoo's entry point: :meth:`build_model`, and the saved hyperparameters."""
        model, saved = self.build_model()
        return model, saved

    def build_model(self) -> tuple[BaseAlgorithm, dict[str, Any]]:
        """The one factory of this project's envs and models: a run's, a trial's, a benchmark's.

        rl-zoo's ``setup_experiment`` with the run's resolved class (never looked up by name),
        without its ``ars`` and ``-optimize`` branches; a trial (``trial=True``) writes nothing,
        so a study's trials leave no run folders.

        :return: the model (loaded from ``-i`` when continuing) and the entry ``config.yml`` records.
        """
        unprocessed, saved = self.read_hyperparameters()
        hyperparams, self.env_wrapper, self.callbacks, self.vec_env_wrapper = self._preprocess_hyperparams(unprocessed)
        fresh_folder = self._own_folder and not self.trial and not Path(self.save_path).exists()
        try:
            if not self.trial:
                self.create_log_folder()  # type: ignore[no-untyped-call]
                self.create_callbacks()
            model, saved = self._build(hyperparams, saved)
        except BaseException:
            # A start that failed leaves no run folder behind to take the next run number
            # (only a folder this call made, holding only what it wrote: monitor, empty params).
            if fresh_folder and Path(self.save_path).is_dir():
                shutil.rmtree(self.save_path, ignore_errors=True)
            raise
        return model, saved

    def _build(self, hyperparams: dict[str, Any], saved: dict[str, Any]) -> tuple[BaseAlgorithm, dict[str, Any]]:
        # build_model's envs and model, once the run folder exists.
        env = self.create_envs(self.n_envs, no_log=self.trial)
        try:
            hyperparams = self._preprocess_action_noise(hyperparams, saved, env)
            if self.continue_training:
                model = self._load_pretrained_agent(hyperparams, env)
            else:
                model = self.run.algo_cls(
                    env=env,
                    tensorboard_log=self.tensorboard_log,
                    seed=self.seed,
                    verbose=self.verbose,
                    device=self.device,
                    **hyperparams,
                )
        except BaseException:
            env.close()
            raise
        if not self.trial:
            self._save_config(saved)
        return model, saved

    def _load_pretrained_agent(self, hyperparams: dict[str, Any], env: VecEnv) -> BaseAlgorithm:
        # rl-zoo's, with the run's class (rl-zoo looks the name up in its ALGOS table).
        print("Loading pretrained agent")
        kwargs = {k: v for k, v in hyperparams.items() if k not in ("policy", "policy_kwargs")}
        try:
            model = self.run.algo_cls.load(
                self.trained_agent,
                env=env,
                seed=self.seed,
                tensorboard_log=self.tensorboard_log,
                verbose=self.verbose,
                device=self.device,
                **kwargs,
            )
        except loading.MODEL_LOAD_ERRORS as exc:
            # SB3's check_for_correct_spaces: a model of another task or observation kind.
            if isinstance(exc, ValueError) and "spaces do not match" in str(exc):
                raise ConfigError(
                    f"-i {self.trained_agent}: the model does not fit {self.resolved.task.name} with these env "
                    f"settings ({exc}); continue it on the task and observation it was trained on"
                ) from None
            raise ConfigError(
                f"-i {self.trained_agent}: cannot load the model: {loading.load_error_text(exc)}"
            ) from None
        replay_buffer = Path(self.trained_agent).parent / "replay_buffer.pkl"
        if replay_buffer.is_file():
            print("Loading replay buffer")
            load = getattr(model, "load_replay_buffer", None)
            if load is None:
                raise ConfigError(f"{replay_buffer} lies beside -i, but {self.algo} has no replay buffer to load")
            load(str(replay_buffer), truncate_last_traj=self.truncate_last_trajectory)
        return model

    def _preprocess_hyperparams(self, hyperparams: dict[str, Any]) -> Any:
        hyperparams = materialize(hyperparams)
        extra = hyperparams.pop("normalize_kwargs", None)
        if "normalize" in hyperparams:
            gamma = hyperparams.get("gamma", constructor_defaults(self.run.algo_cls).get("gamma"))
            observation = self.run.env.observation.value
            kwargs = normalization.normalize_kwargs(hyperparams.pop("normalize"), extra, gamma, observation)
            if kwargs is not None:
                # rl-zoo's _preprocess_normalization takes a mapping as VecNormalize's arguments.
                hyperparams["normalize"] = kwargs
        return super()._preprocess_hyperparams(hyperparams)

    def stats_for_continuing(self) -> Path:
        """Where the statistics of the ``-i`` model are (:func:`harness.config.normalization.stats_path`)."""
        return normalization.stats_path(Path(self.trained_agent), self.resolved.task.name)

    def _maybe_normalize(self, env: VecEnv, eval_env: bool) -> VecEnv:
        continuing = bool(self.trained_agent) and not self.resuming
        stats_path = self.stats_for_continuing() if continuing else None
        if not self.normalize:
            if stats_path is not None and stats_path.is_file():
                raise ConfigError(
                    f"-i {self.trained_agent}: its run normalised observations ({stats_path}), "
                    "but these hyperparameters do not; add normalize: true"
                )
            return env
        kwargs = dict(self.normalize_kwargs)
        if eval_env:
            kwargs.update(norm_reward=False, training=False)
        task = self.resolved.task.name
        if stats_path is None:
            # A fresh run, or an exact resume (harness.run.resume restores the statistics itself).
            return cast(VecEnv, normalization.tag(VecNormalize(env, **kwargs), task))
        stats = normalization.load_stats(stats_path, origin=f"-i {self.trained_agent}")
        normalization.check_task(stats, task, str(stats_path), f"this run (-i {self.trained_agent})")
        normalization.tag(stats, task)
        stats.set_venv(env)
        # The running statistics continue; the settings are this run's (what config.yml records),
        # not the loaded file's: a changed clip_obs or gamma applies from here on.
        for key in ("norm_obs", "clip_obs", "clip_reward", "gamma", "epsilon"):
            if key in kwargs and getattr(stats, key, None) != kwargs[key]:
                setattr(stats, key, kwargs[key])
        stats.training = not eval_env
        stats.norm_reward = bool(kwargs.get("norm_reward", True))
        return cast(VecEnv, stats)

    def create_callbacks(self) -> None:
        """rl-zoo's callbacks; with ``normalize``, every saved model gets its statistics beside it."""
        super().create_callbacks()  # type: ignore[no-untyped-call]
        if not self.normalize:
            return
        for callback in self.callbacks:
            if isinstance(callback, CheckpointCallback):
                callback.save_vecnormalize = True  # rl_model_vecnormalize_<k>_steps.pkl
            if isinstance(callback, EvalCallback):
                on_best = SaveBestStats(Path(self.params_path))
                on_best.parent = callback
                callback.callback = on_best
                callback.callback_on_new_best = on_best

    def create_envs(self, n_envs: int, eval_env: bool = False, no_log: bool = False) -> VecEnv:
        """Build the vec env; evaluation envs are seeded apart from the training ones.

        Every env gets an :class:`~harness.run.resume.EpisodeRecorder` outermost (so a checkpoint can
        replay its episode); a resumed run's monitor appends to the file restored beside it.
        """
        user_wrapper, train_seed = self.env_wrapper, self.seed
        self.env_wrapper = RecordEpisodes(user_wrapper)
        if self.resuming:
            self.monitor_kwargs = {**self.monitor_kwargs, "override_existing": False}
        if eval_env:
            self.seed = train_seed + EVAL_SEED_OFFSET
        try:
            env: VecEnv = super().create_envs(n_envs, eval_env=eval_env, no_log=no_log)
        finally:
            self.env_wrapper, self.seed = user_wrapper, train_seed
        return env

    def learn(self, model: BaseAlgorithm) -> None:
        """Train for ``n_timesteps`` more steps; a continued run keeps counting from its model."""
        kwargs: dict[str, Any] = {"reset_num_timesteps": not self.continue_training}
        if self.log_interval > -1:
            kwargs["log_interval"] = self.log_interval
        elif self.log_interval < -1:
            kwargs["log_interval"] = None
        # StopOnSignal: a SIGTERM whose exception Python swallowed still stops the run at its next step.
        kwargs["callback"] = [*self.callbacks, StopOnSignal()]
        if model.tensorboard_log is None:
            # With -tb, SB3's own logger writes under the TensorBoard folder, as it should.
            model.set_logger(sb3_logger(self.save_path, model.verbose))
        try:
            model.learn(self.n_timesteps, **kwargs)
        except KeyboardInterrupt:
            self.interrupted = True
            print("Interrupted: saving the model as it is", file=sys.stderr)
        finally:
            if self.callbacks:
                self.callbacks[0].on_training_end()
            if model.env is not None:
                model.env.close()

    def _save_config(self, saved_hyperparams: dict[str, Any]) -> None:
        params = Path(self.params_path)
        if self.resuming:
            self.write_run_record(status="running")
            print(f"Log path: {self.save_path} (resumed)")
            return
        run_record.write_yaml(params / "config.yml", saved_hyperparams)
        args = dict(vars(self.args))
        # rl-zoo's tools (enjoy, record_video) build their env from args.yml's env_kwargs: the
        # mapping this run's envs were built with, as rl-zoo records it, not the CLI's strings.
        args["env_kwargs"] = dict(self.resolved.env_kwargs)
        args["eval_env_kwargs"] = {**self.resolved.env_kwargs, **self.run.eval_env_kwargs}
        # args.yml is published with hub folders: no absolute local paths, no database password.
        for key in PATH_ARGS:
            if args.get(key):
                args[key] = run_record.project_path(args[key])
        if args.get("storage"):
            from harness.records.optuna_storage import redacted_url

            args["storage"] = redacted_url(args["storage"])
        run_record.write_yaml(params / "args.yml", dict(sorted(args.items())))
        # The interpreter as "python": a published record shows no local paths.
        argv = list(getattr(sys, "orig_argv", ["python", *sys.argv]))
        (params / "command.txt").write_text(" ".join(["python", *argv[1:]]) + "\n")
        self.write_run_record(status="running")
        print(f"Log path: {self.save_path}")

    def run_record(self, status: str, model: BaseAlgorithm | None = None) -> dict[str, Any]:
        """The contents of ``run.yml``: everything needed to tell runs apart and redo one."""
        env_settings = self.run.env.as_dict()
        record: dict[str, Any] = {
            "status": status,
            "algo": self.algo,
            "task": self.resolved.task.name,
            "gym_id": self.resolved.task.gym_id,
            "protocol": self.resolved.protocol,
            "hyperparams_file": run_record.project_path(self.resolved.source),
            "hyperparams_entry": self.resolved.entry,
            "seed": self.seed,
            "eval_seed": self.seed + EVAL_SEED_OFFSET,
            "n_timesteps": self.n_timesteps,
            # As the other paths of a record: never absolute (records are published).
            "continued_from": run_record.project_path(self.trained_agent) if self.trained_agent else None,
            "env": env_settings,
            "render_quality": env_settings["render_quality"],
            "device": str(self.device),
            **self._provenance,
            "started_at": dt.datetime.fromtimestamp(self.started, dt.timezone.utc).isoformat(timespec="seconds"),
            **self.extra_record,
        }
        if model is not None:
            record["num_timesteps"] = int(model.num_timesteps)
            if hasattr(model, "compute_dtype_in_use"):
                # compute_dtype: auto resolves per machine (drqv2.policies.resolve_compute_dtype).
                record["compute_dtype_in_use"] = model.compute_dtype_in_use
            record["finished_at"] = run_record.now()
            record["wall_time_s"] = round(time.time() - self.started, 1)
        return record

    def write_run_record(self, status: str, model: BaseAlgorithm | None = None) -> None:
        """Write (or update) ``run.yml`` in the run folder (and the tracked W&B run's config)."""
        record = self.run_record(status, model)
        run_record.write_yaml(Path(self.params_path) / "run.yml", record)
        if self.tracked is not None:
            self.tracked.config.update({"run": record}, allow_val_change=True)


def build_experiment(run: ResolvedRun, **experiment_kwargs: Any) -> tuple[Any, Experiment]:
    """The model and :class:`~harness.run.experiment.Experiment` of one resolved run.

    Sets torch's threads (``--num-threads`` > 0) and the global seed, starts W&B tracking
    (``--track``), then lets the Experiment build env and model (:meth:`Experiment.build_model`).
    ``train``, the sweep worker and the benchmarks all come through here, so a benchmark
    measures the model a run trains.

    :param run: :func:`harness.run.resolved.resolve`'s result.
    :param experiment_kwargs: extra Experiment arguments (the sweep's run folder and record).
    """
    from stable_baselines3.common.utils import set_random_seed

    threads.apply(run.args.num_threads, run.task)
    set_random_seed(run.seed)
    experiment = Experiment(run, **experiment_kwargs)
    if run.args.track:
        # Before the model exists: W&B's TensorBoard sync patches the writer SB3 creates.
        experiment.tracked = tracking.start(
            run.args,
            Path(experiment.save_path),
            tracking.run_name(run.algo.name, run.task.name, run.seed),
            {
                "algo": run.algo.name,
                "task": run.task.name,
                "seed": run.seed,
                "protocol": run.resolved.protocol,
                "n_timesteps": run.n_timesteps,
                "hyperparams": run.hyperparams,
                "env_kwargs": run.resolved.env_kwargs,
                "hyperparams_file": run_record.project_path(run.resolved.source),
            },
            params_folder=Path(experiment.params_path),
        )
    model, _ = experiment.build_model()
    return model, experiment
