"""Integration tests on real dm_control: every task, seeding, the render-once identity.

Pixel tasks that only need to be *valid* run at the ``fast`` render quality to keep the suite
short on CPU; anything about pixel values runs at ``default``.
"""

from __future__ import annotations

import subprocess
import sys
import warnings
from collections.abc import Iterator
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env
from stable_baselines3.common.preprocessing import is_image_space

import wrappers
from wrappers import TASKS, Modality

ALL_TASKS = sorted(TASKS)
VISION_TASKS = [name for name in ALL_TASKS if TASKS[name].modality is Modality.VISION]
#: Pixel tasks that gymnasium's checker runs on too. It resets each env about ten times, at about
#: a second a reset with rendering, and what it checks beyond SB3's checker (reset seeding and
#: determinism) is the task's, which each task's ``_features`` variant checks and ``test_seeding``
#: checks with pixels; the camera wrapper is one for every task, checked on these two.
GYM_CHECKED_VISION_TASKS = ("reach_site", "stack_3_bricks")

# gymnasium's checker says the first of any wrapped env (our wrapper stack *is* the env), and
# the other two of unbounded state vectors (joint velocities, positions are unbounded).
_EXPECTED_WARNINGS = (
    "is different from the unwrapped version",
    "minimum value is -infinity",
    "maximum value is infinity",
)


@pytest.fixture
def make() -> Iterator[Any]:
    """Build envs through gym.make and close them after the test."""
    built: list[gym.Env[Any, Any]] = []

    def _make(name: str, **kwargs: Any) -> gym.Env[Any, Any]:
        env = gym.make(TASKS[name].gym_id, disable_env_checker=True, **kwargs)
        built.append(env)
        return env

    yield _make
    for env in built:
        env.close()


def _rollout(env: gym.Env[Any, Any], seed: int, steps: int) -> tuple[list[Any], list[float]]:
    """Reset with ``seed`` and take ``steps`` random actions; return observations and rewards."""
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    observations, rewards = [obs], []
    for _ in range(steps):
        action = rng.uniform(-1, 1, env.action_space.shape).astype(np.float32)
        obs, reward, _, _, _ = env.step(action)
        observations.append(obs)
        rewards.append(float(reward))
    return observations, rewards


def _equal(a: Any, b: Any) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    return bool(np.array_equal(a, b))


def test_the_gym_checked_pixel_tasks_are_pixel_tasks() -> None:
    assert set(GYM_CHECKED_VISION_TASKS) <= set(VISION_TASKS)


@pytest.mark.slow
@pytest.mark.parametrize("name", ALL_TASKS)
def test_task_builds_passes_checkers_and_steps(name: str, make: Any) -> None:
    k = 2
    env = make(name, action_repeat=k, render_quality="fast")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if TASKS[name].modality is not Modality.VISION or name in GYM_CHECKED_VISION_TASKS:
            gym_check_env(env, skip_render_check=True)
        sb3_check_env(env, warn=True)
    # A ResourceWarning is the garbage collector closing some other object (another test's database
    # connection, say) while the checkers run: not a warning about this env.
    unexpected = [
        str(w.message)
        for w in caught
        if not issubclass(w.category, ResourceWarning) and not any(e in str(w.message) for e in _EXPECTED_WARNINGS)
    ]
    assert unexpected == []
    if TASKS[name].modality is Modality.VISION:
        assert env.observation_space.shape == (84, 84, 3)
        assert is_image_space(env.observation_space)
    else:
        assert env.observation_space.dtype == np.float32 and len(env.observation_space.shape) == 1
    assert env.action_space == gym.spaces.Box(-1, 1, (9,), np.float32)
    observations, reward_list = _rollout(env, seed=1, steps=4)
    for obs in observations:
        assert env.observation_space.contains(obs)
    rewards = np.array(reward_list)
    assert np.all(np.isfinite(rewards)) and np.all((rewards >= 0) & (rewards <= k))


@pytest.mark.slow
@pytest.mark.parametrize("name", ALL_TASKS)
def test_seeding(name: str, make: Any) -> None:
    kwargs: dict[str, Any] = {"render_quality": "fast"}
    if TASKS[name].modality is Modality.VISION:
        kwargs["observation"] = "pixels_proprio"
    a, b, c = make(name, **kwargs), make(name, **kwargs), make(name, **kwargs)
    (obs_a, rew_a), (obs_b, rew_b) = _rollout(a, 3, 5), _rollout(b, 3, 5)
    assert all(_equal(x, y) for x, y in zip(obs_a, obs_b, strict=True))
    assert rew_a == rew_b
    other = _rollout(c, 4, 5)[0]
    assert not _equal(obs_a[0], other[0]), "a different seed should start differently"


_HASH_SCRIPT = """
import hashlib, sys, numpy as np, wrappers
env = wrappers.make_env(sys.argv[1], render_quality="fast")
obs, _ = env.reset(seed=5)
digest = hashlib.sha256(obs.tobytes())
for _ in range(3):
    obs, reward, *_ = env.step(np.full(9, 0.3, np.float32))
    digest.update(obs.tobytes()); digest.update(repr(reward).encode())
print(digest.hexdigest())
"""


@pytest.mark.slow
def test_seeding_holds_across_processes() -> None:
    # reassemble_5_bricks_random_order is the task shimmy marks nondeterministic (registry.py).
    digests = {
        subprocess.run(
            [sys.executable, "-c", _HASH_SCRIPT, "reassemble_5_bricks_random_order"],
            env={"PYTHONHASHSEED": str(hash_seed), "PATH": "/usr/bin:/bin"},
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        for hash_seed in (1, 2)
    }
    assert len(digests) == 1


@pytest.mark.parametrize("task", ["reach_site", "lift_brick"])
def test_action_repeat_renders_once_and_matches_rendering_every_step(
    task: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    from dm_control import manipulation
    from dm_control.mujoco import engine

    renders = {"n": 0}
    original = engine.Physics.render

    def counting_render(self: Any, *args: Any, **kwargs: Any) -> Any:
        renders["n"] += 1
        return original(self, *args, **kwargs)

    monkeypatch.setattr(engine.Physics, "render", counting_render)
    k, steps, seed = 2, 4, 11
    ours = wrappers.make_env(task, action_repeat=k)
    ours_obs, _ = ours.reset(seed=seed)
    renders["n"] = 0
    # dm_control's own env, camera observable on: it renders at every control step.
    stock = manipulation.load(TASKS[task].dm_control_name, seed=seed)
    timestep = stock.reset()
    assert np.array_equal(ours_obs, timestep.observation[wrappers.CAMERA][0])
    low, high = stock.action_spec().minimum, stock.action_spec().maximum
    rng = np.random.default_rng(0)
    for _ in range(steps):
        action = rng.uniform(-1, 1, 9).astype(np.float32)
        before = renders["n"]
        ours_obs, ours_reward, *_ = ours.step(action)
        assert renders["n"] - before == 1, "action repeat must render once per agent step"
        native = low + (action.astype(np.float64) + 1) * 0.5 * (high - low)
        stock_reward = 0.0
        for _ in range(k):
            timestep = stock.step(native)
            stock_reward += timestep.reward
        assert np.array_equal(ours_obs, timestep.observation[wrappers.CAMERA][0])
        assert ours_reward == pytest.approx(stock_reward, rel=0, abs=1e-12)
    ours.close()
    stock.close()


def test_time_limit_is_a_truncation() -> None:
    env = wrappers.make_env("reach_site_features", action_repeat=2)
    env.reset(seed=0)
    steps, terminated, truncated = 0, False, False
    while not (terminated or truncated):
        _, _, terminated, truncated, _ = env.step(np.zeros(9, np.float32))
        steps += 1
    assert (steps, terminated, truncated) == (125, False, True)


def test_rgb_array_render_is_larger() -> None:
    env = wrappers.make_env("reach_site", render_mode="rgb_array", render_size=(120, 160))
    env.reset(seed=0)
    frame = env.render()
    assert isinstance(frame, np.ndarray)
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8 and frame.std() > 0
    env.close()


def test_fast_quality_changes_pixels_and_is_recorded() -> None:
    default = wrappers.make_env("reach_site")
    fast = wrappers.make_env("reach_site", render_quality="fast")
    a, _ = default.reset(seed=2)
    b, _ = fast.reset(seed=2)
    assert a.shape == b.shape and not np.array_equal(a, b)
    assert np.abs(a.astype(int) - b.astype(int)).mean() < 5, "same scene, cheaper rendering"
    assert fast.get_wrapper_attr("settings").as_dict()["render_quality"] == "fast"
    assert default.get_wrapper_attr("settings").as_dict()["render_quality"] == "default"


def test_frame_stack_on_real_task() -> None:
    env = wrappers.make_env("reach_site", frame_stack=3, action_repeat=2, render_quality="fast")
    obs, _ = env.reset(seed=0)
    assert obs.shape == (84, 84, 9)
    assert np.array_equal(obs[..., :3], obs[..., 6:])
    obs, *_ = env.step(np.ones(9, np.float32))
    assert obs.shape == (84, 84, 9) and np.array_equal(obs[..., :3], obs[..., 3:6])


def test_features_adapter_matches_shimmy_on_the_same_dm_env() -> None:
    # shimmy's DmControlCompatibilityV0 is an independent dm_env -> gymnasium conversion: on the
    # same seed and native actions, our features stack must give the same vectors, rewards and end.
    from dm_control import manipulation
    from shimmy import DmControlCompatibilityV0

    task, seed = TASKS["reach_site_features"], 5
    ours = wrappers.make_env(task.name)
    dm_env = manipulation.load(task.dm_control_name, seed=seed)
    reference = DmControlCompatibilityV0(dm_env)
    # The flat vector follows the dm_env's spec order (gymnasium's Dict space sorts its keys).
    keys = list(dm_env.observation_spec())
    low, high = reference.action_space.low.astype(np.float64), reference.action_space.high.astype(np.float64)

    def flat(obs: dict[str, Any]) -> np.ndarray:
        return np.concatenate([np.asarray(obs[key], dtype=np.float32).ravel() for key in keys])

    ours_obs, _ = ours.reset(seed=seed)
    reference_obs, _ = reference.reset()
    assert np.array_equal(ours_obs, flat(reference_obs))
    rng = np.random.default_rng(0)
    steps, done = 0, False
    while not done:
        action = rng.uniform(-1, 1, ours.action_space.shape).astype(np.float32)
        ours_obs, ours_reward, terminated, truncated, _ = ours.step(action)
        native = low + (action.astype(np.float64) + 1) * 0.5 * (high - low)
        reference_obs, reference_reward, ref_terminated, ref_truncated, _ = reference.step(native)
        assert np.array_equal(ours_obs, flat(reference_obs)), f"step {steps}"
        assert float(ours_reward) == float(reference_reward), f"step {steps}"
        assert (terminated, truncated) == (ref_terminated, ref_truncated), f"step {steps}"
        steps, done = steps + 1, terminated or truncated
    assert steps > 1
    ours.close()
    reference.close()


def test_a_diverged_simulation_ends_the_episode_instead_of_the_run() -> None:
    # A long PPO run on reach_duplo_features died at 946k agent steps on mjWARN_BADQACC; a
    # huge velocity reproduces dm_control's PhysicsError on the next step.
    from wrappers.errors import PhysicsDivergenceWarning

    env = wrappers.make_env("reach_site_features", action_repeat=2)
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape or (), dtype=env.action_space.dtype)
    env.step(zero)
    env.unwrapped.inner_env.physics.data.qvel[:] = 1e30
    with pytest.warns(PhysicsDivergenceWarning, match="Physics state is invalid"):
        _, reward, terminated, truncated, info = env.step(zero)
    assert (reward, terminated, truncated) == (0.0, True, False) and "mjWARN" in info["physics_error"]
    assert env.unwrapped.divergences == 1
    env.reset()
    assert env.step(zero)[2:4] == (False, False)
    env.close()


def test_dm_controls_ik_retry_warning_is_silenced_and_nothing_else(caplog: pytest.LogCaptureFixture) -> None:
    # Issue 41: "WARNING:absl:Failed to converge after 99 steps" in every command. Seed 1000031
    # (an evaluation seed: training seed 31 + 1e6) makes reach_site's initializer retry its
    # inverse kinematics once; a filter placed before ours sees the record, no handler does.
    import logging

    from absl import logging as absl_logging

    from wrappers.factory import IK_NOT_CONVERGED, QuietIKRetries

    seen: list[str] = []

    class Spy(logging.Filter):
        def filter(self, record: logging.LogRecord) -> bool:
            seen.append(str(record.msg))
            return True

    env = wrappers.make_env("reach_site_features")
    logger = logging.getLogger("absl")
    assert sum(isinstance(f, QuietIKRetries) for f in logger.filters) == 1
    spy = Spy()
    logger.filters.insert(0, spy)
    try:
        with caplog.at_level(logging.WARNING):
            env.reset(seed=1_000_031)
            absl_logging.warning("another absl warning")
    finally:
        logger.removeFilter(spy)
        env.close()
    assert IK_NOT_CONVERGED in seen
    assert [r.getMessage() for r in caplog.records if r.name == "absl"] == ["another absl warning"]
