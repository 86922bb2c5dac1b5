"""Contracts with the private members of rl-zoo3, SB3 and huggingface_sb3 that the harness uses.

The harness overrides or calls members that are not public API (``ExperimentManager``'s
``_preprocess_hyperparams``, ``BaseAlgorithm._wrap_env``, SB3's ``_last_obs`` ...). A version
bump may change them without notice; these tests pin the signatures and the behaviour we rely
on, so a bump fails here first, with a message naming the member, instead of somewhere deep in
a training run. Each check says where the harness uses the member.
"""

from __future__ import annotations

import argparse
import inspect
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from huggingface_sb3 import EnvironmentName
from rl_zoo3.exp_manager import ExperimentManager
from rl_zoo3.utils import get_latest_run_id
from stable_baselines3 import TD3
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv


def _broken(member: str, used_in: str, detail: str) -> None:
    pytest.fail(f"upstream contract broken: {member} (used by {used_in}): {detail}", pytrace=False)


def _check_params(func: Callable[..., Any] | None, member: str, used_in: str, expected: list[str]) -> None:
    if func is None:
        _broken(member, used_in, "member no longer exists")
        return
    found = list(inspect.signature(func).parameters)
    if found != expected:
        _broken(member, used_in, f"parameters are now {found}, expected {expected}")


#: (owner, member, parameters, where the harness relies on it).
SIGNATURES: list[tuple[type, str, list[str], str]] = [
    (ExperimentManager, "__init__", [], "harness/run/experiment.py Experiment.__init__ (keyword arguments below)"),
    (ExperimentManager, "read_hyperparameters", ["self"], "harness/run/experiment.py (override)"),
    (
        ExperimentManager,
        "_preprocess_hyperparams",
        ["self", "hyperparams"],
        "harness/run/experiment.py (override), harness/tuning/tuner.py",
    ),
    (
        ExperimentManager,
        "_preprocess_action_noise",
        ["self", "hyperparams", "saved_hyperparams", "env"],
        "harness/tuning/tuner.py",
    ),
    (
        ExperimentManager,
        "create_envs",
        ["self", "n_envs", "eval_env", "no_log"],
        "harness/run/experiment.py (override)",
    ),
    (ExperimentManager, "learn", ["self", "model"], "harness/run/experiment.py (override)"),
    (ExperimentManager, "_save_config", ["self", "saved_hyperparams"], "harness/run/experiment.py (override)"),
    (ExperimentManager, "setup_experiment", ["self"], "harness/train.py"),
    (ExperimentManager, "save_trained_model", ["self", "model"], "harness/train.py"),
    (BaseAlgorithm, "_wrap_env", ["env", "verbose", "monitor_wrapper"], "harness/agents/loading.py check_spaces"),
    (
        BaseAlgorithm,
        "_update_current_progress_remaining",
        ["self", "num_timesteps", "total_timesteps"],
        "harness/tuning/tuner.py (schedules over the whole trial budget)",
    ),
    (OffPolicyAlgorithm, "_setup_model", ["self"], "drqv2/drqv2.py (override)"),
]


@pytest.mark.parametrize(
    ("owner", "name", "params", "used_in"), SIGNATURES, ids=[f"{o.__name__}.{n}" for o, n, _, _ in SIGNATURES]
)
def test_signature(owner: type, name: str, params: list[str], used_in: str) -> None:
    member = f"{owner.__module__}.{owner.__qualname__}.{name}"
    if name == "__init__":
        # Experiment passes these by keyword; the rest it leaves at rl-zoo's defaults.
        found = set(inspect.signature(owner.__init__).parameters)
        needed = {"args", "algo", "env_id", "log_folder", "tensorboard_log", "n_timesteps", "eval_freq"}
        needed |= {"n_eval_episodes", "save_freq", "env_kwargs", "eval_env_kwargs", "trained_agent", "seed"}
        needed |= {"log_interval", "save_replay_buffer", "verbose", "n_eval_envs", "device", "show_progress"}
        if not needed <= found:
            _broken(member, used_in, f"keyword arguments {sorted(needed - found)} are gone")
        return
    _check_params(getattr(owner, name, None), member, used_in, params)


@pytest.fixture
def manager(tmp_path: Path) -> ExperimentManager:
    """A plain rl-zoo ExperimentManager on a gymnasium classic-control task."""
    return ExperimentManager(
        argparse.Namespace(), "td3", "Pendulum-v1", str(tmp_path / "logs"), n_timesteps=10, verbose=0
    )


def test_experiment_manager_attributes(manager: ExperimentManager) -> None:
    # harness/run/experiment.py and harness/tuning/tuner.py read or reassign these instance attributes.
    used = ["env_wrapper", "vec_env_wrapper", "seed", "monitor_kwargs", "continue_training", "log_interval"]
    used += ["callbacks", "trained_agent", "env_kwargs", "eval_env_kwargs", "n_timesteps", "log_path", "n_envs"]
    used += ["tensorboard_log", "device", "verbose", "save_path", "params_path", "env_name", "args", "algo"]
    missing = [name for name in used if not hasattr(manager, name)]
    if missing:
        _broken("rl_zoo3.exp_manager.ExperimentManager attributes", "harness/run/experiment.py", f"missing {missing}")


def test_preprocess_hyperparams_behaviour(manager: ExperimentManager) -> None:
    member, used_in = (
        "rl_zoo3.exp_manager.ExperimentManager._preprocess_hyperparams",
        "harness/run/experiment.py, harness/tuning/tuner.py",
    )
    result: Any = manager._preprocess_hyperparams(
        {"policy": "MlpPolicy", "n_timesteps": 10, "train_freq": [1, "episode"], "learning_rate": "lin_0.001"}
    )
    if not (isinstance(result, tuple) and len(result) == 4):
        _broken(member, used_in, f"returns {type(result).__name__}, expected (hyperparams, wrapper, callbacks, vec)")
    hyperparams, env_wrapper, callbacks, vec_env_wrapper = result
    if (env_wrapper, callbacks, vec_env_wrapper) != (None, [], None):
        _broken(member, used_in, f"no wrapper keys gave {(env_wrapper, callbacks, vec_env_wrapper)}")
    if hyperparams.get("train_freq") != (1, "episode"):
        _broken(member, used_in, "train_freq lists are no longer made tuples")
    if not callable(hyperparams.get("learning_rate")):
        _broken(member, used_in, "'lin_' schedule strings are no longer turned into schedules")


def test_preprocess_hyperparams_still_evals_strings() -> None:
    # rl-zoo eval()s string policy_kwargs; the harness must hand it mappings only (no eval()).
    source = inspect.getsource(ExperimentManager._preprocess_hyperparams)
    if "eval(" not in source:
        pytest.skip(
            "rl-zoo no longer eval()s policy_kwargs strings; harness.config.entries.materialize may be simplified"
        )
    from harness.config.entries import materialize

    out = materialize({"policy_kwargs": {"net_arch": [64, 64]}})
    assert not isinstance(out["policy_kwargs"], str)


def test_preprocess_action_noise_behaviour(manager: ExperimentManager) -> None:
    member = "rl_zoo3.exp_manager.ExperimentManager._preprocess_action_noise"
    env = manager.create_envs(1, no_log=True)
    try:
        out = manager._preprocess_action_noise({"noise_type": "normal", "noise_std": 0.2}, {}, env)
    finally:
        env.close()
    noise = out.get("action_noise")
    if not isinstance(noise, NormalActionNoise) or "noise_type" in out or "noise_std" in out:
        _broken(member, "harness/tuning/tuner.py", f"returned {out}, expected action_noise and no noise_* keys")


def test_wrap_env_behaviour() -> None:
    env = gym.make("Pendulum-v1")
    wrapped = BaseAlgorithm._wrap_env(env, verbose=0, monitor_wrapper=False)
    if not isinstance(wrapped, VecEnv) or wrapped.observation_space != env.observation_space:
        _broken("stable_baselines3.BaseAlgorithm._wrap_env", "harness/agents/loading.py", f"returned {wrapped!r}")
    wrapped.close()


def test_environment_name_gym_id() -> None:
    # harness/run/experiment.py TaskName sets _gym_id on a str subclass to spell folders by task name.
    name = EnvironmentName("rmbench/reach_site-v0")
    if getattr(name, "_gym_id", None) != "rmbench/reach_site-v0" or name.gym_id != name._gym_id:
        _broken("huggingface_sb3.EnvironmentName._gym_id", "harness/run/experiment.py TaskName", "attribute changed")
    from harness.run.experiment import TaskName
    from wrappers.registry import resolve_task

    task = resolve_task("reach_site_features")
    short = TaskName(task)
    assert str(short) == "reach_site_features"
    assert short.gym_id == task.gym_id


def test_latest_run_id(tmp_path: Path) -> None:
    (tmp_path / "reach_site_features_3").mkdir()
    (tmp_path / "reach_site_features_12").mkdir()
    found = get_latest_run_id(str(tmp_path), EnvironmentName("reach_site_features"))
    if found != 12:
        _broken("rl_zoo3.utils.get_latest_run_id", "harness/run/experiment.py", f"returned {found}, expected 12")


def test_sb3_learning_state_attributes() -> None:
    # harness/run/resume.py checkpoints and restores these; harness/tuning/tuner.py reads _logger;
    # drqv2/drqv2.py counts _n_updates and passes _vec_normalize_env to the buffer.
    env = DummyVecEnv([lambda: gym.make("Pendulum-v1")])
    model = TD3("MlpPolicy", env, learning_starts=5, train_freq=1, gradient_steps=1, policy_kwargs={"net_arch": [8]})
    model.learn(10)
    for name in ["_last_obs", "_last_episode_starts", "_last_original_obs", "_episode_num", "_logger"]:
        if not hasattr(model, name):
            _broken(
                f"stable_baselines3 OffPolicyAlgorithm.{name}", "harness/run/resume.py, tuning.py", "attribute gone"
            )
    assert isinstance(model._last_obs, np.ndarray)
    starts = model._last_episode_starts
    assert starts is not None
    assert starts.shape == (1,)
    for name in ["_n_updates", "_vec_normalize_env"]:
        if not hasattr(model, name):
            _broken(f"stable_baselines3 OffPolicyAlgorithm.{name}", "drqv2/drqv2.py", "attribute gone")
    if not isinstance(getattr(model._logger, "name_to_value", None), dict):
        _broken("stable_baselines3 Logger.name_to_value", "harness/tuning/tuner.py non_finite", "no longer a dict")
    env.close()


def test_update_progress_remaining_behaviour() -> None:
    env = DummyVecEnv([lambda: gym.make("Pendulum-v1")])
    model = TD3("MlpPolicy", env, policy_kwargs={"net_arch": [8]})
    model._update_current_progress_remaining(25, 100)
    if model._current_progress_remaining != pytest.approx(0.75):
        _broken(
            "stable_baselines3 BaseAlgorithm._update_current_progress_remaining",
            "harness/tuning/tuner.py",
            f"progress after 25 of 100 steps is {model._current_progress_remaining}, expected 0.75",
        )
    env.close()


def test_a_changed_signature_names_the_member() -> None:
    # The checks above must be able to fail, and say which member moved.
    def moved(self: object, hyperparams: dict[str, Any], extra: int) -> None:
        del self, hyperparams, extra

    with pytest.raises(pytest.fail.Exception, match=r"upstream contract broken: pkg\.Cls\._m .*\['self', 'hyp"):
        _check_params(moved, "pkg.Cls._m", "somewhere", ["self", "hyperparams"])
