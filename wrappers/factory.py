"""Build a manipulation task as a gymnasium env: the one place the wrapper stack is assembled.

Stack, inside out: :class:`DmEnvAdapter` (dm_env to gymnasium, lazy camera) -> observation
preset -> :class:`ScaleAction` -> :class:`ActionRepeat` -> :class:`FrameStack`. Every option is
a keyword argument, so ``gym.make(id, **env_kwargs)`` and YAML ``env_kwargs`` can set it.
"""

from __future__ import annotations

import enum
import logging
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from wrappers.dm_env_adapter import DmEnvAdapter, LazyObservation
from wrappers.errors import EnvConfigError, did_you_mean
from wrappers.observations import FlatFeaturesObservation, PixelObservation, PixelsProprioObservation
from wrappers.registry import Modality, TaskSpec, resolve_task
from wrappers.rendering import RenderQuality, apply_render_quality, require_rendering
from wrappers.transforms import ActionRepeat, FrameStack, ScaleAction, check_positive_int

#: The manipulation tasks' only camera, and the key of its observation.
CAMERA = "front_close"


class ObservationMode(str, enum.Enum):
    """What the learner observes."""

    PIXELS = "pixels"
    PIXELS_PROPRIO = "pixels_proprio"
    FEATURES = "features"


_MODES_FOR: dict[Modality, tuple[ObservationMode, ...]] = {
    Modality.VISION: (ObservationMode.PIXELS, ObservationMode.PIXELS_PROPRIO),
    Modality.FEATURES: (ObservationMode.FEATURES,),
}


@dataclass(frozen=True)
class EnvSettings:
    """The resolved options of an env (:func:`resolve_settings`); run records store :meth:`as_dict`.

    :func:`make_env` takes one as ``settings=`` and builds from it without checking or
    resolving anything again.
    """

    spec: TaskSpec
    observation: ObservationMode
    frame_stack: int
    action_repeat: int
    render_quality: RenderQuality
    render_size: tuple[int, int]

    @property
    def task(self) -> str:
        """The task's short name."""
        return self.spec.name

    def as_dict(self) -> dict[str, Any]:
        """Plain-typed values (strings, ints, lists), ready for YAML or JSON."""
        return {
            "task": self.task,
            "observation": self.observation.value,
            "frame_stack": self.frame_stack,
            "action_repeat": self.action_repeat,
            "render_quality": self.render_quality.value,
            "render_size": list(self.render_size),
        }


def _parse_mode(value: str | ObservationMode | None, task: TaskSpec) -> ObservationMode:
    allowed = [m.value for m in _MODES_FOR[task.modality]]
    if value is None:
        return _MODES_FOR[task.modality][0]
    name = value.value if isinstance(value, ObservationMode) else value
    if name not in allowed:
        raise EnvConfigError(
            f"observation={name!r} is not available for task {task.name!r}; allowed: {allowed}."
            f"{did_you_mean(str(name), allowed)}"
        )
    return ObservationMode(name)


def _parse_render_size(value: Any) -> tuple[int, int]:
    if (
        not isinstance(value, list | tuple)
        or len(value) != 2
        or not all(isinstance(v, int) and not isinstance(v, bool) and 16 <= v <= 480 for v in value)
    ):
        raise EnvConfigError(f"render_size must be (height, width) with integers in [16, 480], got {value!r}")
    return int(value[0]), int(value[1])


#: The keyword arguments ``make_env`` takes besides the task (what YAML env_kwargs may set).
ENV_KWARGS = ("observation", "frame_stack", "action_repeat", "render_quality", "render_mode", "render_size")


def resolve_settings(
    task: str | TaskSpec,
    *,
    observation: str | None = None,
    frame_stack: int = 1,
    action_repeat: int = 1,
    render_quality: str = "default",
    render_size: tuple[int, int] | list[int] = (256, 256),
) -> EnvSettings:
    """Validate env options and return them resolved, without building anything.

    :param task: a task name (any of its names), or its registry entry when the caller has it
        (not looked up again).
    :raises UnknownTaskError: for a task that is not registered.
    :raises EnvConfigError: for an invalid value, naming the allowed values.
    """
    spec = task if isinstance(task, TaskSpec) else resolve_task(task)
    return EnvSettings(
        spec=spec,
        observation=_parse_mode(observation, spec),
        frame_stack=check_positive_int("frame_stack", frame_stack),
        action_repeat=check_positive_int("action_repeat", action_repeat),
        render_quality=RenderQuality.parse(render_quality),
        render_size=_parse_render_size(render_size),
    )


def _check_render_mode(render_mode: object) -> None:
    if render_mode not in (None, "rgb_array"):
        raise EnvConfigError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")


def check_env_kwargs(task: str | TaskSpec, env_kwargs: dict[str, Any]) -> EnvSettings:
    """Validate a dict of env kwargs (from YAML or ``--env-kwargs``) for ``task`` (a name or its entry).

    :raises EnvConfigError: for an unknown key (with "did you mean") or an invalid value.
    """
    for key in env_kwargs:
        if key not in ENV_KWARGS:
            raise EnvConfigError(
                f"unknown env kwarg {key!r}.{did_you_mean(key, ENV_KWARGS)} Allowed: {', '.join(ENV_KWARGS)}"
            )
    render_mode = env_kwargs.get("render_mode")
    _check_render_mode(render_mode)
    return resolve_settings(task, **{k: v for k, v in env_kwargs.items() if k != "render_mode"})


#: What dm_control's inverse kinematics (``dm_control/utils/inverse_kinematics.py``) logs through
#: absl when one attempt does not converge: ``WARNING:absl:Failed to converge after 99 steps``.
IK_NOT_CONVERGED = "Failed to converge after %i steps: err_norm=%3g"


class QuietIKRetries(logging.Filter):
    """Drops dm_control's "Failed to converge" IK warning; every other absl record passes.

    At every reset the Jaco tasks place the arm's hand at a random pose by inverse kinematics
    (composer's ``ToolCenterPointInitializer``). A failed attempt is retried from random joints
    and then with a new target pose, and an episode whose attempts all fail is initialised again
    (``EpisodeInitializationError``): the warning is an expected retry, not a fault, and it
    printed in every command (issue 41; 8 of 100 resets of reach_site_features here). Removing this
    filter from ``logging.getLogger("absl")`` shows them again.
    """

    def filter(self, record: logging.LogRecord) -> bool:
        """Whether ``record`` is printed: all but the IK retry's."""
        return record.msg != IK_NOT_CONVERGED


def _quiet_ik_retries() -> None:
    # absl logs through the standard "absl" logger; a filter there drops the record before any
    # handler (absl's own or the root logger's) formats it. Added once per process.
    logger = logging.getLogger("absl")
    if not any(isinstance(f, QuietIKRetries) for f in logger.filters):
        logger.addFilter(QuietIKRetries())


def _load_dm_env(task: TaskSpec, seed: int | None, quality: RenderQuality) -> Any:
    # Imported here, not at module top: wrappers/__init__ must choose MUJOCO_GL first.
    from dm_control import manipulation

    _quiet_ik_retries()
    env = manipulation.load(task.dm_control_name, seed=seed)
    if quality is not RenderQuality.DEFAULT:
        apply_render_quality(env.task.root_entity.mjcf_model, quality)
    if task.modality is Modality.VISION:
        # The adapter renders the camera itself (only when the frame is used); the composer
        # observable would render on every control step. Takes effect at the next reset.
        env.task.observables[CAMERA].enabled = False
    return env


def _render_camera(env: Any) -> np.ndarray:
    # The observable's own callable renders exactly what composer would have put in the
    # observation (same size, camera and options); it binds to the current physics, which
    # composer rebuilds on every reset.
    camera = env.task.observables[CAMERA]
    return np.asarray(camera.observation_callable(env.physics, env.random_state)())


def make_env(
    task: str,
    *,
    observation: str | None = None,
    frame_stack: int | None = None,
    action_repeat: int | None = None,
    render_quality: str | None = None,
    render_mode: str | None = None,
    render_size: tuple[int, int] | list[int] | None = None,
    settings: EnvSettings | None = None,
) -> gym.Env[Any, np.ndarray]:
    """Build one manipulation task as a gymnasium env.

    Seed it with ``env.reset(seed=...)``; each seeded reset rebuilds the dm_control env with
    that seed, so two envs reset with the same seed produce the same episode.

    :param task: short name (``reach_site``, ``reach_site_features``), dm_control name or gym id.
    :param observation: ``pixels`` (default for pixel tasks) or ``pixels_proprio`` for pixel
        tasks; ``features`` (the only choice) for ``_features`` tasks.
    :param frame_stack: stack the last k observations along the channel axis.
    :param action_repeat: repeat each action k control steps and sum the rewards.
    :param render_quality: ``default`` (dm_control's pixels) or ``fast`` (see RenderQuality).
    :param render_mode: ``None`` or ``rgb_array`` (frames for videos from ``env.render()``).
    :param render_size: ``(height, width)`` of ``render()`` frames, at most 480.
    :param settings: options already resolved by :func:`resolve_settings` (what the harness
        passes: it checked them once), in place of the five options above, which must then be
        left out; ``task`` must be its short name.

    An option left out (``None``) takes :func:`resolve_settings`'s default, the one place the
    defaults are written (frame stack 1, action repeat 1, ``default`` quality, 256 x 256).
    :raises UnknownTaskError: for a task that is not registered.
    :raises EnvConfigError: for an invalid keyword argument, naming the allowed values.
    """
    options = {
        "observation": observation,
        "frame_stack": frame_stack,
        "action_repeat": action_repeat,
        "render_quality": render_quality,
        "render_size": render_size,
    }
    given: dict[str, Any] = {key: value for key, value in options.items() if value is not None}
    if settings is None:
        settings = resolve_settings(task, **given)
    elif given or task != settings.task:
        named = list(given) or [f"task {task!r} (settings are for {settings.task!r})"]
        raise EnvConfigError(f"settings= replaces the env options; got {', '.join(named)} beside it")
    _check_render_mode(render_mode)
    spec = settings.spec
    mode, quality = settings.observation, settings.render_quality
    height, width = settings.render_size
    frame_stack, action_repeat = settings.frame_stack, settings.action_repeat
    if spec.modality is Modality.VISION or render_mode is not None:
        require_rendering()

    lazy = {}
    if spec.modality is Modality.VISION:
        from gymnasium import spaces

        shape = (84, 84, 3)  # dm_control's manipulation camera settings (observations.VISION)
        lazy[CAMERA] = LazyObservation(spaces.Box(0, 255, shape=shape, dtype=np.uint8), _render_camera)

    def render_frame(env: Any) -> np.ndarray:
        return np.asarray(env.physics.render(height, width, camera_id=CAMERA))

    from dm_control.rl.control import PhysicsError

    env: gym.Env[Any, np.ndarray] = DmEnvAdapter(
        lambda seed: _load_dm_env(spec, seed, quality),
        lazy_observations=lazy,
        render_frame=render_frame,
        render_mode=render_mode,
        settings=settings,
        divergence_errors=(PhysicsError,),
    )
    if mode is ObservationMode.PIXELS:
        env = PixelObservation(env, CAMERA)
    elif mode is ObservationMode.PIXELS_PROPRIO:
        env = PixelsProprioObservation(env, CAMERA)
    else:
        env = FlatFeaturesObservation(env)
    env = ScaleAction(env)
    if action_repeat > 1:
        env = ActionRepeat(env, action_repeat)
    if frame_stack > 1:
        env = FrameStack(env, frame_stack)
    return env


def register_envs() -> None:
    """Register every task with gymnasium as ``rmbench/<name>-v0`` and as its short name (idempotent).

    The short name (``reach_site_features``) is also an id so that rl-zoo's tools, which name
    run folders after the id, find this project's folders (``logs/td3/reach_site_features_1``):
    ``python -m rl_zoo3.enjoy --algo td3 --env reach_site_features -f logs --gym-packages wrappers``.
    """
    from wrappers.registry import TASKS

    for spec in TASKS.values():
        for env_id in (spec.gym_id, spec.name):
            if env_id not in gym.registry:
                gym.register(
                    id=env_id,
                    entry_point="wrappers.factory:make_env",
                    kwargs={"task": spec.name},
                    nondeterministic=spec.nondeterministic,
                )
