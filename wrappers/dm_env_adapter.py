"""A dm_env to gymnasium adapter that can render camera observations lazily.

Why not shimmy's ``DmControlCompatibilityV0``: it returns whatever the dm_env computed, and a
composer camera observable renders on every control step. With action repeat k, k-1 of those
frames are thrown away, and rendering is nearly all the cost of a pixel step on CPU. Here a
camera is a :class:`LazyObservation`: the composer observable is disabled and the adapter
renders it with the observable's own callable only when the frame will be used.
"""

from __future__ import annotations

import warnings
from collections import OrderedDict
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import dm_env
import gymnasium as gym
import numpy as np
from dm_env import specs
from gymnasium import spaces
from gymnasium.error import ResetNeeded

from wrappers.errors import PhysicsDivergenceWarning

#: A ``Dict`` observation: arrays by key.
DictObs = dict[str, Any]


@dataclass(frozen=True)
class LazyObservation:
    """An observation the adapter computes itself, after the dm_env step.

    :param space: its gymnasium space (no buffer dimension).
    :param compute: returns the observation for the dm_env's current state.
    """

    space: spaces.Box
    compute: Callable[[dm_env.Environment], np.ndarray]


def _strip_buffer_dim(shape: tuple[int, ...]) -> tuple[int, ...]:
    # composer prefixes every observation with its buffer size (1 here); SB3 needs the bare
    # shape to recognise (H, W, C) images.
    return shape[1:] if len(shape) >= 1 and shape[0] == 1 else shape


def spec_to_space(spec: specs.Array) -> spaces.Box:
    """Convert one dm_env array spec to a ``Box``, with the buffer dimension stripped.

    :param spec: an ``Array`` or ``BoundedArray`` spec.
    :return: the matching box; unbounded specs get infinite bounds.
    """
    shape = _strip_buffer_dim(tuple(spec.shape))
    dtype = np.dtype(spec.dtype)
    if isinstance(spec, specs.BoundedArray):
        low = np.broadcast_to(spec.minimum, spec.shape).reshape(shape).astype(dtype)
        high = np.broadcast_to(spec.maximum, spec.shape).reshape(shape).astype(dtype)
        return spaces.Box(low=low, high=high, shape=shape, dtype=dtype)
    if np.issubdtype(dtype, np.integer):
        info = np.iinfo(dtype)
        return spaces.Box(low=info.min, high=info.max, shape=shape, dtype=dtype)
    return spaces.Box(low=-np.inf, high=np.inf, shape=shape, dtype=dtype)


class DmEnvAdapter(gym.Env[DictObs, np.ndarray]):
    """Expose a dm_env as a gymnasium env with ``Dict`` observations and native actions.

    - ``reset(seed=s)`` builds a fresh dm_env with ``make_dm_env(s)``, so equal seeds give equal
      episodes; ``reset()`` without a seed continues the current env's random stream.
    - A ``LAST`` step with discount 0 is a termination; any other ``LAST`` (the time limit,
      discount 1) is a truncation, so learners bootstrap through it.
    - Observations are fresh arrays that share no memory with the dm_env's buffers.
    - A step that raises one of ``divergence_errors`` (dm_control's ``PhysicsError``: the
      simulation diverged) ends the episode as a termination with reward 0, as composer does
      with ``raise_exception_on_physics_error=False``, and returns the last observation; its
      info has ``physics_error`` (the message), :attr:`divergences` counts such steps, and a
      :class:`PhysicsDivergenceWarning` is issued. The episode shows as a short one in a
      monitor file. Without this a run of a million steps dies on one rare diverged step.

    :param make_dm_env: builds the dm_env for a seed (``None``: unseeded).
    :param lazy_observations: observations the adapter computes itself, by key.
    :param render_frame: returns an RGB frame of the current state for ``render()``.
    :param render_mode: ``None`` or ``"rgb_array"``.
    :param settings: what built this env (e.g. ``EnvSettings``), readable from any wrapper as
        ``env.get_wrapper_attr("settings")`` so run records can state it.
    :param divergence_errors: exceptions of ``dm_env.step`` that mean the simulation diverged.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(
        self,
        make_dm_env: Callable[[int | None], dm_env.Environment],
        lazy_observations: Mapping[str, LazyObservation] | None = None,
        render_frame: Callable[[dm_env.Environment], np.ndarray] | None = None,
        render_mode: str | None = None,
        settings: Any = None,
        divergence_errors: tuple[type[Exception], ...] = (),
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if render_mode is not None and render_frame is None:
            raise ValueError("render_mode='rgb_array' needs a render_frame callable")
        self._make_dm_env = make_dm_env
        self._lazy = dict(lazy_observations or {})
        self._render_frame = render_frame
        self.render_mode = render_mode
        self.settings = settings
        self._env = make_dm_env(None)
        self._defer_lazy = False
        self._last_lazy: DictObs = {}
        self._needs_reset = True
        self._closed = False
        self._divergence_errors = divergence_errors
        self._last_obs: DictObs = {}
        #: Steps whose simulation diverged (each ended its episode), since this env was built.
        self.divergences = 0
        entries: OrderedDict[str, spaces.Space[Any]] = OrderedDict()
        for key, value in self._lazy.items():
            entries[key] = value.space
        # A lazy key replaces the dm_env's own observation of that name: composer keeps a
        # just-disabled observable in its spec until the next reset.
        for key, spec in self._env.observation_spec().items():
            if key not in self._lazy:
                entries[key] = spec_to_space(spec)
        self.observation_space = spaces.Dict(entries)
        action_spec = self._env.action_spec()
        self.action_space = spec_to_space(action_spec)

    @property
    def inner_env(self) -> dm_env.Environment:
        """The wrapped dm_env (rebuilt by every seeded reset)."""
        return self._env

    def rng_state(self) -> Any:
        """The state of the dm_env's random stream (``None`` if it has none), e.g. before a reset.

        With :meth:`set_rng_state` it lets a caller replay the next unseeded ``reset()`` exactly
        (the sweep runner's resume does: a restored episode starts from the same state).
        """
        random_state = getattr(self._env, "random_state", None)
        return None if random_state is None else random_state.get_state()

    def set_rng_state(self, state: Any) -> None:
        """Restore a state returned by :meth:`rng_state` into the current dm_env's random stream."""
        random_state = getattr(self._env, "random_state", None)
        if random_state is not None and state is not None:
            random_state.set_state(state)

    def set_defer_lazy_observations(self, defer: bool) -> None:
        """Skip computing lazy observations on the following steps (used by action repeat).

        While deferred, a step returns a copy of the last computed lazy observation instead of
        rendering, except on the step that ends the episode, which always renders.

        :param defer: ``True`` to skip, ``False`` to compute again.
        """
        self._defer_lazy = defer

    def _observation(self, timestep: dm_env.TimeStep, compute_lazy: bool) -> DictObs:
        obs: DictObs = {}
        for key, lazy in self._lazy.items():
            if compute_lazy or key not in self._last_lazy:
                self._last_lazy[key] = np.array(lazy.compute(self._env), copy=True)
            obs[key] = self._last_lazy[key].copy()
        for key, value in timestep.observation.items():
            if key in self._lazy:
                continue
            array = np.asarray(value)
            obs[key] = np.array(array.reshape(_strip_buffer_dim(array.shape)), copy=True)
        return obs

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[DictObs, dict[str, Any]]:
        """Start an episode; a seed rebuilds the dm_env with that seed."""
        super().reset(seed=seed)
        if seed is not None:
            self.close()
            self._env = self._make_dm_env(seed)
        self._closed = False
        timestep = self._env.reset()
        self._needs_reset = False
        self._last_lazy = {}
        self._last_obs = self._observation(timestep, compute_lazy=True)
        return self._last_obs, {}

    def step(self, action: np.ndarray) -> tuple[DictObs, float, bool, bool, dict[str, Any]]:
        """Advance one control step."""
        if self._needs_reset:
            raise ResetNeeded("the episode has ended (or never started): call reset() before step()")
        try:
            timestep = self._env.step(np.asarray(action, dtype=self.action_space.dtype))
        except self._divergence_errors as error:
            self._needs_reset = True
            self.divergences += 1
            warnings.warn(
                f"the simulation diverged ({error}); the episode ends here as a termination with reward 0",
                PhysicsDivergenceWarning,
                stacklevel=2,
            )
            obs = {k: v.copy() for k, v in self._last_obs.items()}
            return obs, 0.0, True, False, {"discount": 0.0, "physics_error": str(error)}
        last = timestep.last()
        terminated = bool(last and timestep.discount == 0.0)
        truncated = bool(last and not terminated)
        self._needs_reset = last
        obs = self._observation(timestep, compute_lazy=last or not self._defer_lazy)
        self._last_obs = obs  # a reference: copied only if a diverged step has to return it
        reward = 0.0 if timestep.reward is None else float(timestep.reward)
        return obs, reward, terminated, truncated, {"discount": float(timestep.discount)}

    def render(self) -> np.ndarray | None:
        """Return an RGB frame of the current state when ``render_mode="rgb_array"``."""
        if self.render_mode is None or self._render_frame is None:
            return None
        return self._render_frame(self._env)

    def close(self) -> None:
        """Free the dm_env (its physics and GL context); closing twice is harmless."""
        # composer's close() fails on an already-freed physics; gymnasium requires it to be safe.
        if not self._closed:
            self._closed = True
            self._env.close()
