"""Train an agent: ``python -m harness.train --algo sac --env reach_site``.

The flags are rl-baselines3-zoo's, with the same meaning, plus ``--protocol`` (``default`` or
``paper``: which bundled hyperparameter set to use). Runs go to ``<log folder>/<algo>/<task>_<N>``
in rl-zoo's layout, with ``run.yml`` recording seed, protocol, versions, commit and machine.
Invalid input stops before anything is built, with one line on stderr and exit code 2.

The flags are declared once, as the fields of the frozen :class:`~harness.run.args.TrainArgs`
(the parser is generated from them), and resolved once into a :class:`~harness.run.resolved.ResolvedRun`
(task, registry entry, hyperparameters, env settings, seed) that training, tuning trials, the
sweep worker and the benchmarks build from.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import wrappers  # noqa: F401  (first: MUJOCO_GL and the torch/dm_control import order)
from harness.cli.errors import run_cli
from harness.cli.signals import sigterm_as_interrupt
from harness.run import tracking
from harness.run.args import build_parser as build_parser  # re-exported: the flags live in train_args
from harness.run.experiment import build_experiment as build_experiment  # re-exported: benchmarks import it here
from harness.run.resolved import ResolvedRun, TrainArgs, resolve
from harness.tuning import tuner as tuning

if TYPE_CHECKING:
    pass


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
    """The command line (default: ``sys.argv``) as :class:`~harness.run.resolved.TrainArgs`."""
    return TrainArgs.from_namespace(build_parser().parse_args(argv))


def main(argv: list[str] | None = None) -> int:
    """Entry point: parse, resolve once, train; exit code 2 with one line on bad input."""
    # The parser lists the registered algorithms, so a broken plug-in fails in here: one line too.
    return run_cli(lambda: train(resolve(parse_args(argv))))


if __name__ == "__main__":
    sys.exit(main())
