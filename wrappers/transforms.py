"""Single-purpose wrappers: action scaling, action repeat, frame stacking."""

from __future__ import annotations

from collections import deque
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from wrappers.errors import EnvConfigError


def check_positive_int(name: str, value: object) -> int:
    """Return ``value`` if it is an integer >= 1.

    :raises EnvConfigError: naming ``name`` and the allowed values otherwise.
    """
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
        raise EnvConfigError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


class ScaleAction(gym.ActionWrapper[Any, np.ndarray, np.ndarray]):
    """Expose ``Box(-1, 1)`` float32 actions and map them linearly onto the native bounds.

    Out-of-range actions are clipped to [-1, 1] first (SB3 already clips, exploration noise may
    not); non-finite actions are an error rather than something the physics silently receives.

    :param env: an env with a bounded ``Box`` action space.
    """

    def __init__(self, env: gym.Env[Any, np.ndarray]) -> None:
        super().__init__(env)
        space = env.action_space
        if not isinstance(space, spaces.Box) or not space.is_bounded():
            raise TypeError(f"ScaleAction needs a bounded Box action space, got {space}")
        self._low = space.low.astype(np.float64)
        self._high = space.high.astype(np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, shape=space.shape, dtype=np.float32)

    def action(self, action: np.ndarray) -> np.ndarray:
        """Map an action in [-1, 1] to the native bounds."""
        action = np.asarray(action, dtype=np.float64)
        if not np.all(np.isfinite(action)):
            raise ValueError(f"action contains NaN or inf: {action}")
        action = np.clip(action, -1.0, 1.0)
        return self._low + (action + 1.0) * 0.5 * (self._high - self._low)


class ActionRepeat(gym.Wrapper[Any, Any, Any, Any]):
    """Repeat each action ``k`` control steps, summing the rewards; stop at the episode end.

    Lazy camera observations (see ``DmEnvAdapter``) are only rendered on the last repeat, so
    ``k`` control steps cost one render, and the frame is the one rendering every step would
    have given for that state.

    :param env: the env to wrap.
    :param k: the number of control steps per agent step.
    """

    def __init__(self, env: gym.Env[Any, Any], k: int) -> None:
        super().__init__(env)
        self.k = check_positive_int("action_repeat", k)
        self._set_defer = (
            env.get_wrapper_attr("set_defer_lazy_observations")
            if env.has_wrapper_attr("set_defer_lazy_observations")
            else None
        )

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        """Step ``k`` times (fewer if the episode ends) and return the summed reward."""
        total = 0.0
        for i in range(self.k):
            if self._set_defer is not None:
                self._set_defer(i < self.k - 1)
            try:
                obs, reward, terminated, truncated, info = self.env.step(action)
            finally:
                if self._set_defer is not None:
                    self._set_defer(False)
            total += float(reward)
            if terminated or truncated:
                break
        return obs, total, terminated, truncated, info


class FrameStack(gym.ObservationWrapper[Any, Any, Any]):
    """Concatenate the last ``k`` observations along the last (channel) axis, oldest first.

    At reset the first observation fills all ``k`` slots, as in the DrQ-v2 reference. Images
    stay channel-last, ``(H, W, 3k)``, so SB3 still detects them and transposes them itself. For
    a ``Dict`` observation, only the ``key`` entry is stacked.

    :param env: the env to wrap.
    :param k: the number of observations to stack.
    :param key: the entry to stack when observations are a ``Dict``.
    """

    def __init__(self, env: gym.Env[Any, Any], k: int, key: str = "pixels") -> None:
        super().__init__(env)
        self.k = check_positive_int("frame_stack", k)
        space = env.observation_space
        dict_space = space if isinstance(space, spaces.Dict) else None
        self._key: str | None = None if dict_space is None else key
        inner = space if dict_space is None else dict_space[key]
        if not isinstance(inner, spaces.Box):
            raise TypeError(f"FrameStack needs Box observations, got {inner}")
        stacked = spaces.Box(
            low=np.concatenate([inner.low] * self.k, axis=-1),
            high=np.concatenate([inner.high] * self.k, axis=-1),
            dtype=inner.dtype,
        )
        if dict_space is None:
            self.observation_space = stacked
        else:
            self.observation_space = spaces.Dict({**dict_space.spaces, key: stacked})
        self._frames: deque[np.ndarray] = deque(maxlen=self.k)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        """Reset and fill the stack with copies of the first observation."""
        obs, info = self.env.reset(seed=seed, options=options)
        frame = obs if self._key is None else obs[self._key]
        self._frames.clear()
        for _ in range(self.k):
            self._frames.append(frame)
        return self._stacked(obs), info

    def observation(self, observation: Any) -> Any:
        """Push the newest observation and return the stack."""
        self._frames.append(observation if self._key is None else observation[self._key])
        return self._stacked(observation)

    def _stacked(self, observation: Any) -> Any:
        # np.concatenate always allocates, so returned stacks never alias each other.
        stacked = np.concatenate(list(self._frames), axis=-1)
        if self._key is None:
            return stacked
        return {**observation, self._key: stacked}
