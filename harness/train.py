"""Train an agent: ``python -m harness.train --algo sac --env reach_site``.

The flags are rl-baselines3-zoo's, with the same meaning, plus ``--protocol`` (``default`` or
``paper``: which bundled hyperparameter set to use). Runs go to ``<log folder>/<algo>/<task>_<N>``
in rl-zoo's layout, with ``run.yml`` recording seed, protocol, versions, commit and machine.
Invalid input stops before anything is built, with one line on stderr and exit code 2.

The flags become a frozen :class:`~harness.resolved.TrainArgs`, resolved once into a
:class:`~harness.resolved.ResolvedRun` (task, registry entry, hyperparameters, env settings,
seed) that training, tuning trials, the sweep worker and the benchmarks build from.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import wrappers  # noqa: F401  (first: MUJOCO_GL and the torch/dm_control import order)
from harness import registry, run_record, threads, tracking, tuning
from harness.cli_args import HelpFormatter
from harness.config import PROTOCOLS
from harness.errors import run_cli
from harness.resolved import ResolvedRun, TrainArgs, resolve
from harness.signals import sigterm_as_interrupt

if TYPE_CHECKING:
    from harness.experiment import Experiment


def build_parser() -> argparse.ArgumentParser:
    """The CLI, flag for flag as ``rl_zoo3.train`` where they overlap."""
    p = argparse.ArgumentParser(
        prog="python -m harness.train",
        description=__doc__.splitlines()[0],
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
    tuning.add_arguments(p)
    tracking.add_arguments(p)
    return p


def build_experiment(run: ResolvedRun, **experiment_kwargs: Any) -> tuple[Any, Experiment]:
    """The model and :class:`~harness.experiment.Experiment` of one resolved run.

    Sets torch's threads (``--num-threads`` > 0) and the global seed, starts W&B tracking
    (``--track``), then lets the Experiment build env and model (:meth:`Experiment.build_model`).
    ``train``, the sweep worker and the benchmarks all come through here, so a benchmark
    measures the model a run trains.

    :param run: :func:`harness.resolved.resolve`'s result.
    :param experiment_kwargs: extra Experiment arguments (the sweep's run folder and record).
    """
    from stable_baselines3.common.utils import set_random_seed

    from harness.experiment import Experiment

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


def train(run: ResolvedRun) -> str:
    """Run one training job (or, with ``-optimize``, a tuning study) described by ``run``.

    :return: the run folder (with ``-optimize``: the exported best-trial YAML).
    """
    if run.args.optimize_hyperparameters:
        return tuning.optimize(run)
    model, experiment = build_experiment(run)
    exit_code = 1
    try:
        if experiment.continue_training:
            _fresh_seed_phase_without_replay(model)
        with sigterm_as_interrupt():  # kill, timeout, a scheduler's limit: save, as Ctrl-C does
            experiment.learn(model)
        experiment.save_trained_model(model)
        # Ctrl-C or SIGTERM saved the model as it is: a run that stopped short of its budget
        # says so, and reports leave it out.
        experiment.write_run_record(status="interrupted" if experiment.interrupted else "finished", model=model)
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


def parse_args(argv: list[str] | None = None) -> TrainArgs:
    """The command line (default: ``sys.argv``) as :class:`~harness.resolved.TrainArgs`."""
    return TrainArgs.from_namespace(build_parser().parse_args(argv))


def main(argv: list[str] | None = None) -> int:
    """Entry point: parse, resolve once, train; exit code 2 with one line on bad input."""
    # The parser lists the registered algorithms, so a broken plug-in fails in here: one line too.
    return run_cli(lambda: train(resolve(parse_args(argv))))


if __name__ == "__main__":
    sys.exit(main())
