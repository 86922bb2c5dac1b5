"""Train an agent: ``python -m harness.train --algo sac --env reach_site``.

The flags are rl-baselines3-zoo's, with the same meaning, plus ``--protocol`` (``default`` or
``paper``: which bundled hyperparameter set to use). Runs go to ``<log folder>/<algo>/<task>_<N>``
in rl-zoo's layout, with ``run.yml`` recording seed, protocol, versions, commit and machine.
Invalid input stops before anything is built, with one line on stderr and exit code 2.

Unlike the other CLIs (``harness.cli_args``), train keeps argparse's ``Namespace``: it is handed
to rl-zoo's ``ExperimentManager``, which takes that object itself.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import wrappers  # first: MUJOCO_GL and the torch/dm_control import order
from harness import registry, run_record, threads, tracking, tuning
from harness.algos import get_algo, register_with_rl_zoo
from harness.config import PROTOCOLS, resolve_hyperparams, resolve_recorded
from harness.devices import check_device
from harness.errors import ConfigError, check_int, run_cli
from harness.values import parse_key_values
from wrappers.factory import check_env_kwargs

if TYPE_CHECKING:
    from harness.experiment import Experiment


def build_parser() -> argparse.ArgumentParser:
    """The CLI, flag for flag as ``rl_zoo3.train`` where they overlap."""
    p = argparse.ArgumentParser(
        prog="python -m harness.train",
        description=__doc__.splitlines()[0],
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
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
    tuning.add_arguments(p)
    tracking.add_arguments(p)
    return p


def _validate_counts(args: argparse.Namespace) -> None:
    check_device("--device", args.device)
    check_int("--eval-episodes", args.eval_episodes)
    check_int("--n-eval-envs", args.n_eval_envs)
    threads.check(args.num_threads)
    if args.verbose not in (0, 1, 2):
        raise ConfigError(f"--verbose must be 0, 1 or 2, got {args.verbose}")
    if args.log_interval not in (-1, -2):  # -1: the algorithm's default, -2: no logging
        check_int("--log-interval (or -1: default, -2: none)", args.log_interval)
    if args.n_timesteps != -1:  # -1: the hyperparameter file's budget
        check_int("--n-timesteps", args.n_timesteps)
    if args.trained_agent:
        path = Path(args.trained_agent)
        if path.suffix != ".zip" or not path.is_file():
            raise ConfigError(f"-i/--trained-agent must be an existing .zip model, got {args.trained_agent!r}")
        check_model_zip(path, args.algo)


def check_model_zip(path: Path, algo: str) -> None:
    """Refuse a model file SB3 could not load, before any run folder exists.

    :raises ConfigError: for a file that is not a zip, lacks SB3's ``data`` entry, or was saved
        by another algorithm.
    """
    import json
    import zipfile

    from harness.algos import get_algo

    try:
        with zipfile.ZipFile(path) as archive:
            data = json.loads(archive.read("data"))
            archive.testzip()
    except (zipfile.BadZipFile, KeyError, ValueError, OSError) as exc:
        reason = "not a zip file" if isinstance(exc, zipfile.BadZipFile) else f"{type(exc).__name__}: {exc}"
        raise ConfigError(f"-i/--trained-agent {str(path)!r} is not a readable SB3 model ({reason})") from None
    saved = data.get("policy_class", {}).get("__module__")
    allowed = {cls.__module__ for cls in get_algo(algo).policy_aliases.values()}
    if saved is not None and saved not in allowed:
        raise ConfigError(
            f"-i/--trained-agent {str(path)!r} holds a {saved} policy, which {algo} cannot load "
            f"(its policies live in {', '.join(sorted(allowed))})"
        )


def recorded_config(model: Path, task: str) -> tuple[Path, str] | None:
    """The ``config.yml`` of the run a model zip belongs to, and that run's protocol.

    rl-zoo's layout: ``<run>/<task>/config.yml`` beside ``<run>/<task>.zip``, ``best_model.zip``
    and ``rl_model_<k>_steps.zip``; a hub folder keeps it beside the model. ``None`` for a bare
    zip (and for the sweep's resume checkpoints, which rebuild the sweep's own settings).
    """
    for folder in (model.parent / task, model.parent):
        config = folder / "config.yml"
        if config.is_file():
            record = run_record.read_mapping(folder / "run.yml", missing_ok=True)
            return config, str(record.get("protocol") or "custom")
    return None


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


def prepare(args: argparse.Namespace) -> dict[str, Any]:
    """Validate everything and return the keyword arguments of :class:`Experiment`.

    Nothing is built or written here, so invalid input never touches a run folder.
    """
    import numpy as np

    get_algo(args.algo)
    if args.tensorboard_log or args.track:
        check_tensorboard()
    tracking.check(args)
    task = wrappers.resolve_task(args.env)
    _validate_counts(args)
    tuning.check_arguments(args)
    overrides = parse_key_values(args.hyperparams, "-params")
    if args.trial_id is not None:
        # A tuned trial's entry, with -params still on top (rl-zoo's order).
        overrides = {**tuning.trial_hyperparams(args, task.name), **overrides}
    env_kwargs = parse_key_values(args.env_kwargs, "--env-kwargs")
    eval_env_kwargs = parse_key_values(args.eval_env_kwargs, "--eval-env-kwargs")
    recorded = recorded_config(Path(args.trained_agent), task.name) if args.trained_agent else None
    if recorded is not None and args.conf_file:
        raise ConfigError(f"-i {args.trained_agent} continues with its run's {recorded[0]}; -conf cannot replace it")
    if recorded is not None:
        config_path, protocol = recorded
        print(f"Continuing with the hyperparameters of {config_path} (-params on top)", file=sys.stderr)
        resolved = resolve_recorded(args.algo, task, config_path, protocol, overrides, env_kwargs)
    else:
        resolved = resolve_hyperparams(args.algo, task, args.protocol, args.conf_file, overrides, env_kwargs)
    check_env_kwargs(task.name, {**resolved.env_kwargs, **eval_env_kwargs})
    if args.seed < 0:
        args.seed = int(np.random.default_rng().integers(2**31 - 1))
        if not args.optimize_hyperparameters:
            print(f"Seed {args.seed} (drawn; recorded in run.yml; --seed {args.seed} repeats it)", file=sys.stderr)
    return {
        "resolved": resolved,
        "eval_env_kwargs": eval_env_kwargs or None,
        "log_folder": args.log_folder,
        "tensorboard_log": args.tensorboard_log,
        "n_timesteps": args.n_timesteps,
        "eval_freq": args.eval_freq,
        "n_eval_episodes": args.eval_episodes,
        "save_freq": args.save_freq,
        "trained_agent": args.trained_agent,
        "seed": args.seed,
        "log_interval": args.log_interval,
        "save_replay_buffer": args.save_replay_buffer,
        "verbose": args.verbose,
        "vec_env_type": args.vec_env,
        "n_eval_envs": args.n_eval_envs,
        "device": args.device,
        "show_progress": args.progress,
        "uuid_str": f"_{__import__('uuid').uuid4()}" if args.uuid else "",
    }


def build_experiment(args: argparse.Namespace, **experiment_kwargs: Any) -> tuple[Any, Experiment]:
    """The model and :class:`~harness.experiment.Experiment` of one run, as every entry point builds them.

    Checks and resolves ``args`` (:func:`prepare`), registers the tasks and DrQ-v2 with rl-zoo,
    sets torch's threads (``--num-threads`` > 0) and the global seed, then lets the Experiment
    build env and model. ``train``, the sweep worker and the benchmarks all come through here,
    so a benchmark measures the model a run trains.

    :param args: ``build_parser().parse_args(...)``.
    :param experiment_kwargs: extra Experiment arguments (the sweep's run folder and record).
    :raises ConfigError: for invalid input (before anything is built).
    """
    from stable_baselines3.common.utils import set_random_seed

    from harness.experiment import Experiment

    kwargs = prepare(args)
    register_with_rl_zoo()
    threads.apply(args.num_threads, args.env)
    set_random_seed(args.seed)
    experiment = Experiment(args, **kwargs, **experiment_kwargs)
    if args.track:
        # Before the model exists: W&B's TensorBoard sync patches the writer SB3 creates.
        resolved = kwargs["resolved"]
        experiment.tracked = tracking.start(
            args,
            Path(experiment.save_path),
            tracking.run_name(args.algo, resolved.task.name, args.seed),
            {
                "algo": args.algo,
                "task": resolved.task.name,
                "seed": args.seed,
                "protocol": resolved.protocol,
                # -n, or the entry's budget when it is -1 (as the Experiment takes it)
                "n_timesteps": args.n_timesteps if args.n_timesteps > 0 else resolved.hyperparams["n_timesteps"],
                "hyperparams": resolved.hyperparams,
                "env_kwargs": resolved.env_kwargs,
                "hyperparams_file": run_record.project_path(resolved.source),
            },
            params_folder=Path(experiment.params_path),
        )
    setup = experiment.setup_experiment()
    if setup is None:  # only when optimising, which never comes here
        raise ConfigError("internal: no model was built")
    return setup[0], experiment


def train(args: argparse.Namespace) -> str:
    """Run one training job (or, with ``-optimize``, a tuning study) described by ``args``.

    :return: the run folder (with ``-optimize``: the exported best-trial YAML).
    """
    if args.optimize_hyperparameters:
        return tuning.optimize(args, prepare)
    model, experiment = build_experiment(args)
    exit_code = 1
    try:
        if experiment.continue_training:
            _fresh_seed_phase_without_replay(model)
        experiment.learn(model)
        experiment.save_trained_model(model)
        experiment.write_run_record(status="finished", model=model)
        exit_code = 0
    finally:
        tracking.finish(experiment.tracked, exit_code)
    _print_summary(Path(experiment.save_path), model.num_timesteps, time.time() - experiment.started)
    return str(experiment.save_path)


def _fresh_seed_phase_without_replay(model: Any) -> None:
    """Continuing an off-policy model without its replay buffer: warm up again, and say so.

    Updates would otherwise start at once from an empty buffer (DrQ-v2's 3-step windows fail
    after two steps); a new ``learning_starts`` phase of random actions refills it first.
    """
    from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm

    if not isinstance(model, OffPolicyAlgorithm) or model.replay_buffer is None or model.replay_buffer.size() > 0:
        return
    warmup = int(model.learning_starts)
    model.learning_starts = int(model.num_timesteps) + warmup
    print(
        f"No replay buffer beside the model: a fresh seed phase of {warmup} random-action steps "
        f"(until step {model.learning_starts}) refills it before updates resume",
        file=sys.stderr,
    )


def _print_summary(run: Path, steps: int, seconds: float) -> None:
    import numpy as np

    line = f"Finished {steps} steps in {seconds:.0f} s -> {run}"
    evaluations = run / "evaluations.npz"
    if evaluations.is_file():
        results = np.load(evaluations)["results"]
        if len(results):
            last = results[-1]
            line += f"; last evaluation: {last.mean():.2f} +/- {last.std():.2f} over {len(last)} episodes"
    print(line)


def main(argv: list[str] | None = None) -> int:
    """Entry point: parse, validate, train; exit code 2 with one line on bad input."""
    # The parser lists the registered algorithms, so a broken plug-in fails in here: one line too.
    return run_cli(lambda: train(build_parser().parse_args(argv)))


if __name__ == "__main__":
    sys.exit(main())
