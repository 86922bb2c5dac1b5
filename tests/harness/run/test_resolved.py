"""One resolved run: ``harness.train``'s flags resolved once, and everything built from that."""

from __future__ import annotations

import sys
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

import wrappers
from harness.algorithms import registry
from harness.algorithms.classes import get_algo
from harness.config.entries import resolve_hyperparams, resolve_recorded, validate_hyperparams
from harness.records import run_record
from harness.run.resolved import ResolvedRun, ShortBudgetWarning, TrainArgs, resolve
from harness.sweeps import worker
from harness.sweeps.spec import load_sweep
from harness.sweeps.state import DONE
from harness.train import build_experiment, parse_args
from wrappers.errors import EnvConfigError
from wrappers.factory import check_env_kwargs, resolve_settings

TASK = "reach_site_features"
#: Everything that looks a name up or checks a setting: none may run once a run is resolved.
RESOLVERS: tuple[Callable[..., Any], ...] = (
    wrappers.resolve_task,
    resolve_settings,
    check_env_kwargs,
    validate_hyperparams,
    resolve_hyperparams,
    resolve_recorded,
    registry.get,
    get_algo,
)


def patch_resolvers(
    monkeypatch: pytest.MonkeyPatch, resolvers: tuple[Callable[..., Any], ...], forbid: bool
) -> list[str]:
    """Replace every resolver, wherever a module of the project imported it, by one that records its call.

    ``forbid``: the call raises; otherwise the real resolver runs.
    """
    calls: list[str] = []
    for module in list(sys.modules.values()):
        name = getattr(module, "__name__", "")
        if name.split(".")[0] not in ("harness", "wrappers", "drqv2", "vpg"):
            continue
        for attr, value in list(vars(module).items()):
            for resolver in resolvers:
                if value is resolver:

                    def replaced(*args: Any, _real: Callable[..., Any] = resolver, **kwargs: Any) -> Any:
                        calls.append(_real.__name__)
                        if forbid:
                            raise AssertionError(f"{_real.__name__} called after the run was resolved")
                        return _real(*args, **kwargs)

                    monkeypatch.setattr(module, attr, replaced)
    return calls


def forbid_resolving(
    monkeypatch: pytest.MonkeyPatch, resolvers: tuple[Callable[..., Any], ...] = RESOLVERS
) -> list[str]:
    """Every resolver raises, and its call is recorded (nothing may resolve again)."""
    return patch_resolvers(monkeypatch, resolvers, forbid=True)


def test_train_args_defaults_are_the_parsers() -> None:
    parsed = parse_args(["--algo", "sac", "--env", TASK])
    assert parsed == TrainArgs(algo="sac", env=TASK)


def test_train_args_round_trip_through_the_command_line() -> None:
    args = TrainArgs(
        algo="ppo",
        env=TASK,
        protocol="paper",
        n_timesteps=1000,
        seed=3,
        hyperparams=["n_steps:64", "normalize:true"],
        env_kwargs=["action_repeat:2"],
        save_replay_buffer=True,
        wandb_tags=["a", "b"],
        num_threads=1,
    )
    assert parse_args(args.to_argv()) == args
    assert parse_args(TrainArgs(algo="sac", env=TASK).to_argv()) == TrainArgs(algo="sac", env=TASK)
    # rl-zoo's short spellings come first, as the sweep worker's command.txt records them.
    assert TrainArgs(algo="sac", env=TASK, hyperparams=["gamma:0.9"]).to_argv()[4:] == ["-params", "gamma:0.9"]


def test_a_resolved_run_is_frozen_and_draws_its_seed_once(capsys: Any) -> None:
    run = resolve(parse_args(["--algo", "sac", "--env", TASK]))
    assert run.args.seed == -1 and run.seed >= 0
    assert f"Seed {run.seed}" in capsys.readouterr().err
    with pytest.raises(AttributeError):
        run.seed = 1
    assert run.n_timesteps == run.hyperparams["n_timesteps"]
    assert run.env.action_repeat == run.eval_env.action_repeat == 2
    assert run.algo.name == "sac" and run.algo_cls is get_algo("sac")


def test_eval_env_kwargs_resolve_into_their_own_settings() -> None:
    run = resolve(parse_args(["--algo", "sac", "--env", TASK, "--eval-env-kwargs", "action_repeat:4", "--seed", "0"]))
    assert (run.env.action_repeat, run.eval_env.action_repeat) == (2, 4)
    with pytest.raises(EnvConfigError, match="action_repeat"):
        resolve(parse_args(["--algo", "sac", "--env", TASK, "--eval-env-kwargs", "action_repeat:0"]))


@pytest.mark.parametrize(
    ("algo", "params"),
    [
        ("sac", ["learning_starts:64", "batch_size:32", "buffer_size:1000"]),
        ("ppo", ["n_steps:64", "batch_size:32", "n_envs:2", "normalize:true"]),
    ],
)
def test_nothing_is_resolved_again_once_the_run_is(
    algo: str, params: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    argv = ["--algo", algo, "--env", TASK, "-n", "128", "--eval-freq", "64", "--eval-episodes", "1"]
    argv += ["--seed", "0", "-f", str(tmp_path), "--num-threads", "1", "--verbose", "0", "-params", *params]
    run = resolve(parse_args(argv))
    calls = forbid_resolving(monkeypatch)
    model, experiment = build_experiment(run)
    experiment.learn(model)
    experiment.save_trained_model(model)
    experiment.write_run_record("finished", model)
    assert calls == []
    record = run_record.read_mapping(Path(experiment.params_path) / "run.yml")
    assert record["env"] == run.env.as_dict() and record["seed"] == 0
    assert (Path(experiment.save_path) / "evaluations.npz").is_file()
    assert model.num_timesteps >= 128


def test_the_sweep_worker_trains_the_run_its_sweep_resolved(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    sweep_file = tmp_path / "s.yml"
    sweep_file.write_text(
        "name: s\nalgos: [sac]\ntasks: [reach_site_features]\nseeds: [0]\nn_timesteps: 128\n"
        "params: {learning_starts: 64, batch_size: 32}\neval: {freq: 64, episodes: 1}\ncheckpoint_freq: 64\n"
    )
    spec = load_sweep(sweep_file).runs[0]
    root = tmp_path / "runs" / "s"
    # The run the worker trains is the one harness.train resolves from the same flags.
    handed = spec.train_run(root, num_threads=1)
    parsed = resolve(parse_args(spec.flags(root, num_threads=1).to_argv()))
    assert isinstance(handed, ResolvedRun)
    assert (handed.hyperparams, handed.env, handed.seed, handed.n_timesteps) == (
        parsed.hyperparams,
        parsed.env,
        parsed.seed,
        parsed.n_timesteps,
    )
    assert handed.args == parsed.args
    # The worker's one resolution is its sweep file's (load_sweep) and the registry entry of the
    # run's algorithm (spec.train_run); its task, entry and env settings are never resolved again.
    calls = forbid_resolving(monkeypatch, tuple(r for r in RESOLVERS if r not in (registry.get, get_algo)))
    assert worker.train_run(spec, sweep_file, root, threads=1) == worker.EXIT_DONE
    assert calls == []
    assert run_record.read_mapping(spec.folder(root) / DONE)["num_timesteps"] >= 128


ROOT = Path(__file__).resolve().parents[3]
PUBLISHED_TD3 = ROOT / "results/cpu_features/hub/td3-reach_site_features/td3-reach_site_features.zip"


@pytest.mark.parametrize(
    ("argv", "warned"),
    [
        # Issue 41: off-policy runs that end in their seed phase, on-policy runs shorter than a rollout.
        (["--algo", "td3", "-n", "1000", "-params", "learning_starts:1000"], "ends before learning starts"),
        (["--algo", "td3", "-n", "1001", "-params", "learning_starts:1000"], None),
        (["--algo", "td3", "--env", "reach_site_features", "-n", "3000"], "(learning_starts: 5000)"),
        (["--algo", "drqv2", "--env", "reach_duplo", "-n", "300"], "(learning_starts: 2000)"),
        (["--algo", "ppo", "-n", "127", "-params", "n_steps:64", "n_envs:2"], "(n_steps 64 x n_envs 2 = 128)"),
        (["--algo", "ppo", "-n", "128", "-params", "n_steps:64", "n_envs:2"], None),
        (["--algo", "vpg", "-n", "100", "-params", "n_steps:200", "n_envs:1"], "the run trains 200 steps and learns"),
        # A continued model's own counter decides (its budget is the steps left): not judged.
        (["--algo", "td3", "-n", "10", "-i", str(PUBLISHED_TD3)], None),
    ],
)
def test_a_budget_that_ends_before_learning_warns_once_when_resolved(argv: list[str], warned: str | None) -> None:
    if "--env" not in argv:
        argv = [*argv, "--env", TASK]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = resolve(parse_args([*argv, "--seed", "0"]))
    short = [w for w in caught if issubclass(w.category, ShortBudgetWarning)]
    if warned is None:
        assert short == []
        return
    assert len(short) == 1
    message = str(short[0].message)
    assert message.startswith(f"{run.algo.name} on {run.task.name}: the budget of {run.n_timesteps} agent steps")
    assert warned in message


def test_the_sweep_worker_warns_of_a_short_budget(tmp_path: Path) -> None:
    sweep_file = tmp_path / "s.yml"
    sweep_file.write_text(
        "name: s\nalgos: [sac]\ntasks: [reach_site_features]\nseeds: [0]\nn_timesteps: 64\n"
        "params: {learning_starts: 64}\neval: {freq: 64, episodes: 1}\ncheckpoint_freq: 64\n"
    )
    spec = load_sweep(sweep_file).runs[0]
    with pytest.warns(ShortBudgetWarning, match=r"sac on reach_site_features: the budget of 64 agent steps ends"):
        spec.train_run(tmp_path / "runs" / "s", num_threads=1)


def count_resolving(monkeypatch: pytest.MonkeyPatch, resolvers: tuple[Callable[..., Any], ...]) -> list[str]:
    """Like :func:`forbid_resolving`, but each resolver runs and its call is recorded."""
    return patch_resolvers(monkeypatch, resolvers, forbid=False)


@pytest.mark.parametrize(
    "extra",
    [[], ["--eval-env-kwargs", "render_quality:fast"], ["-params", "learning_rate:0.001"]],
    ids=["plain", "eval-env-kwargs", "params"],
)
def test_resolve_looks_each_name_up_once(extra: list[str], monkeypatch: pytest.MonkeyPatch) -> None:
    # Issue 40: resolve() handed names down, and the config and env checks looked the algorithm
    # and the task up again (registry.get three times, the task three times in one call).
    args = parse_args(["--algo", "TD3", "--env", TASK, "--seed", "0", *extra])
    calls = count_resolving(monkeypatch, (wrappers.resolve_task, registry.get, get_algo))
    run = resolve(args)
    assert calls.count("get") == 1, calls
    assert calls.count("resolve_task") == 1, calls
    assert "get_algo" not in calls, calls
    assert run.algo.name == "td3" and run.task.name == TASK
