"""Tuning with Optuna (``-optimize``): studies, samplers, NaN pruning, export, replay, storage, workers.

Budgets are tiny (300 agent steps of reach_site_features per trial, 16x16 networks pinned with
``-params``) so each study takes seconds; the numbers they produce mean nothing.
"""

from __future__ import annotations

import contextlib
import glob
import os
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import closing
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import optuna
import pytest
import yaml
from optuna.trial import TrialState

import wrappers
from harness.algorithms import registry, samplers
from harness.config.entries import resolve_hyperparams
from harness.config.values import load_yaml
from harness.records import optuna_storage
from harness.run.resolved import TrainArgs
from harness.train import main
from harness.tuning import study as tuning_study
from harness.tuning import tuner as tuning

TASK = "reach_site_features"
STUDY = f"sac-{TASK}"
TINY = ["-params", "policy_kwargs:{net_arch: [16, 16]}", "buffer_size:1000"]


def study_args(folder: Path, *extra: str, algo: str = "sac", steps: int = 300) -> list[str]:
    """A tiny study: two trials, two evaluations of one episode each, one torch thread."""
    args = ["--algo", algo, "--env", TASK, "-optimize", "-n", str(steps), "--n-trials", "2"]
    args += ["--n-evaluations", "2", "--eval-episodes", "1", "-f", str(folder), "--seed", "3", "--num-threads", "1"]
    return [*args, *extra]


def load(folder: Path, algo: str = "sac", name: str | None = None) -> optuna.Study:
    name = name or f"{algo}-{TASK}"
    return optuna.load_study(study_name=name, storage=f"sqlite:///{folder / algo / name}.db")


def check_trials(study: optuna.Study, n: int, n_seeds: int = 1) -> None:
    """Every trial ran and recorded what the study promises (values, spread, seeds, entry)."""
    trials = study.get_trials()
    assert len(trials) == n
    for t in trials:
        assert t.state in (TrialState.COMPLETE, TrialState.PRUNED), (t.number, t.state)
        assert t.params, "searched values are recorded"
        assert t.user_attrs["seeds"] == [t.number * n_seeds + i for i in range(n_seeds)]
        assert t.user_attrs["hyperparams"]["policy_kwargs"]["net_arch"] == [16, 16], "pinned, not searched"
        assert 1 in t.intermediate_values, "the first evaluation reached the pruner"
        if t.state is TrialState.COMPLETE:
            returns = t.user_attrs["returns"]
            assert len(returns) == n_seeds
            assert t.value == pytest.approx(np.mean(returns))
            assert t.user_attrs["mean"] == pytest.approx(t.value)
            assert t.user_attrs["std"] == pytest.approx(np.std(returns))
            assert t.intermediate_values[2] == pytest.approx(t.value), "objective = last evaluation"
            assert [e["step"] for e in t.user_attrs["evaluations"]] == [150, 300]


# --------------------------------------------------------------------------- one shared study


@pytest.fixture(scope="module")
def study_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A two-trial, two-seed TPE/median study in the default SQLite storage."""
    folder = tmp_path_factory.mktemp("study")
    assert main(study_args(folder, "--n-seeds", "2", "--sampler", "tpe", "--pruner", "median", *TINY)) == 0
    return folder


def test_study_records_trials_with_seed_means(study_folder: Path) -> None:
    study = load(study_folder)
    check_trials(study, 2, n_seeds=2)
    assert study.user_attrs["setup"]["n_timesteps"] == 300
    assert study.user_attrs["setup"]["pinned"]["buffer_size"] == 1000
    # Not an absolute path: workers in another checkout (or a later session) must join the study.
    assert study.user_attrs["setup"]["hyperparams_file"] == "hyperparams/default/sac.yml"
    for t in study.trials:
        assert "learning_rate" in t.params and "policy_kwargs.net_arch" not in t.params


def test_exported_best_entry_loads_and_trains(study_folder: Path, tmp_path: Path) -> None:
    study = load(study_folder)
    exported = study_folder / "sac" / f"{STUDY}_best.yml"
    entry = load_yaml(exported)[TASK]
    assert entry == study.best_trial.user_attrs["hyperparams"]
    resolved = resolve_hyperparams("sac", wrappers.resolve_task(TASK), conf_file=str(exported))
    assert resolved.entry == TASK and resolved.hyperparams["n_timesteps"] == 300
    args = ["--algo", "sac", "--env", TASK, "-conf", str(exported), "-n", "200", "--seed", "0", "-f", str(tmp_path)]
    assert main([*args, "--eval-freq", "200", "--eval-episodes", "1", "--verbose", "0", "--num-threads", "1"]) == 0
    config = yaml.safe_load((tmp_path / "sac" / f"{TASK}_1" / TASK / "config.yml").read_text())
    assert config["learning_rate"] == entry["learning_rate"]
    assert config["batch_size"] == entry["batch_size"]


@pytest.mark.parametrize("trial_id", [0, 1])  # 0: rl-zoo silently ignores --trial-id 0
def test_trial_id_replays_the_trial(study_folder: Path, trial_id: int) -> None:
    trial = load(study_folder).trials[trial_id]
    args = ["--algo", "sac", "--env", TASK, "--trial-id", str(trial_id), "-n", "100", "--seed", "0"]
    assert main([*args, "-f", str(study_folder), "--eval-freq", "-1", "--verbose", "0", "--num-threads", "1"]) == 0
    runs = sorted((study_folder / "sac").glob(f"{TASK}_*"), key=lambda p: p.stat().st_mtime)
    config = yaml.safe_load((runs[-1] / TASK / "config.yml").read_text())
    for key in ("learning_rate", "gamma", "tau", "batch_size", "train_freq", "gradient_steps", "ent_coef"):
        assert config[key] == trial.user_attrs["hyperparams"][key], key


def test_a_study_refuses_workers_with_another_setup(study_folder: Path, capsys: Any) -> None:
    assert main(study_args(study_folder, "--n-seeds", "1", *TINY)) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert f"study {STUDY!r} was set up differently (n_seeds: study 2, here 1)" in err[0]
    assert len(load(study_folder).trials) == 2


def test_zero_trials_exports_from_an_existing_study(study_folder: Path, tmp_path: Path) -> None:
    target = tmp_path / "best.yml"
    args = study_args(study_folder, "--n-seeds", "2", "--n-trials", "0", "--export-best", str(target), *TINY)
    assert main(args) == 0
    assert load_yaml(target)[TASK] == load(study_folder).best_trial.user_attrs["hyperparams"]


def test_export_best_dash_writes_the_yaml_alone_to_stdout(study_folder: Path, capsys: Any) -> None:
    capsys.readouterr()
    args = study_args(study_folder, "--n-seeds", "2", "--n-trials", "0", "--export-best", "-", *TINY)
    assert main(args) == 0
    captured = capsys.readouterr()
    exported = yaml.safe_load(captured.out)
    assert exported[TASK] == load(study_folder).best_trial.user_attrs["hyperparams"]
    assert "Best trial" in captured.err
    assert not (study_folder / "-").exists()


# --------------------------------------------------------------------------- samplers and pruners


@pytest.mark.parametrize(
    ("sampler", "pruner", "n_jobs"), [("random", "halving", "1"), ("random", "none", "1"), ("tpe", "none", "2")]
)
def test_two_trial_study_for_each_sampler_and_pruner(sampler: str, pruner: str, n_jobs: str, tmp_path: Path) -> None:
    # tpe + median runs in the shared study above; --n-jobs 2 runs the two trials in two threads.
    assert main(study_args(tmp_path, "--sampler", sampler, "--pruner", pruner, "--n-jobs", n_jobs, *TINY)) == 0
    study = load(tmp_path)
    check_trials(study, 2)
    assert (tmp_path / "sac" / f"{STUDY}_best.yml").is_file() or not study.get_trials(states=(TrialState.COMPLETE,))


@pytest.mark.parametrize("algo", ["vpg", "trpo", "ppo", "ddpg", "td3", "tqc", "crossq"])
def test_one_trial_of_every_features_algorithm(algo: str, tmp_path: Path) -> None:
    # sac: above; drqv2 is pixel-only: its sampler is checked without training below.
    pin = ["-params", "policy_kwargs:{net_arch: [16]}"]
    if registry.get(algo).off_policy:
        pin.append("buffer_size:1000")
    else:
        pin += ["n_steps:64", "n_epochs:1"] if algo == "ppo" else ["n_steps:64"]
    args = study_args(tmp_path, "--n-trials", "1", "--pruner", "none", *pin, algo=algo, steps=256)
    assert main(args) == 0
    trial = load(tmp_path, algo).trials[0]
    assert trial.state is TrialState.COMPLETE and trial.params


@pytest.mark.parametrize("verbose", ["0", "2"])
def test_verbose_2_shows_each_trial_models_own_output(verbose: str, tmp_path: Path, capsys: Any) -> None:
    # The trial's model is built at the trials' verbosity (SB3's constructor prints its device
    # at verbose >= 1), not set after it was built; -params stays pinned in the trial.
    pin = ["-params", "policy_kwargs:{net_arch: [16]}", "n_steps:64", "n_epochs:1"]
    args = study_args(
        tmp_path, "--n-trials", "1", "--pruner", "none", "--verbose", verbose, *pin, algo="ppo", steps=128
    )
    assert main(args) == 0
    out = capsys.readouterr().out
    assert ("Using cpu device" in out) == (verbose == "2"), out[-2000:]
    assert load(tmp_path, "ppo").trials[0].user_attrs["hyperparams"]["n_steps"] == 64


def _entry(algo: str) -> tuple[Any, dict[str, Any]]:
    task = wrappers.resolve_task(TASK if registry.get(algo).takes("features") else "reach_site")
    return task, resolve_hyperparams(algo, task).hyperparams


@pytest.mark.parametrize("algo", [spec.name for spec in registry.BUILTINS])
def test_every_sampler_writes_valid_hyperparameters(algo: str) -> None:
    task, base = _entry(algo)
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=0))
    for _ in range(30):
        trial = study.ask()
        sampled = samplers.sample(algo, samplers.Space(trial, base, {}, 100_000, task.modality))
        assert sampled and trial.params
        resolved = resolve_hyperparams(algo, task, overrides=sampled)  # validated like any YAML entry
        hp = resolved.hyperparams
        if "batch_size" in hp and "n_steps" in hp and algo != "drqv2":
            assert hp["batch_size"] <= hp["n_steps"] * hp.get("n_envs", 1)
        if "train_freq" in sampled:
            assert hp["gradient_steps"] == hp["train_freq"]
        if algo == "vpg":
            assert {"vf_lambda", "normalize_advantage", "vf_batch_size"}.isdisjoint(sampled), "VPG stays VPG"
        if algo in ("vpg", "trpo", "ppo"):
            assert hp["n_steps"] * hp["n_envs"] in samplers.ROLLOUT_SIZES
            assert hp["normalize"] in samplers.NORMALIZE_FEATURES.values()
        yaml.safe_dump(_plain(hp))  # the exported YAML needs plain types


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    assert value is None or isinstance(value, bool | int | float | str), value
    return value


def test_pinned_keys_are_not_searched() -> None:
    task, base = _entry("sac")
    trial = optuna.create_study().ask()
    pinned = {"learning_rate": 1e-3, "train_freq": 4, "policy_kwargs": {"net_arch": [8]}}
    sampled = samplers.sample("sac", samplers.Space(trial, base, pinned, 10_000, task.modality))
    assert not {"learning_rate", "train_freq", "policy_kwargs.net_arch"} & set(trial.params)
    assert "learning_rate" not in sampled and "policy_kwargs" not in sampled
    assert sampled["gradient_steps"] == 4, "derived from the pinned train_freq"


def test_pruner_and_sampler_factories() -> None:
    assert isinstance(tuning_study.create_sampler("tpe", 0, 5), optuna.samplers.TPESampler)
    assert isinstance(tuning_study.create_sampler("random", 0, 5), optuna.samplers.RandomSampler)
    median = tuning_study.create_pruner("median", 5, 6)
    assert isinstance(median, optuna.pruners.MedianPruner)
    assert isinstance(tuning_study.create_pruner("halving", 5, 6), optuna.pruners.SuccessiveHalvingPruner)
    assert isinstance(tuning_study.create_pruner("none", 5, 6), optuna.pruners.NopPruner)


# --------------------------------------------------------------------------- NaN pruning


def test_a_trial_that_turns_nan_is_pruned_with_its_parameters(tmp_path: Path, capsys: Any) -> None:
    # Adam with a step size of 1e30 moves every weight by ~1e30 in its first update; the next
    # forward pass overflows float32 to inf and inf - inf is NaN, whatever the seed.
    args = study_args(tmp_path, "--n-trials", "1", *TINY, "learning_rate:1e30", "learning_starts:50")
    assert main(args) == 0, "a NaN trial is pruned, the study goes on"
    (trial,) = load(tmp_path).trials
    assert trial.state is TrialState.PRUNED
    assert trial.params and "batch_size" in trial.params, "its searched values are kept"
    assert trial.user_attrs["hyperparams"]["learning_rate"] == 1e30
    assert trial.user_attrs["pruned_reason"].startswith("non-finite training: seed 0: ")
    assert "No trial completed: nothing exported" in capsys.readouterr().out
    assert not (tmp_path / "sac" / f"{STUDY}_best.yml").exists()


def test_non_finite_names_the_bad_weight_or_loss() -> None:
    import torch
    from stable_baselines3 import SAC
    from stable_baselines3.common.logger import configure

    model = SAC("MlpPolicy", wrappers.make_env(TASK), policy_kwargs={"net_arch": [8]}, buffer_size=100)
    assert tuning.non_finite(model) is None
    model.set_logger(configure(None, []))
    model.logger.record("train/critic_loss", float("nan"))
    assert tuning.non_finite(model) == "train/critic_loss = nan"
    model.logger.record("train/critic_loss", 1.0)
    with torch.no_grad():
        next(model.actor.parameters())[0, 0] = float("inf")
    assert tuning.non_finite(model) == "weight actor.latent_pi.0.weight is not finite"


# --------------------------------------------------------------------------- the trial budget


def test_a_trial_past_max_total_trials_is_not_run() -> None:
    # The race the callback cannot close: two workers both saw room for one more trial.
    study = optuna.create_study()
    for _ in range(2):
        study.ask()  # running in "other workers"
    tuner = tuning.Tuner.__new__(tuning.Tuner)  # only the budget check runs
    tuner.args = TrainArgs(algo="sac", env=TASK, max_total_trials=2)
    study.optimize(tuner.objective, n_trials=1, catch=(tuning._OverBudgetError,))
    late = study.trials[2]
    assert late.state is TrialState.FAIL and late.user_attrs[tuning_study.OVER_BUDGET] is True
    assert late.params == {}, "nothing was sampled or trained"
    tuner.args = TrainArgs(algo="sac", env=TASK, max_total_trials=4)
    assert not tuner._over_budget(study.ask()), "placeholders do not use up the budget"


def test_max_total_trials_stops_a_second_worker(tmp_path: Path, capsys: Any) -> None:
    for seed in ("1", "2"):
        args = study_args(tmp_path, "--max-total-trials", "2", "--pruner", "none", *TINY)
        args[args.index("--seed") + 1] = seed
        assert main(args) == 0
    assert "The study has 2 trials already (--max-total-trials 2)" in capsys.readouterr().out
    assert len(load(tmp_path).trials) == 2


def test_a_restarted_worker_with_the_same_seed_proposes_new_points(tmp_path: Path) -> None:
    # The same command run twice (a session that ends, a requeued job) must not replay the
    # sampler's first proposals, which the study already tried.
    args = study_args(tmp_path, "--n-trials", "1", "--pruner", "none", "--sampler", "random", *TINY, steps=100)
    assert main(args) == 0
    assert main(args) == 0
    first, second = load(tmp_path).trials
    assert first.params != second.params


# --------------------------------------------------------------------------- bad input

BAD_INPUT = [
    (["--sampler", "tpee"], "--sampler must be one of ['tpe', 'random'], got 'tpee'. Did you mean: 'tpe'?"),
    (["--pruner", "medain"], "--pruner must be one of ['median', 'halving', 'none'], got 'medain'. Did you mean"),
    (["--storage", "not a url"], "--storage 'not a url' is not a database URL"),
    (["--storage", "nosuchdb://host/x"], "unknown database type 'nosuchdb'"),
    (["--storage", "sqlite://"], "an in-memory SQLite database cannot be shared"),
    (["--n-seeds", "0"], "--n-seeds must be an integer >= 1, got 0"),
    (["--n-evaluations", "301"], "--n-evaluations 301 exceeds the budget of 300 steps"),
    (["--trial-id", "1"], "--trial-id trains with a trial's hyperparameters; it cannot be combined with -optimize"),
    (["--export-best", "best.json"], "--export-best takes a .yml/.yaml path, got 'best.json'"),
    (["-params", "learning_rat:1e-3"], "unknown hyperparameter 'learning_rat' for sac. Did you mean: 'learning_rate'?"),
]


def _free_port() -> int:
    with contextlib.closing(socket.socket()) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.parametrize(("extra", "message"), BAD_INPUT)
def test_bad_input_is_one_line_and_exit_2(extra: list[str], message: str, tmp_path: Path, capsys: Any) -> None:
    assert main(study_args(tmp_path / "logs", *extra)) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    assert message in err[0]
    assert not (tmp_path / "logs").exists(), "nothing is written for bad input"


def test_unreachable_storage_is_one_line_and_exit_2(tmp_path: Path, capsys: Any) -> None:
    url = f"postgresql://nobody:secret@127.0.0.1:{_free_port()}/none"
    started = time.time()
    assert main(study_args(tmp_path / "logs", "--storage", url)) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: cannot open --storage 'postgresql://nobody:***@127.0.0.1:")
    assert "secret" not in err[0], "the password is not printed"
    assert time.time() - started < 30
    assert not (tmp_path / "logs").exists()


def test_trial_id_without_a_study_is_one_line(tmp_path: Path, capsys: Any) -> None:
    assert main(["--algo", "sac", "--env", TASK, "--trial-id", "0", "-f", str(tmp_path / "logs")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no such database file" in err[0]
    assert not (tmp_path / "logs").exists()


def test_unknown_study_name_lists_the_studies(study_folder: Path, capsys: Any) -> None:
    storage = f"sqlite:///{study_folder / 'sac' / STUDY}.db"
    args = [
        "--algo",
        "sac",
        "--env",
        TASK,
        "--trial-id",
        "0",
        "--storage",
        storage,
        "--study-name",
        "sac-reach_site_feature",
    ]
    assert main([*args, "-f", str(study_folder)]) == 2
    err = capsys.readouterr().err
    expected = (
        f"--study-name in {storage} must be one of ['{STUDY}'], got 'sac-reach_site_feature'. Did you mean: '{STUDY}'?"
    )
    assert expected in err


# --------------------------------------------------------------------------- several workers


def _unavailable(reason: str) -> None:
    # CI sets RMBENCH_REQUIRE_POSTGRES=1 (.ci/run): there a missing server is a failure.
    if os.environ.get("RMBENCH_REQUIRE_POSTGRES") == "1":
        pytest.fail(f"PostgreSQL is required here (RMBENCH_REQUIRE_POSTGRES=1): {reason}")
    pytest.skip(reason)


def test_ci_turns_a_missing_postgresql_into_a_failure(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("RMBENCH_REQUIRE_POSTGRES", raising=False)
    with pytest.raises(pytest.skip.Exception, match="no server"):
        _unavailable("no server")
    monkeypatch.setenv("RMBENCH_REQUIRE_POSTGRES", "1")
    with pytest.raises(pytest.fail.Exception, match=r"PostgreSQL is required here .*: no server"):
        _unavailable("no server")


def _pg_bin(name: str) -> str | None:
    found = shutil.which(name)
    if found:
        return found
    candidates = sorted(glob.glob(f"/usr/lib/postgresql/*/bin/{name}"))
    return candidates[-1] if candidates else None


@pytest.fixture(scope="module")
def postgres_url() -> Iterator[str]:
    """A throwaway PostgreSQL server on 127.0.0.1 (initdb + pg_ctl in a temporary folder)."""
    initdb, pg_ctl = _pg_bin("initdb"), _pg_bin("pg_ctl")
    if initdb is None or pg_ctl is None:
        _unavailable("no PostgreSQL server binaries (initdb, pg_ctl); apt-get install postgresql")
        return
    root = Path(tempfile.mkdtemp(prefix="rmbench-pg-"))
    # The server refuses to run as root: run it as the postgres user, which must own the folder.
    as_user: list[str] = []
    if os.geteuid() == 0:
        if shutil.which("runuser") is None or subprocess.run(["id", "postgres"], capture_output=True).returncode:
            _unavailable("running as root without a postgres user to run the server as")
        shutil.chown(root, "postgres", "postgres")
        as_user = ["runuser", "-u", "postgres", "--"]
    port = _free_port()
    data, log = root / "data", root / "server.log"
    try:
        subprocess.run([*as_user, initdb, "-D", str(data), "-A", "trust", "-U", "rmbench", "-N"], check=True,
                       capture_output=True, timeout=120)  # fmt: skip
        options = f"-p {port} -k {root} -c listen_addresses=127.0.0.1 -c fsync=off"
        subprocess.run([*as_user, pg_ctl, "-D", str(data), "-o", options, "-l", str(log), "-w", "-t", "60", "start"],
                       check=True, capture_output=True, timeout=120)  # fmt: skip
    except (subprocess.CalledProcessError, subprocess.TimeoutExpired, OSError) as exc:
        detail = log.read_text()[-500:] if log.is_file() else getattr(exc, "stderr", b"")
        shutil.rmtree(root, ignore_errors=True)
        _unavailable(f"could not start PostgreSQL: {exc}; {detail!r}")
        return
    try:
        import psycopg

        with psycopg.connect(host="127.0.0.1", port=port, user="rmbench", dbname="postgres", autocommit=True) as conn:
            conn.execute("CREATE DATABASE tuning")
        yield f"postgresql://rmbench@127.0.0.1:{port}/tuning"
    finally:
        subprocess.run([*as_user, pg_ctl, "-D", str(data), "-m", "fast", "-w", "stop"], capture_output=True, timeout=60)
        shutil.rmtree(root, ignore_errors=True)


def _two_workers(storage: str | None, folder: Path, total: int) -> Any:
    """Two processes tune one study at once; return it after both exit."""
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    workers = []
    for seed in ("11", "12"):
        args = study_args(folder, "--max-total-trials", str(total), "--pruner", "none", "--study-name", "shared", *TINY)
        args[args.index("--seed") + 1] = seed
        if storage is not None:
            args += ["--storage", storage]
        workers.append(
            subprocess.Popen(
                [sys.executable, "-m", "harness.train", *args],
                env=env,
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
            )
        )
    outputs = [w.communicate(timeout=600)[0].decode() for w in workers]
    for worker, output in zip(workers, outputs, strict=True):
        assert worker.returncode == 0, output[-3000:]
        assert "Study 'shared' in " in output
    # The study's trials and attributes, read once; the storage's connections are closed here,
    # not left to the garbage collector (a ResourceWarning in whichever test runs then).
    opened = optuna_storage.open_storage(storage or f"sqlite:///{folder / 'sac' / 'shared'}.db", create=False)
    try:
        study = optuna.load_study(study_name="shared", storage=opened)
        return SimpleNamespace(trials=study.trials, user_attrs=study.user_attrs)
    finally:
        optuna_storage.close_storage(opened)


def _check_total(study: Any, total: int) -> None:
    counted = [t for t in study.trials if not t.user_attrs.get(tuning_study.OVER_BUDGET)]
    assert len(counted) == total, [(t.number, t.state) for t in study.trials]
    assert all(t.state is TrialState.COMPLETE for t in counted)
    for t in study.trials:
        if t.user_attrs.get(tuning_study.OVER_BUDGET):
            assert t.state is TrialState.FAIL and not t.params, "a trial past the budget never trains"


def test_sigterm_marks_the_running_trial_failed_and_prints_the_summary(tmp_path: Path) -> None:
    # rl-zoo's worker dies on SIGTERM and leaves its trial RUNNING in the storage for good.
    args = study_args(tmp_path, "--pruner", "none", *TINY, steps=20000)
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    worker = subprocess.Popen(
        [sys.executable, "-m", "harness.train", *args], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT
    )

    def running() -> bool:
        # Read-only SQL: opening the study with Optuna here would create its tables too, racing
        # the worker that is creating them.
        db = tmp_path / "sac" / f"{STUDY}.db"
        if not db.is_file():
            return False
        try:
            with closing(sqlite3.connect(f"file:{db}?mode=ro", uri=True)) as connection:
                rows = connection.execute("SELECT count(*) FROM trials WHERE state = 'RUNNING'").fetchone()
        except sqlite3.OperationalError:  # the worker has not created the tables yet
            return False
        return bool(rows[0])

    deadline = time.monotonic() + 120
    while not running():
        assert worker.poll() is None and time.monotonic() < deadline, worker.communicate()[0].decode()[-3000:]
        time.sleep(0.5)
    time.sleep(2)  # into SB3's learn loop, not between trials
    worker.send_signal(signal.SIGTERM)
    output = worker.communicate(timeout=120)[0].decode()
    assert worker.returncode == 0, output[-3000:]
    assert "Stopped by signal SIGTERM: finished trials are in the study" in output
    (stopped,) = load(tmp_path).get_trials()
    assert stopped.state is TrialState.FAIL
    assert stopped.user_attrs[tuning_study.STOPPED] == "signal SIGTERM"


def _ended(study: optuna.Study, state: TrialState, **attrs: Any) -> None:
    trial = study.ask({"lr": optuna.distributions.FloatDistribution(1e-5, 1e-2, log=True)})
    for key, value in attrs.items():
        trial.set_user_attr(key, value)
    study.tell(trial, 1.0 if state is TrialState.COMPLETE else None, state=state)


def test_a_stopped_trial_is_queued_again_once_and_not_counted() -> None:
    study = optuna.create_study(direction="maximize")
    _ended(study, TrialState.COMPLETE)
    _ended(study, TrialState.FAIL, **{tuning_study.STOPPED: "signal SIGTERM"})
    _ended(study, TrialState.FAIL, **{tuning_study.ERROR: "ValueError: broken"})
    _ended(study, TrialState.FAIL)  # stopped before the mark existed: no error recorded
    assert [t.number for t in tuning_study.counted(study.trials)] == [0, 2], "stopped trials leave the budget"
    assert tuning_study.requeue_stopped(study) == [1, 3]
    assert tuning_study.requeue_stopped(study) == [], "queued once, not at every restart"
    retry = study.ask({"lr": optuna.distributions.FloatDistribution(1e-5, 1e-2, log=True)})
    assert retry.params["lr"] == study.trials[1].params["lr"], "the same parameters"
    assert retry.user_attrs[tuning_study.RETRY_OF] == 1


def test_a_trial_that_raises_records_its_error(tmp_path: Path) -> None:
    study = optuna.create_study()
    tuner = tuning.Tuner.__new__(tuning.Tuner)
    tuner.args = TrainArgs(algo="sac", env=TASK)

    def broken(_trial: optuna.Trial) -> float:
        raise tuning.ConfigError("bad entry")

    tuner._trial = broken  # type: ignore[method-assign,assignment]
    study.optimize(tuner.objective, n_trials=1, catch=(tuning.ConfigError,))
    assert study.trials[0].user_attrs[tuning_study.ERROR] == "ConfigError: bad entry"
    assert not tuning_study.was_stopped(study.trials[0]), "an error is not retried"


def test_a_schema_race_between_starting_workers_is_retried(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # Seen with two workers starting on a new SQLite file: the second one to write Optuna's
    # version row fails. It must retry (and then find the tables), not stop with an error.
    import sqlalchemy

    real, calls = optuna.storages.RDBStorage, []

    def flaky(*args: Any, **kwargs: Any) -> Any:
        calls.append(1)
        if len(calls) == 1:
            orig = Exception("UNIQUE constraint failed: alembic_version.version_num")
            raise sqlalchemy.exc.IntegrityError("INSERT INTO alembic_version", {}, orig)
        return real(*args, **kwargs)

    monkeypatch.setattr(optuna.storages, "RDBStorage", flaky)
    assert optuna_storage.open_storage(f"sqlite:///{tmp_path / 'x.db'}") is not None
    assert len(calls) == 2


def test_two_workers_share_a_sqlite_study(tmp_path: Path) -> None:
    _check_total(_two_workers(None, tmp_path, 3), 3)


def test_two_workers_share_a_postgresql_study(postgres_url: str, tmp_path: Path) -> None:
    study = _two_workers(postgres_url, tmp_path, 4)
    _check_total(study, 4)
    assert study.user_attrs["setup"]["algo"] == "sac"
    assert not (tmp_path / "sac" / "shared.db").exists(), "nothing went to the default SQLite file"


def test_a_trial_left_running_by_a_killed_worker_is_failed_and_queued_again(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # SIGKILL (or a session that ends) leaves the trial RUNNING; its heartbeat goes stale, and the
    # next worker to open the study fails it and queues its parameters again at once.
    storage = optuna.storages.RDBStorage(f"sqlite:///{tmp_path / 'study.db'}", heartbeat_interval=1, grace_period=1)
    study = optuna.create_study(study_name="s", storage=storage, direction="maximize")
    trial = study.ask({"lr": optuna.distributions.FloatDistribution(1e-5, 1e-2, log=True)})
    storage.record_heartbeat(trial._trial_id)
    time.sleep(2.5)
    monkeypatch.setattr(tuning, "open_storage", lambda url: storage)
    tuner = tuning.Tuner.__new__(tuning.Tuner)
    tuner.args = TrainArgs(algo="sac", env=TASK, verbose=0, sampler="random", n_startup_trials=1, pruner="none")
    tuner.sampler_seed = 0
    tuner.storage_url, tuner.study_name, tuner.n_evaluations = "sqlite:///x.db", "s", 1
    tuner.storage = None
    monkeypatch.setattr(tuner, "setup", lambda: {"algo": "sac"})
    opened = tuner.open_study()
    killed, retry = opened.get_trials()
    assert killed.state is TrialState.FAIL and tuning_study.was_stopped(killed)
    assert retry.state is TrialState.WAITING and retry.user_attrs[tuning_study.RETRY_OF] == 0
    assert retry.system_attrs["fixed_params"] == {"lr": killed.params["lr"]}
    assert tuning_study.counted(opened.get_trials()) == [retry], "the killed trial leaves the budget"
