"""The task registry, gym ids, env kwarg validation and GL backend selection."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import pytest

import wrappers
from wrappers import rendering
from wrappers.errors import EnvConfigError, RenderingUnavailableError, UnknownTaskError
from wrappers.registry import PAPER_TASKS, TASKS, Modality, resolve_task, tasks


def test_registry_matches_dm_control_tags() -> None:
    from dm_control import manipulation

    vision = {spec.dm_control_name for spec in tasks(Modality.VISION)}
    features = {spec.dm_control_name for spec in tasks(Modality.FEATURES)}
    assert vision == set(manipulation.get_environments_by_tag("vision"))
    assert features == set(manipulation.get_environments_by_tag("features"))
    assert (len(vision), len(features)) == (12, 13)


def test_paper_tasks() -> None:
    assert len(PAPER_TASKS) == 9
    assert [s.base for s in tasks(Modality.VISION, paper_only=True)] == list(PAPER_TASKS)


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("reach_site", "reach_site"),
        ("reach_site_vision", "reach_site"),
        ("rmbench/reach_site-v0", "reach_site"),
        ("reach_site_features", "reach_site_features"),
        ("rmbench/reach_site_features-v0", "reach_site_features"),
        ("stack_3_bricks_random_order_features", "stack_3_bricks_random_order_features"),
    ],
)
def test_aliases_resolve(name: str, expected: str) -> None:
    assert resolve_task(name).name == expected


def test_unknown_task_suggests_close_names() -> None:
    with pytest.raises(UnknownTaskError) as info:
        resolve_task("reach_sight")
    assert isinstance(info.value, LookupError) and isinstance(info.value, ValueError)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith("unknown task 'reach_sight'. Did you mean: 'reach_site'")
    assert "reach_site_features" in message  # the known list follows


def test_features_only_task_has_no_vision_variant() -> None:
    with pytest.raises(UnknownTaskError):
        resolve_task("stack_3_bricks_random_order")


def test_every_task_is_a_gym_id() -> None:
    for spec in TASKS.values():
        assert spec.gym_id in gym.registry
        assert gym.registry[spec.gym_id].kwargs == {"task": spec.name}


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"frame_stack": 0}, "frame_stack must be an integer >= 1, got 0"),
        ({"action_repeat": -2}, "action_repeat must be an integer >= 1, got -2"),
        (
            {"observation": "pixel"},
            "observation='pixel' is not available for task 'reach_site'; allowed: "
            "['pixels', 'pixels_proprio']. Did you mean: 'pixels'",
        ),
        ({"observation": "features"}, "allowed: ['pixels', 'pixels_proprio']"),
        (
            {"render_quality": "fats"},
            "render_quality must be one of ['default', 'fast'], got 'fats'. Did you mean: 'fast'",
        ),
        ({"render_size": (84, 1000)}, "render_size must be (height, width) with integers in [16, 480]"),
        ({"render_mode": "human"}, "render_mode must be None or 'rgb_array', got 'human'"),
    ],
)
def test_bad_env_kwargs_fail_before_building(kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(EnvConfigError) as info:
        wrappers.make_env("reach_site", **kwargs)
    assert isinstance(info.value, ValueError)
    assert message in str(info.value)


def test_features_task_rejects_pixel_modes() -> None:
    with pytest.raises(EnvConfigError, match="allowed: \\['features'\\]"):
        wrappers.make_env("reach_site_features", observation="pixels")


def test_gym_make_passes_kwargs_through() -> None:
    with pytest.raises(EnvConfigError, match="frame_stack"):
        gym.make("rmbench/reach_site-v0", frame_stack=0)


class TestBackendSelection:
    @pytest.fixture(autouse=True)
    def _fresh(self, monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(rendering, "_choice", None)
        monkeypatch.delenv("MUJOCO_GL", raising=False)

    def test_user_setting_wins(self, monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setenv("MUJOCO_GL", "osmesa")
        monkeypatch.setattr(rendering, "_PROBES", {"egl": pytest.fail})
        assert rendering.select_gl_backend() == rendering.BackendChoice("osmesa", "user")

    def test_egl_first_then_osmesa(self, monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(rendering, "_PROBES", {"egl": lambda: "no device", "osmesa": lambda: None})
        choice = rendering.select_gl_backend()
        assert choice.backend == "osmesa" and choice.failures == (("egl", "no device"),)
        import os

        assert os.environ["MUJOCO_GL"] == "osmesa"

    def test_nothing_works_gives_one_clear_error(self, monkeypatch: pytest.MonkeyPatch) -> None:
        monkeypatch.setattr(rendering, "_PROBES", {"egl": lambda: "no libEGL", "osmesa": lambda: "no libOSMesa"})
        with pytest.raises(RenderingUnavailableError) as info:
            rendering.require_rendering()
        message = str(info.value)
        assert "\n" not in message
        assert "egl: no libEGL" in message and "osmesa: no libOSMesa" in message
        assert "apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0" in message
        assert "apt-get install -y libosmesa6" in message
        with pytest.raises(RenderingUnavailableError):
            wrappers.make_env("reach_site")

    def test_real_probe_finds_a_backend_here(self) -> None:
        # This machine kind and CI install EGL and OSMesa (Makefile: system-packages).
        assert rendering._probe_egl() is None or rendering._probe_osmesa() is None
