"""rl-zoo's ``normalize`` (harness.config.normalization): checks, run files, evaluation, hub folders, rl-zoo's loader.

Exact resume of a normalised run is tested with the other resume cases (tests/harness/sweeps/test_sweep.py).
"""

from __future__ import annotations

import pickle
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from stable_baselines3.common.vec_env import DummyVecEnv

import wrappers
from harness import evaluate, zoo
from harness.agents import evaluation, hub
from harness.agents import loading as agents
from harness.cli.errors import ConfigError
from harness.config.entries import resolve_hyperparams
from harness.config.normalization import TASK_ATTR, normalize_kwargs
from harness.train import main as train_main

TASK = "reach_site_features"
TINY = ["n_envs:1", "n_steps:64", "batch_size:32", "n_epochs:1", "policy_kwargs:{net_arch: [8]}"]


def _resolve(algo: str, task: str, **overrides: Any) -> dict[str, Any]:
    return resolve_hyperparams(algo, wrappers.resolve_task(task), "default", None, overrides, {}).hyperparams


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        (True, {"gamma": 0.98}),
        ({"norm_obs": True, "norm_reward": False}, {"norm_obs": True, "norm_reward": False, "gamma": 0.98}),
        ("dict(norm_obs=False, norm_reward=True)", {"norm_obs": False, "norm_reward": True, "gamma": 0.98}),
    ],
)
def test_normalize_takes_rl_zoos_forms_and_copies_gamma(value: Any, expected: dict[str, Any]) -> None:
    assert normalize_kwargs(value, None, 0.98, "features") == expected
    entry = _resolve("ppo", TASK, normalize=value, gamma=0.98)
    assert entry["normalize"] == (value if not isinstance(value, str) else {"norm_obs": False, "norm_reward": True})


def test_normalize_kwargs_merge_and_false_is_off() -> None:
    assert normalize_kwargs(True, {"clip_obs": 5.0}, 0.99, "features") == {"clip_obs": 5.0, "gamma": 0.99}
    assert normalize_kwargs(False, None, 0.99, "features") is None
    assert normalize_kwargs(None, None, 0.99, "features") is None


@pytest.mark.parametrize(
    ("task", "overrides", "message"),
    [
        (TASK, {"normalize": {"norm_ob": True}}, "Did you mean: 'norm_obs'"),
        (TASK, {"normalize": {"clip_obs": -1}}, "clip_obs must be a number > 0"),
        (TASK, {"normalize": "yes please"}, "must be true, false or a mapping"),
        (TASK, {"normalize": False, "normalize_kwargs": {"clip_obs": 5}}, "normalize is not"),
        (TASK, {"normalize": {"norm_obs_keys": ["proprio"]}}, "features are one vector"),
        ("reach_site", {"normalize": True}, "camera images are never normalised"),
        ("reach_site", {"normalize": {"norm_obs": False, "norm_obs_keys": ["pixels"]}}, "camera images"),
    ],
)
def test_bad_normalize_is_one_line(task: str, overrides: dict[str, Any], message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        _resolve("ppo", task, **overrides)


def test_pixel_tasks_may_normalise_rewards_or_named_vector_keys() -> None:
    assert normalize_kwargs({"norm_obs": False}, None, 0.99, "pixels") == {"norm_obs": False, "gamma": 0.99}
    assert normalize_kwargs(True, None, 0.99, "pixels_proprio") == {"norm_obs_keys": ["proprio"], "gamma": 0.99}
    with pytest.raises(ConfigError, match="vector keys only"):
        normalize_kwargs({"norm_obs_keys": ["pixels", "proprio"]}, None, 0.99, "pixels_proprio")


def test_cli_refuses_bad_normalize_with_exit_2(tmp_path: Path, capsys: Any) -> None:
    args = ["--algo", "ppo", "--env", "reach_site", "-n", "64", "-f", str(tmp_path), "-params", "normalize:true"]
    assert train_main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "never normalised" in err[0]
    assert not any(tmp_path.iterdir())


@pytest.fixture(scope="module")
def normalised_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A tiny PPO run with normalize: true, a checkpoint at 128 steps, evaluations at 128 and 256."""
    folder = tmp_path_factory.mktemp("logs")
    args = ["--algo", "ppo", "--env", TASK, "-n", "256", "-f", str(folder), "--seed", "4", "--verbose", "0"]
    args += ["--eval-freq", "128", "--eval-episodes", "1", "--save-freq", "128", "--num-threads", "1"]
    assert train_main([*args, "-params", "normalize:true", *TINY]) == 0
    return folder / "ppo" / f"{TASK}_1"


def _stats(path: Path) -> Any:
    with path.open("rb") as handle:
        return pickle.load(handle)


def test_a_normalised_run_writes_rl_zoos_files(normalised_run: Path) -> None:
    params = normalised_run / TASK
    final = _stats(params / "vecnormalize.pkl")
    best = _stats(params / "vecnormalize_best.pkl")
    assert final.obs_rms.count > best.obs_rms.count or final.obs_rms.count == best.obs_rms.count
    assert (normalised_run / "rl_model_vecnormalize_128_steps.pkl").is_file()
    config = yaml.safe_load((params / "config.yml").read_text())
    assert config["normalize"] is True
    # The monitor keeps the env's raw rewards (each in [0, 1] per control step, two per agent step).
    rows = (normalised_run / "0.monitor.csv").read_text().splitlines()[2:]
    assert rows and all(0.0 <= float(row.split(",")[0]) <= 250.0 for row in rows)


def test_each_model_finds_its_own_statistics(normalised_run: Path) -> None:
    logs = normalised_run.parent.parent
    final = agents.from_run_folder("ppo", TASK, logs)
    assert final.stats == normalised_run / TASK / "vecnormalize.pkl"
    best = agents.from_run_folder("ppo", TASK, logs, load_best=True)
    assert best.stats == normalised_run / TASK / "vecnormalize_best.pkl"
    ckpt = agents.from_run_folder("ppo", TASK, logs, load_checkpoint=128)
    assert ckpt.stats == normalised_run / "rl_model_vecnormalize_128_steps.pkl"


def test_evaluation_plays_with_the_frozen_statistics(normalised_run: Path) -> None:
    source = agents.from_run_folder("ppo", TASK, normalised_run.parent.parent)
    result = evaluation.evaluate(source, 2, seed=7)
    assert evaluation.evaluate(source, 2, seed=7).stats == result.stats
    stats = agents.load_stats(source)
    assert stats.training is False and stats.norm_reward is False
    # Without the statistics the same model plays other actions: they are really used.
    raw = agents.AgentSource(**{**source.__dict__, "stats": None})
    model = agents.load_model(source)
    env = agents.make_env(source, source.env_kwargs)
    obs, _ = env.reset(seed=7)
    with_stats = model.predict(stats.normalize_obs(obs), deterministic=True)[0]
    without = model.predict(obs, deterministic=True)[0]
    assert not np.allclose(with_stats, without)
    assert raw.stats is None


def test_missing_statistics_are_a_one_line_error(normalised_run: Path, tmp_path: Path, capsys: Any) -> None:
    copy = tmp_path / "ppo" / f"{TASK}_1"
    shutil.copytree(normalised_run, copy)
    (copy / TASK / "vecnormalize.pkl").unlink()
    code = evaluate.main(["--algo", "ppo", "--env", TASK, "-f", str(tmp_path), "-n", "1"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "vecnormalize.pkl' is missing" in err[0]


def test_hub_folder_carries_vec_normalize_and_loads_back(normalised_run: Path, tmp_path: Path) -> None:
    source = agents.from_run_folder("ppo", TASK, normalised_run.parent.parent)
    out = hub.write_hub_folder(source, "me/ppo-reach", tmp_path / "hub", n_eval_episodes=2, video_length=0)
    assert (out / "vec_normalize.pkl").read_bytes() == (normalised_run / TASK / "vecnormalize.pkl").read_bytes()
    published = agents.from_model_file(out / f"ppo-{TASK}.zip")
    assert published.stats == out / "vec_normalize.pkl"
    assert evaluation.evaluate(published, 2, seed=7).stats == evaluation.evaluate(source, 2, seed=7).stats
    (out / "vec_normalize.pkl").unlink()
    with pytest.raises(ConfigError, match=r"vec_normalize\.pkl' is missing"):
        evaluation.evaluate(agents.from_model_file(out / f"ppo-{TASK}.zip"), 1)


def test_continuing_loads_the_statistics_and_refuses_a_run_without_them(normalised_run: Path, tmp_path: Path) -> None:
    model = normalised_run / f"{TASK}.zip"
    args = ["--algo", "ppo", "--env", TASK, "-n", "64", "-f", str(tmp_path), "--seed", "5", "--verbose", "0"]
    args += ["--eval-freq", "-1", "-i", str(model)]
    assert train_main([*args, "-params", "normalize:true", *TINY]) == 0
    continued = _stats(tmp_path / "ppo" / f"{TASK}_1" / TASK / "vecnormalize.pkl")
    assert continued.obs_rms.count > _stats(normalised_run / TASK / "vecnormalize.pkl").obs_rms.count
    assert train_main([*args, "-params", "normalize:false", *TINY]) == 2  # the run normalised, these settings do not


def test_rl_zoos_own_loader_plays_a_normalised_run(normalised_run: Path) -> None:
    # rl-zoo's enjoy path: get_saved_hyperparams reads <run>/<task>/config.yml, create_test_env
    # wraps the env in the saved VecNormalize; the first episode must be ours, action for action.
    from rl_zoo3.utils import create_test_env, get_saved_hyperparams
    from stable_baselines3 import PPO

    params = normalised_run / TASK
    hyperparams, stats_path = get_saved_hyperparams(str(params), norm_reward=False, test_mode=True)
    assert stats_path == str(params) and hyperparams["normalize"] is True
    config = yaml.safe_load((params / "config.yml").read_text())
    env = create_test_env(
        wrappers.resolve_task(TASK).gym_id,
        n_envs=1,
        stats_path=stats_path,
        seed=11,
        should_render=False,
        hyperparams=hyperparams,
        env_kwargs=config["env_kwargs"],
    )
    model = PPO.load(normalised_run / f"{TASK}.zip", env=env)
    obs, total, done = env.reset(), 0.0, False
    while not done:
        action, _ = model.predict(obs, deterministic=True)
        obs, _reward, dones, infos = env.step(action)
        done = bool(dones[0])
        total += float(infos[0]["episode"]["r"]) if done else 0.0
    env.close()
    ours = evaluation.evaluate(agents.from_run_folder("ppo", TASK, normalised_run.parent.parent), 1, seed=11)
    assert total == pytest.approx(ours.stats.returns[0], abs=1e-4)


def test_statistics_beside_a_model_are_never_silently_dropped(
    normalised_run: Path, tmp_path: Path, capsys: Any
) -> None:
    # Issue 42.2: a config saying normalize: false beside the statistics is a contradiction.
    copy = tmp_path / "ppo" / f"{TASK}_1"
    shutil.copytree(normalised_run, copy)
    config = copy / TASK / "config.yml"
    data = yaml.safe_load(config.read_text())
    config.write_text(yaml.safe_dump({**data, "normalize": False}))
    assert evaluate.main(["--algo", "ppo", "--env", TASK, "-f", str(tmp_path), "-n", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "says normalize: False, but" in err[0] and "vecnormalize.pkl' sits beside" in err[0]
    # No config at all: the statistics beside the model are used, with a note (as a normalised run plays).
    config.unlink()
    source = agents.from_run_folder("ppo", TASK, tmp_path)
    assert source.stats == copy / TASK / "vecnormalize.pkl"
    assert "using" in capsys.readouterr().err
    reference = agents.from_run_folder("ppo", TASK, normalised_run.parent.parent)
    assert evaluation.evaluate(source, 1, seed=7).stats == evaluation.evaluate(reference, 1, seed=7).stats


def test_statistics_of_another_shape_are_refused_naming_both(
    normalised_run: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from types import SimpleNamespace

    source = agents.from_run_folder("ppo", TASK, normalised_run.parent.parent)
    real = agents.load_stats(source)
    # Another task's statistics: three more observation entries than this model takes.
    other = SimpleNamespace(obs_rms=SimpleNamespace(mean=np.zeros(real.obs_rms.mean.shape[0] + 3)))
    monkeypatch.setattr(evaluation, "load_stats", lambda _source: other)
    with pytest.raises(ConfigError, match=r"normalises observations of shape \(\d+,\), but .* takes \(\d+,\)"):
        evaluation.evaluate(source, 1)


def test_continuing_with_other_normalize_kwargs_applies_them(normalised_run: Path, tmp_path: Path) -> None:
    # Issue 42: config.yml recorded the new kwargs while the loaded statistics kept the old ones.
    model = normalised_run / f"{TASK}.zip"
    args = ["--algo", "ppo", "--env", TASK, "-n", "64", "-f", str(tmp_path), "--seed", "5", "--verbose", "0"]
    args += ["--eval-freq", "-1", "-i", str(model)]
    assert train_main([*args, "-params", "normalize:{clip_obs: 3.0, epsilon: 0.001}", *TINY]) == 0
    continued = _stats(tmp_path / "ppo" / f"{TASK}_1" / TASK / "vecnormalize.pkl")
    assert (continued.clip_obs, continued.epsilon) == (3.0, 0.001)
    assert _stats(normalised_run / TASK / "vecnormalize.pkl").clip_obs == 10.0
    config = yaml.safe_load((tmp_path / "ppo" / f"{TASK}_1" / TASK / "config.yml").read_text())
    assert "clip_obs: 3.0" in str(config["normalize"]) or config["normalize"]["clip_obs"] == 3.0


def test_every_statistics_file_of_a_run_names_its_task(normalised_run: Path) -> None:
    # Issue 42.2: the task travels inside the pickle, so the hub's copy and the checkpoints say it too.
    for path in (
        normalised_run / TASK / "vecnormalize.pkl",
        normalised_run / TASK / "vecnormalize_best.pkl",
        normalised_run / "rl_model_vecnormalize_128_steps.pkl",
    ):
        assert getattr(_stats(path), TASK_ATTR) == TASK, path


def _copy_with_foreign_statistics(normalised_run: Path, tmp_path: Path) -> tuple[Path, Any]:
    """A copy of the run under ``tmp_path`` whose statistics say they were gathered on reach_duplo_features."""
    copy = tmp_path / "ppo" / f"{TASK}_1"
    shutil.copytree(normalised_run, copy)
    stats_file = copy / TASK / "vecnormalize.pkl"
    foreign = _stats(stats_file)
    setattr(foreign, TASK_ATTR, "reach_duplo_features")
    # SB3 pickles VecNormalize only with an env attached (set_venv), as a training run saves it.
    foreign.set_venv(DummyVecEnv([lambda: wrappers.make_env(TASK)]))
    foreign.save(str(stats_file))
    return copy, foreign


def test_same_shaped_statistics_of_another_task_are_refused(
    normalised_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The shape check cannot see them (same observation vector length): the task in the file can.
    copy, foreign = _copy_with_foreign_statistics(normalised_run, tmp_path)
    stats_file = copy / TASK / "vecnormalize.pkl"
    code = evaluate.main(["--algo", "ppo", "--env", TASK, "-f", str(tmp_path), "-n", "1"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert "statistics of reach_duplo_features" in err[0] and f"plays {TASK}" in err[0]
    # Continuing training from it (-i) is refused the same way, before a step is taken.
    args = ["--algo", "ppo", "--env", TASK, "-n", "64", "-f", str(tmp_path / "more"), "--seed", "1"]
    args += [
        "-i",
        str(copy / f"{TASK}.zip"),
        "--verbose",
        "0",
        "--num-threads",
        "1",
        "-params",
        "normalize:true",
        *TINY,
    ]
    assert train_main(args) == 2
    assert "statistics of reach_duplo_features" in capsys.readouterr().err
    # Untagged statistics (rl-zoo's own, or older files) are still checked by shape alone.
    delattr(foreign, TASK_ATTR)
    foreign.save(str(stats_file))
    assert evaluate.main(["--algo", "ppo", "--env", TASK, "-f", str(tmp_path), "-n", "1"]) == 0


def test_rl_zoo_tools_refuse_statistics_of_another_run(
    normalised_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Issue 42: rl-zoo's enjoy loads <run>/<task>/vecnormalize.pkl whatever it holds: another
    # task's same-shaped statistics silently, another shape with a traceback from inside SB3.
    import gymnasium as gym
    from stable_baselines3.common.vec_env import VecNormalize

    copy, _ = _copy_with_foreign_statistics(normalised_run, tmp_path)
    stats_file = copy / TASK / "vecnormalize.pkl"
    enjoy = ["enjoy", "--algo", "ppo", "--env", TASK, "-f", str(tmp_path), "-n", "1", "--no-render"]
    for tool in (enjoy, ["record_video", *enjoy[1:7], "-n", "2", "-o", str(tmp_path / "video")]):
        assert zoo.main(tool) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "statistics of reach_duplo_features" in err[0] and f"plays {TASK}" in err[0], err
    assert not (tmp_path / "video").exists()
    # Another observation shape (a 3-dim pendulum's statistics): one line, not SB3's ValueError.
    VecNormalize(DummyVecEnv([lambda: gym.make("Pendulum-v1")])).save(str(stats_file))
    assert zoo.main(enjoy) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "normalises observations of shape (3,), but" in err[0], err


def test_rl_zoo_push_to_hub_fails_in_one_line_or_runs() -> None:
    # rl-zoo3 2.9's push_to_hub imports a name huggingface_sb3 3.0 renamed: a traceback before
    # any flag is read. harness.zoo names the import error and this project's own upload instead.
    import importlib

    try:
        importlib.import_module("rl_zoo3.push_to_hub")
    except ImportError:
        with pytest.raises(ConfigError, match=r"rl-zoo's push_to_hub cannot be imported .* harness\.push_to_hub"):
            zoo.check_importable("push_to_hub")
    else:
        zoo.check_importable("push_to_hub")
