"""Unit tests of the adapter and wrappers on a fake dm_env (no MuJoCo, milliseconds each)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from gymnasium import spaces
from gymnasium.error import ResetNeeded

import wrappers  # noqa: F401  (import order: wrappers before anything touching dm_control)
from tests.fake_dm_env import HEIGHT, HIGH, LOW, WIDTH, FakeDmEnv
from wrappers.dm_env_adapter import DmEnvAdapter, LazyObservation
from wrappers.errors import EnvConfigError
from wrappers.observations import FlatFeaturesObservation, PixelObservation, PixelsProprioObservation
from wrappers.transforms import ActionRepeat, FrameStack, ScaleAction


class Factory:
    """Builds fake envs and remembers the seeds it was asked for."""

    def __init__(self, **kwargs: Any) -> None:
        self.kwargs = kwargs
        self.seeds: list[int | None] = []
        self.envs: list[FakeDmEnv] = []

    def __call__(self, seed: int | None) -> FakeDmEnv:
        self.seeds.append(seed)
        self.envs.append(FakeDmEnv(seed, **self.kwargs))
        return self.envs[-1]


class CountingRender:
    """A lazy 'camera' that renders the step count and counts its renders."""

    def __init__(self) -> None:
        self.calls = 0

    def __call__(self, env: Any) -> np.ndarray:
        self.calls += 1
        return np.full((HEIGHT, WIDTH, 3), env.step_count, dtype=np.uint8)


def lazy_adapter(**kwargs: Any) -> tuple[DmEnvAdapter, CountingRender]:
    render = CountingRender()
    space = spaces.Box(0, 255, shape=(HEIGHT, WIDTH, 3), dtype=np.uint8)
    return DmEnvAdapter(Factory(**kwargs), {"lazy": LazyObservation(space, render)}), render


def test_buffer_dimension_is_stripped() -> None:
    env = DmEnvAdapter(Factory())
    assert env.observation_space["camera"].shape == (HEIGHT, WIDTH, 3)
    assert env.observation_space["joints"].shape == (4,)
    obs, _ = env.reset(seed=1)
    assert obs["camera"].shape == (HEIGHT, WIDTH, 3)
    assert obs["joints"].shape == (4,)
    assert env.observation_space.contains(obs)


def test_native_action_space_comes_from_the_spec() -> None:
    env = DmEnvAdapter(Factory())
    assert np.array_equal(env.action_space.low, LOW)
    assert np.array_equal(env.action_space.high, HIGH)


def test_seeded_reset_rebuilds_the_dm_env_with_that_seed() -> None:
    factory = Factory()
    env = DmEnvAdapter(factory)
    env.reset(seed=7)
    env.reset()
    env.reset(seed=8)
    assert factory.seeds == [None, 7, 8]
    assert factory.envs[0].closed and factory.envs[1].closed and not factory.envs[2].closed


@pytest.mark.parametrize(("final_discount", "terminated"), [(1.0, False), (0.0, True)])
def test_time_limit_is_truncation_and_discount_zero_is_termination(final_discount: float, terminated: bool) -> None:
    env = DmEnvAdapter(Factory(length=3, final_discount=final_discount))
    env.reset(seed=0)
    flags = [env.step(np.zeros(2))[2:4] for _ in range(3)]
    assert flags[:2] == [(False, False), (False, False)]
    assert flags[2] == (terminated, not terminated)
    with pytest.raises(ResetNeeded):
        env.step(np.zeros(2))


def test_observations_share_no_memory() -> None:
    env = DmEnvAdapter(Factory())
    first, _ = env.reset(seed=0)
    second = env.step(np.zeros(2))[0]
    fake = env.inner_env
    assert isinstance(fake, FakeDmEnv)
    for key in ("camera", "joints"):
        assert not np.shares_memory(first[key], second[key])
    # The fake reuses its buffers: a kept observation must not change under a later step.
    assert first["joints"][0] == 0 and second["joints"][0] == 1


def test_lazy_observation_rendered_once_per_step_and_not_when_deferred() -> None:
    env, render = lazy_adapter(length=4)
    obs, _ = env.reset(seed=0)
    assert render.calls == 1 and obs["lazy"][0, 0, 0] == 0
    env.set_defer_lazy_observations(True)
    obs = env.step(np.zeros(2))[0]
    assert render.calls == 1, "a deferred step must not render"
    assert obs["lazy"][0, 0, 0] == 0, "a deferred step returns the last frame"
    env.set_defer_lazy_observations(False)
    obs = env.step(np.zeros(2))[0]
    assert render.calls == 2 and obs["lazy"][0, 0, 0] == 2


def test_episode_end_renders_even_when_deferred() -> None:
    env, render = lazy_adapter(length=1)
    env.reset(seed=0)
    env.set_defer_lazy_observations(True)
    obs, *_ = env.step(np.zeros(2))
    assert render.calls == 2 and obs["lazy"][0, 0, 0] == 1


def test_pixel_observation_keeps_channel_order() -> None:
    env = PixelObservation(DmEnvAdapter(Factory()), "camera")
    assert env.observation_space == spaces.Box(0, 255, (HEIGHT, WIDTH, 3), np.uint8)
    obs, _ = env.reset(seed=3)
    assert obs.dtype == np.uint8
    assert list(obs[0, 0]) == [3, 4, 5]  # channel c holds c + seed at step 0


def test_flat_features_are_float32_in_spec_order() -> None:
    env = FlatFeaturesObservation(DmEnvAdapter(Factory()))
    assert env.observation_space.shape == (HEIGHT * WIDTH * 3 + 4,)
    obs, _ = env.reset(seed=2)
    assert obs.dtype == np.float32
    assert list(obs[:3]) == [2, 3, 4]  # camera first, as in the spec
    assert list(obs[-4:]) == [0, 2, 0, 0]  # joints: step, seed, last action


def test_pixels_proprio_dict() -> None:
    env = PixelsProprioObservation(DmEnvAdapter(Factory()), "camera")
    assert set(env.observation_space.keys()) == {"pixels", "proprio"}
    obs, _ = env.reset(seed=0)
    assert obs["pixels"].shape == (HEIGHT, WIDTH, 3)
    assert obs["proprio"].dtype == np.float32 and obs["proprio"].shape == (4,)
    assert env.observation_space.contains(obs)


def test_scale_action_maps_unit_box_onto_native_bounds() -> None:
    adapter = DmEnvAdapter(Factory())
    env = ScaleAction(adapter)
    assert env.action_space == spaces.Box(-1.0, 1.0, (2,), np.float32)
    env.reset(seed=0)
    for action, expected in [
        ([-1, -1], LOW),
        ([1, 1], HIGH),
        ([0, 0], (LOW + HIGH) / 2),
        ([5, -5], [HIGH[0], LOW[1]]),
    ]:
        env.step(np.array(action, dtype=np.float32))
        fake = adapter.inner_env
        assert isinstance(fake, FakeDmEnv)
        np.testing.assert_allclose(fake.actions[-1], expected)


def test_scale_action_rejects_nan() -> None:
    env = ScaleAction(DmEnvAdapter(Factory()))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.array([np.nan, 0.0], dtype=np.float32))


def test_frame_stack_repeats_first_frame_at_reset_and_shifts_after() -> None:
    env = FrameStack(PixelObservation(DmEnvAdapter(Factory()), "camera"), 3)
    assert env.observation_space.shape == (HEIGHT, WIDTH, 9)
    obs, _ = env.reset(seed=0)
    assert list(obs[0, 0]) == [0, 1, 2] * 3
    obs = env.step(np.zeros(2))[0]
    assert list(obs[0, 0]) == [0, 1, 2, 0, 1, 2, 10, 11, 12]  # oldest first
    obs2 = env.step(np.zeros(2))[0]
    assert list(obs2[0, 0]) == [0, 1, 2, 10, 11, 12, 20, 21, 22]
    assert not np.shares_memory(obs, obs2)
    assert list(obs[0, 0, 6:]) == [10, 11, 12], "an earlier stack must not change"
    assert env.observation_space.contains(obs2)


def test_frame_stack_on_dict_stacks_only_pixels() -> None:
    env = FrameStack(PixelsProprioObservation(DmEnvAdapter(Factory()), "camera"), 2)
    assert env.observation_space["pixels"].shape == (HEIGHT, WIDTH, 6)
    assert env.observation_space["proprio"].shape == (4,)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)


def test_action_repeat_sums_rewards_and_stops_at_episode_end() -> None:
    env, render = lazy_adapter(length=5)
    repeated = ActionRepeat(env, 2)
    repeated.reset(seed=0)
    rewards = []
    flags = []
    while True:
        _, reward, terminated, truncated, _ = repeated.step(np.zeros(2))
        rewards.append(reward)
        flags.append((terminated, truncated))
        if terminated or truncated:
            break
    # control rewards 0.1 .. 0.5; agent steps: (0.1+0.2), (0.3+0.4), (0.5) then the time limit.
    np.testing.assert_allclose(np.array(rewards, dtype=float), [0.3, 0.7, 0.5])
    assert flags == [(False, False), (False, False), (False, True)]
    assert render.calls == 1 + 3, "one render at reset and one per agent step"


def test_action_repeat_returns_the_final_control_step_frame() -> None:
    env, _ = lazy_adapter(length=10)
    repeated = ActionRepeat(env, 3)
    repeated.reset(seed=0)
    obs = repeated.step(np.zeros(2))[0]
    assert obs["lazy"][0, 0, 0] == 3


@pytest.mark.parametrize(("wrapper", "name"), [(FrameStack, "frame_stack"), (ActionRepeat, "action_repeat")])
@pytest.mark.parametrize("bad", [0, -1, 1.5, "2", True])
def test_bad_counts_are_rejected(wrapper: Any, name: str, bad: Any) -> None:
    env = PixelObservation(DmEnvAdapter(Factory()), "camera")
    with pytest.raises(EnvConfigError, match=f"{name} must be an integer >= 1, got {bad!r}"):
        wrapper(env, bad)


class DivergedError(Exception):
    """Stands in for dm_control's PhysicsError."""


class DivergingEnv(FakeDmEnv):
    """A fake env whose simulation 'diverges' on its second step."""

    def step(self, action: Any) -> Any:
        if self.step_count == 1:
            raise DivergedError("Physics state is invalid. Warning(s) raised: mjWARN_BADQACC")
        return super().step(action)


def test_a_diverged_step_ends_the_episode_as_a_termination_and_the_env_goes_on() -> None:
    from wrappers.errors import PhysicsDivergenceWarning

    env = DmEnvAdapter(lambda seed: DivergingEnv(seed, length=5), divergence_errors=(DivergedError,))
    env.reset(seed=0)
    before = env.step(np.zeros(2))[0]
    with pytest.warns(PhysicsDivergenceWarning, match="mjWARN_BADQACC"):
        obs, reward, terminated, truncated, info = env.step(np.ones(2))
    assert (reward, terminated, truncated) == (0.0, True, False)
    assert info == {"discount": 0.0, "physics_error": "Physics state is invalid. Warning(s) raised: mjWARN_BADQACC"}
    assert env.divergences == 1
    for key in before:  # the last valid observation, as a copy
        np.testing.assert_array_equal(obs[key], before[key])
        assert not np.shares_memory(obs[key], before[key])
    with pytest.raises(ResetNeeded):
        env.step(np.zeros(2))
    env.reset()
    assert env.step(np.zeros(2))[2:4] == (False, False)
    # An env not told which errors mean divergence lets them through.
    plain = DmEnvAdapter(lambda seed: DivergingEnv(seed, length=5))
    plain.reset(seed=0)
    plain.step(np.zeros(2))
    with pytest.raises(DivergedError):
        plain.step(np.zeros(2))
