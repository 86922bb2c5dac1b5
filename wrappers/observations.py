"""Observation presets: which parts of the adapter's ``Dict`` observation a learner sees.

- :class:`PixelObservation`: the camera image alone, ``uint8 (H, W, 3)`` in ``Box(0, 255)``,
  which SB3 recognises as an image (RMBench's setting).
- :class:`PixelsProprioObservation`: ``Dict(pixels=..., proprio=...)`` for ``MultiInputPolicy``.
- :class:`FlatFeaturesObservation`: every entry flattened into one ``float32`` vector, for the
  ``_features`` tasks.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from wrappers.dm_env_adapter import DictObs


def _dict_space(env: gym.Env[Any, Any]) -> spaces.Dict:
    if not isinstance(env.observation_space, spaces.Dict):
        raise TypeError(f"expected a Dict observation space, got {env.observation_space}")
    return env.observation_space


def _flat_box(dict_space: spaces.Dict, keys: Sequence[str]) -> spaces.Box:
    size = sum(math.prod(dict_space[key].shape or ()) for key in keys)
    return spaces.Box(low=-np.inf, high=np.inf, shape=(size,), dtype=np.float32)


def _flatten(obs: DictObs, keys: Sequence[str]) -> np.ndarray:
    return np.concatenate([np.asarray(obs[key], dtype=np.float32).ravel() for key in keys])


class PixelObservation(gym.ObservationWrapper[np.ndarray, np.ndarray, DictObs]):
    """Keep only the camera image.

    :param env: an env with ``Dict`` observations.
    :param key: the camera's key, ``front_close`` for the manipulation tasks.
    """

    def __init__(self, env: gym.Env[DictObs, np.ndarray], key: str) -> None:
        super().__init__(env)
        space = _dict_space(env)[key]
        if not isinstance(space, spaces.Box) or space.dtype != np.uint8 or len(space.shape) != 3:
            raise TypeError(f"{key!r} is not a uint8 (H, W, C) image space: {space}")
        self._key = key
        self.observation_space = spaces.Box(0, 255, shape=space.shape, dtype=np.uint8)

    def observation(self, observation: DictObs) -> np.ndarray:
        """Return the image."""
        image: np.ndarray = observation[self._key]
        return image


class PixelsProprioObservation(gym.ObservationWrapper[DictObs, np.ndarray, DictObs]):
    """Camera image plus the arm and hand proprioception as one flat vector.

    :param env: an env with ``Dict`` observations.
    :param key: the camera's key.
    :param proprio_keys: the entries to flatten into ``proprio``; default all but the camera.
    """

    def __init__(self, env: gym.Env[DictObs, np.ndarray], key: str, proprio_keys: Sequence[str] | None = None) -> None:
        super().__init__(env)
        dict_space = _dict_space(env)
        self._key = key
        self._proprio_keys = list(proprio_keys or [k for k in dict_space if k != key])
        image = PixelObservation(env, key).observation_space
        self.observation_space = spaces.Dict({"pixels": image, "proprio": _flat_box(dict_space, self._proprio_keys)})

    def observation(self, observation: DictObs) -> DictObs:
        """Return ``{"pixels": image, "proprio": vector}``."""
        return {"pixels": observation[self._key], "proprio": _flatten(observation, self._proprio_keys)}


class FlatFeaturesObservation(gym.ObservationWrapper[np.ndarray, np.ndarray, DictObs]):
    """Flatten every entry into one ``float32`` vector, in the observation spec's order.

    :param env: an env with ``Dict`` observations of numbers.
    """

    def __init__(self, env: gym.Env[DictObs, np.ndarray]) -> None:
        super().__init__(env)
        dict_space = _dict_space(env)
        self._keys = list(dict_space.keys())
        self.observation_space = _flat_box(dict_space, self._keys)

    def observation(self, observation: DictObs) -> np.ndarray:
        """Return the flat vector."""
        return _flatten(observation, self._keys)
