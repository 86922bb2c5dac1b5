"""The training CLI: every algorithm on a pixel and a state task, run folders, resume, bad input."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch
import yaml

from harness.algorithms import registry
from harness.algorithms.classes import get_algo
from harness.train import main
from tests.cli_run import run_module

# Tiny settings per algorithm so a CLI run takes seconds on CPU.
TINY: dict[str, list[str]] = {
    "vpg": ["n_steps:50", "n_envs:1"],
    "trpo": ["n_steps:50", "batch_size:25", "n_critic_updates:1", "n_envs:1"],
    "ppo": ["n_steps:50", "batch_size:25", "n_epochs:1", "n_envs:1"],
    "ddpg": ["learning_starts:50", "buffer_size:1000", "batch_size:16"],
    "td3": ["learning_starts:50", "buffer_size:1000", "batch_size:16"],
    "sac": ["learning_starts:50", "buffer_size:1000", "batch_size:16"],
    "drqv2": ["learning_starts:50", "buffer_size:1000", "batch_size:8", "compute_dtype:float32"],
    "tqc": ["learning_starts:50", "buffer_size:1000", "batch_size:16"],
    "crossq": ["learning_starts:50", "buffer_size:1000", "batch_size:16"],
}
#: The built-ins (a plug-in installed in the venv has its own tests).
ALGOS = [spec.name for spec in registry.BUILTINS]
#: Tiny networks: an MLP on pixels for SB3's algorithms; DrQ-v2 has only its CNN policy.
TINY_POLICY: dict[str, list[str]] = {
    "drqv2": ["policy_kwargs:{feature_dim: 8, net_arch: [16], features_extractor_kwargs: {n_filters: 4, n_layers: 2}}"],
}
DEFAULT_TINY_POLICY = ["policy:MlpPolicy", "policy_kwargs:{net_arch: [8]}"]
PIXEL_ONLY = {a for a in ALGOS if not registry.get(a).takes("features")}
CASES = [
    (algo, task)
    for algo in sorted(ALGOS)
    for task in ("reach_site", "reach_site_features")
    if registry.get(algo).takes("features" if task.endswith("_features") else "vision")
]


def tiny_args(
    algo: str, task: str, folder: Path, steps: int = 200, seed: int = 1, extra: list[str] | None = None
) -> list[str]:
    """CLI arguments for a short run with tiny networks (MLPs on pixels are cheapest).

    Pixel runs use the fast render profile and action repeat 4 (63-step episodes): rendering is
    nearly all their cost on CPU.
    """
    params = [*TINY[algo], *TINY_POLICY.get(algo, DEFAULT_TINY_POLICY)]
    args = ["--algo", algo, "--env", task, "-n", str(steps), "-f", str(folder), "--seed", str(seed)]
    args += ["--eval-freq", str(steps), "--eval-episodes", "1", "--verbose", "0", "-params", *params]
    if task.endswith("_features"):
        return args + (extra or [])
    return [*args, "--env-kwargs", "render_quality:fast", "action_repeat:4", *(extra or [])]


def run_folder(folder: Path, algo: str, task: str, n: int = 1) -> Path:
    return folder / algo / f"{task}_{n}"


@pytest.mark.parametrize(("algo", "task"), CASES)
def test_cli_trains_and_writes_the_run_folder(algo: str, task: str, tmp_path: Path) -> None:
    steps = 200 if task.endswith("_features") else 100
    assert main(tiny_args(algo, task, tmp_path, steps=steps)) == 0
    run = run_folder(tmp_path, algo, task)
    for name in (f"{task}.zip", "best_model.zip", "evaluations.npz", "0.monitor.csv"):
        assert (run / name).is_file(), name
    for name in ("config.yml", "args.yml", "command.txt", "run.yml"):
        assert (run / task / name).is_file(), name
    record = yaml.safe_load((run / task / "run.yml").read_text())
    assert record["status"] == "finished"
    assert record["seed"] == 1 and record["protocol"] == "default"
    assert record["num_timesteps"] >= steps
    assert record["render_quality"] == ("default" if task.endswith("_features") else "fast")
    assert record["versions"]["stable-baselines3"].startswith("2.")
    assert len(record["git"]["commit"] or "x" * 40) == 40
    config = yaml.safe_load((run / task / "config.yml").read_text())
    assert config["policy_kwargs"]["net_arch"] == ([16] if algo in PIXEL_ONLY else [8])
    recorded_args = yaml.safe_load((run / task / "args.yml").read_text())
    assert Path(tmp_path).is_absolute() and not Path(recorded_args["log_folder"]).is_absolute(), "published"
    assert isinstance(recorded_args["env_kwargs"], dict), "as rl-zoo records it: the mapping the envs used"
    episodes = (run / "0.monitor.csv").read_text().splitlines()[2:]
    assert len(episodes) >= 1, "one row per finished training episode"
    assert np.load(run / "evaluations.npz")["results"].shape[1] == 1


@pytest.mark.parametrize("algo", sorted(set(ALGOS) - PIXEL_ONLY))  # drqv2: tests/drqv2/test_drqv2.py
def test_saved_model_round_trip(algo: str, tmp_path: Path) -> None:
    import wrappers

    task = "reach_site_features"
    assert main(tiny_args(algo, task, tmp_path)) == 0
    cls = get_algo(algo)
    first = cls.load(run_folder(tmp_path, algo, task) / f"{task}.zip", device="cpu")
    first.save(tmp_path / "again.zip")
    second = cls.load(tmp_path / "again.zip", device="cpu")
    for (name, a), (_, b) in zip(first.policy.state_dict().items(), second.policy.state_dict().items(), strict=True):
        assert torch.equal(a, b), name
    env = wrappers.make_env(task, action_repeat=2)
    obs = np.stack([env.reset(seed=s)[0] for s in range(5)])
    np.testing.assert_array_equal(first.predict(obs, deterministic=True)[0], second.predict(obs, deterministic=True)[0])


def test_same_seed_same_result(tmp_path: Path) -> None:
    for _ in range(2):
        assert main(tiny_args("sac", "reach_site_features", tmp_path, steps=300, seed=7)) == 0
    a = get_algo("sac").load(run_folder(tmp_path, "sac", "reach_site_features", 1) / "reach_site_features.zip")
    b = get_algo("sac").load(run_folder(tmp_path, "sac", "reach_site_features", 2) / "reach_site_features.zip")
    for (name, x), (_, y) in zip(a.policy.state_dict().items(), b.policy.state_dict().items(), strict=True):
        assert torch.equal(x, y), name


def test_drawn_seed_is_recorded(tmp_path: Path) -> None:
    args = tiny_args("ppo", "reach_site_features", tmp_path)
    args[args.index("--seed") + 1] = "-1"
    assert main(args) == 0
    run = run_folder(tmp_path, "ppo", "reach_site_features")
    seed = yaml.safe_load((run / "reach_site_features" / "run.yml").read_text())["seed"]
    assert isinstance(seed, int) and seed >= 0
    assert yaml.safe_load((run / "reach_site_features" / "args.yml").read_text())["seed"] == seed


def test_continue_training_keeps_counting_and_the_replay_buffer(tmp_path: Path) -> None:
    task = "reach_site_features"
    assert main(tiny_args("sac", task, tmp_path, extra=["--save-replay-buffer"])) == 0
    first = run_folder(tmp_path, "sac", task, 1)
    assert (first / "replay_buffer.pkl").is_file()
    args = tiny_args("sac", task, tmp_path, extra=["--save-replay-buffer", "-i", str(first / f"{task}.zip")])
    assert main(args) == 0
    second = run_folder(tmp_path, "sac", task, 2)
    model = get_algo("sac").load(second / f"{task}.zip")
    assert model.num_timesteps == 400
    model.load_replay_buffer(second / "replay_buffer.pkl")
    assert model.replay_buffer is not None and model.replay_buffer.size() == 400
    record = yaml.safe_load((second / task / "run.yml").read_text())
    assert record["continued_from"].endswith(f"{task}_1/{task}.zip")
    assert not Path(record["continued_from"]).is_absolute()  # -i took an absolute path


def test_continuing_uses_the_runs_own_hyperparameters(tmp_path: Path, capsys: Any) -> None:
    # A run trained with its own entry (-conf) continues with that entry, not the protocol's.
    task = "reach_site_features"
    conf = tmp_path / "best.yml"
    conf.write_text(
        yaml.safe_dump(
            {
                task: {
                    "n_timesteps": 200,
                    "policy": "MlpPolicy",
                    "learning_starts": 50,
                    "batch_size": 16,
                    "buffer_size": 1000,
                    "learning_rate": 4.79e-4,
                    "gradient_steps": 2,
                    "train_freq": 2,
                    "policy_kwargs": {"net_arch": [12, 10]},
                    "env_kwargs": {"action_repeat": 2},
                }
            }
        )
    )
    base = ["--algo", "sac", "--env", task, "-n", "100", "-f", str(tmp_path / "logs"), "--verbose", "0"]
    assert main([*base, "--eval-freq", "-1", "-conf", str(conf)]) == 0
    first = tmp_path / "logs" / "sac" / f"{task}_1"
    assert main([*base, "--eval-freq", "-1", "-i", str(first / f"{task}.zip"), "-params", "learning_rate:1e-3"]) == 0
    assert "Continuing with the hyperparameters of" in capsys.readouterr().err
    config = yaml.safe_load((tmp_path / "logs" / "sac" / f"{task}_2" / task / "config.yml").read_text())
    assert config["policy_kwargs"] == {"net_arch": [12, 10]}, "config.yml records the network the model has"
    assert (config["gradient_steps"], config["learning_starts"], config["learning_rate"]) == (2, 50, 1e-3)
    model = get_algo("sac").load(tmp_path / "logs" / "sac" / f"{task}_2" / f"{task}.zip")
    assert model.gradient_steps == 2 and [
        m.out_features for m in model.actor.latent_pi if hasattr(m, "out_features")
    ] == [12, 10]
    # The network cannot change on a continued run: one line, exit 2.
    bad = [*base, "-i", str(first / f"{task}.zip"), "-params", "policy_kwargs:{net_arch: [64, 64]}"]
    assert main(bad) == 2
    assert "a continued run keeps its network" in capsys.readouterr().err


BAD_INPUT = [
    (["--algo", "sacc"], ("--algo must be one of ['vpg', ", "], got 'sacc'. Did you mean: 'sac'?")),
    (["--env", "reach_sight"], "unknown task 'reach_sight'. Did you mean: 'reach_site'"),
    # The suggestion first, before the long list of what the algorithm takes (issue 41).
    (
        ["-params", "learning_rat:1e-3"],
        "unknown hyperparameter 'learning_rat' for sac. Did you mean: 'learning_rate'? sac takes: ['batch_size', ",
    ),
    # Another algorithm's key is named as such, not "corrected" to the nearest of this one's.
    (["-params", "n_epochs:3"], "unknown hyperparameter 'n_epochs' for sac: on-policy ppo takes it, not sac. sac"),
    (["-params", "batch_size:many"], "hyperparameter batch_size must be an integer >= 2, got 'many'"),
    (["-params", "gamma:1.5"], "hyperparameter gamma must be in (0.0, 1.0], got 1.5"),
    (["-params", "tau:-0.1"], "hyperparameter tau must be in [0.0, 1.0], got -0.1"),
    (
        ["-params", "policy_kwargs:{net_arc: [8]}"],
        "unknown policy_kwargs key 'net_arc' for sac MlpPolicy. Did you mean: 'net_arch'? MlpPolicy takes: [",
    ),
    (["-params", "policy_kwargs:dict(net_arch=__import__('os').getcwd())"], "unsupported expression"),
    (
        ["-params", "policy_kwargs:{activation_fn: Sigmoidd}"],
        "policy_kwargs activation_fn must be one of ['Tanh', 'ReLU', 'ELU', 'GELU', 'LeakyReLU', 'SiLU'],"
        " got 'Sigmoidd'",
    ),
    (
        ["-params", "frame_stack:3"],
        "hyperparameter 'frame_stack' is not supported here: set env_kwargs: {frame_stack: k}",
    ),
    (["--env-kwargs", "frame_stack:0"], "frame_stack must be an integer >= 1, got 0"),
    (["--env-kwargs", "framestack:2"], "unknown env kwarg 'framestack'. Did you mean: 'frame_stack'?"),
    (
        ["--protocol", "papers"],
        "--protocol must be one of ['default', 'paper'], got 'papers'. Did you mean: 'paper'?",
    ),
    (["-i", "missing.zip"], "-i/--trained-agent must be an existing .zip model, got 'missing.zip'"),
    (["-conf", "missing.yml"], "cannot read missing.yml: No such file or directory"),
    (["--device", "gpu"], "--device must be one of ['auto', 'cpu', 'cuda', 'cuda:<index>'], got 'gpu'."),
    (["--device", "cuda:x"], "--device must be one of ['auto', 'cpu', 'cuda', 'cuda:<index>'], got 'cuda:x'"),
    # SB3 would silently train on the CPU; here CUDA is either missing or has fewer devices.
    (["--device", "cuda:99"], ("--device cuda:99: ",)),
]


@pytest.mark.parametrize(("extra", "message"), BAD_INPUT)
def test_bad_input_fails_before_training(
    extra: list[str], message: str | tuple[str, ...], tmp_path: Path, capsys: Any
) -> None:
    args = ["--algo", "sac", "--env", "reach_site_features", "-f", str(tmp_path / "logs"), *extra]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ")
    # A tuple: the parts around a long list of allowed values.
    for part in (message,) if isinstance(message, str) else message:
        assert part in err[0]
    assert not (tmp_path / "logs").exists(), "nothing may be written for bad input"


def test_bad_yaml_type_in_conf_file(tmp_path: Path, capsys: Any) -> None:
    conf = tmp_path / "sac.yml"
    conf.write_text('reach_site_features:\n  n_timesteps: 100\n  policy: MlpPolicy\n  batch_size: "256"\n')
    assert main(["--algo", "sac", "--env", "reach_site_features", "-conf", str(conf), "-f", str(tmp_path)]) == 2
    assert "hyperparameter batch_size must be an integer >= 2, got '256'" in capsys.readouterr().err


def test_bad_input_leaves_existing_run_untouched(tmp_path: Path) -> None:
    assert main(tiny_args("ppo", "reach_site_features", tmp_path)) == 0
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    args = tiny_args("ppo", "reach_site_features", tmp_path, extra=["--env-kwargs", "action_repeat:0"])
    assert main(args) == 2
    after = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    assert before == after


def test_cli_error_has_no_traceback_and_exits_nonzero(tmp_path: Path) -> None:
    result = run_module("harness.train", "--algo", "sac", "--env", "reach_sight", "-f", str(tmp_path), timeout=120)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert "error: unknown task 'reach_sight'" in result.stderr


def test_run_record_keeps_the_commit_the_run_started_from(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from harness.records import run_record

    states = iter([{"commit": "a" * 40, "dirty": False}, {"commit": "b" * 40, "dirty": True}])
    monkeypatch.setattr(run_record, "git_state", lambda: next(states))
    assert main(tiny_args("ppo", "reach_site_features", tmp_path)) == 0
    record = yaml.safe_load(
        (run_folder(tmp_path, "ppo", "reach_site_features") / "reach_site_features" / "run.yml").read_text()
    )
    assert record["git"] == {"commit": "a" * 40, "dirty": False}


def test_continue_without_a_replay_buffer_starts_a_fresh_seed_phase(tmp_path: Path, capsys: Any) -> None:
    # DrQ-v2's 3-step windows used to fail two steps after -i from an empty buffer.
    task = "reach_site"
    assert main(tiny_args("drqv2", task, tmp_path, steps=60)) == 0
    first = run_folder(tmp_path, "drqv2", task, 1)
    assert not (first / "replay_buffer.pkl").exists()
    capsys.readouterr()
    assert main(tiny_args("drqv2", task, tmp_path, steps=60, extra=["-i", str(first / f"{task}.zip")])) == 0
    assert "a fresh seed phase of 50 random-action steps (until step 110)" in capsys.readouterr().err
    model = get_algo("drqv2").load(run_folder(tmp_path, "drqv2", task, 2) / f"{task}.zip")
    assert model.num_timesteps >= 120 and model._n_updates > 0


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"not a zip", "is not a readable SB3 model (not a zip file)"),
        (None, "is not a readable SB3 model (KeyError"),
    ],
)
def test_unreadable_model_zip_is_refused_before_anything_exists(
    content: bytes | None, message: str, tmp_path: Path, capsys: Any
) -> None:
    import zipfile

    bad = tmp_path / "bad.zip"
    if content is None:
        with zipfile.ZipFile(bad, "w") as archive:
            archive.writestr("something_else", "x")
    else:
        bad.write_bytes(content)
    logs = tmp_path / "logs"
    assert main(["--algo", "sac", "--env", "reach_site_features", "-i", str(bad), "-f", str(logs)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
    assert not logs.exists()


def test_model_of_another_algorithm_is_refused(tmp_path: Path, capsys: Any) -> None:
    assert main(tiny_args("sac", "reach_site_features", tmp_path)) == 0
    model = run_folder(tmp_path, "sac", "reach_site_features") / "reach_site_features.zip"
    logs = tmp_path / "other"
    assert main(["--algo", "ppo", "--env", "reach_site_features", "-i", str(model), "-f", str(logs)]) == 2
    assert "holds a stable_baselines3.sac.policies policy, which ppo cannot load" in capsys.readouterr().err
    assert not logs.exists()


def test_tensorboard_log_gets_sb3_scalars(tmp_path: Path) -> None:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    tb = tmp_path / "tb"
    extra = ["-tb", str(tb), "--log-interval", "1"]
    assert main(tiny_args("td3", "reach_site_features", tmp_path / "logs", steps=300, extra=extra)) == 0
    events = sorted(tb.rglob("events.out.tfevents.*"))
    assert events, f"no event file under {tb}"
    accumulator = EventAccumulator(str(events[0].parent))
    accumulator.Reload()
    scalars = set(accumulator.Tags()["scalars"])
    assert {"rollout/ep_rew_mean", "train/actor_loss", "train/critic_loss"} <= scalars, sorted(scalars)
    assert events[0].parent.parent == tb / "reach_site_features", "rl-zoo's layout: <tb>/<task>/<ALGO>_<N>"


def test_missing_tensorboard_is_one_line_before_anything_exists(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: Any
) -> None:
    # None in sys.modules makes the import raise ImportError, as an uninstalled package would.
    monkeypatch.setitem(sys.modules, "torch.utils.tensorboard", None)
    logs, tb = tmp_path / "logs", tmp_path / "tb"
    assert main(tiny_args("td3", "reach_site_features", logs, extra=["-tb", str(tb)])) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: -tb needs the tensorboard package"), err
    assert not logs.exists() and not tb.exists()


@pytest.mark.parametrize("verbose", [0, 1])
def test_sb3_logger_leaves_no_folder_in_the_temp_dir(
    verbose: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import tempfile

    # A temp dir of this test's own, so other processes' SB3-* folders cannot fool it.
    temp = tmp_path / "tmp"
    temp.mkdir()
    monkeypatch.setenv("TMPDIR", str(temp))
    monkeypatch.setattr(tempfile, "tempdir", str(temp))
    args = tiny_args("td3", "reach_site_features", tmp_path / "logs")
    args[args.index("--verbose") + 1] = str(verbose)
    assert main(args) == 0
    assert not list(temp.glob("SB3-*"))
    run = run_folder(tmp_path / "logs", "td3", "reach_site_features")
    assert not [p.name for p in run.rglob("*") if p.name in ("progress.csv", "log.txt")], "SB3 writes no files"


def test_records_name_hyperparameter_files_without_local_paths(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from harness.config.entries import hyperparams_file
    from harness.records import run_record

    assert run_record.project_path(hyperparams_file("td3", "paper")) == "hyperparams/paper/td3.yml"
    monkeypatch.chdir(tmp_path)
    assert run_record.project_path(tmp_path / "mine" / "td3.yml") == "mine/td3.yml"
    conf = tmp_path / "mine" / "sac.yml"
    conf.parent.mkdir()
    conf.write_text(yaml.safe_dump({"reach_site_features": {"n_timesteps": 100, "policy": "MlpPolicy"}}))
    assert main(tiny_args("sac", "reach_site_features", tmp_path / "logs", extra=["-conf", str(conf)])) == 0
    record = (
        run_folder(tmp_path / "logs", "sac", "reach_site_features") / "reach_site_features" / "run.yml"
    ).read_text()
    assert yaml.safe_load(record)["hyperparams_file"] == "mine/sac.yml"
    assert str(tmp_path) not in record


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_ctrl_c_or_sigterm_saves_the_model_and_records_the_run_as_interrupted(tmp_path: Path, sig: str) -> None:
    import signal
    import time

    argv = [sys.executable, "-m", "harness.train", "--algo", "sac", "--env", "reach_site_features", "-n", "1000000"]
    argv += ["--seed", "0", "-f", str(tmp_path), "--eval-freq", "-1", "--num-threads", "1", "--verbose", "0"]
    argv += ["-params", "learning_starts:100", "batch_size:16", "policy_kwargs:{net_arch: [8]}"]
    # SIGINT as a terminal sends it (xdist's workers ignore it, and children inherit that).
    restore = lambda: signal.signal(signal.SIGINT, signal.SIG_DFL)  # noqa: E731
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=restore)
    params = tmp_path / "sac" / "reach_site_features_1" / "reach_site_features"
    deadline = time.time() + 120
    while not (params / "run.yml").is_file() and time.time() < deadline:
        time.sleep(0.5)
    time.sleep(3)  # into the training loop
    proc.send_signal(getattr(signal, sig))
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    record = yaml.safe_load((params / "run.yml").read_text())
    assert record["status"] == "interrupted", "a run stopped short of its budget must not read as finished"
    assert 0 < record["num_timesteps"] < 1_000_000
    assert (tmp_path / "sac" / "reach_site_features_1" / "reach_site_features.zip").is_file()
