"""A tiny dm_env with a camera-like observation, for wrapper unit tests without MuJoCo."""

from __future__ import annotations

from typing import Any

import dm_env
import numpy as np
from dm_env import specs

HEIGHT, WIDTH = 6, 8
LOW, HIGH = np.array([-2.0, 0.0]), np.array([2.0, 10.0])


class FakeDmEnv(dm_env.Environment):
    """Episodes of ``length`` steps; observations encode the seed and the step.

    - ``camera``: ``(1, H, W, 3)`` uint8; channel c of every pixel is ``10 * step + c`` (mod 256)
      plus the seed, so channel order and frame order are both visible in the values.
    - ``joints``: ``(1, 4)`` float64, ``[step, seed, last action]``.
    - reward: ``0.1 * step`` clipped to [0, 1].
    - the last step has discount ``final_discount`` (1: time limit, 0: termination).

    Like composer, it writes observations into buffers it reuses, so a consumer that keeps
    references without copying sees them change.
    """

    def __init__(self, seed: int | None = None, length: int = 5, final_discount: float = 1.0) -> None:
        self.seed = 0 if seed is None else seed
        self.length = length
        self.final_discount = final_discount
        self.step_count = 0
        self.actions: list[np.ndarray] = []
        self.closed = False
        self._camera = np.zeros((1, HEIGHT, WIDTH, 3), dtype=np.uint8)
        self._joints = np.zeros((1, 4), dtype=np.float64)

    def _fill(self, action: np.ndarray | None) -> dict[str, np.ndarray]:
        for c in range(3):
            self._camera[..., c] = (10 * self.step_count + c + self.seed) % 256
        last = np.zeros(2) if action is None else action
        self._joints[0] = [self.step_count, self.seed, *last]
        return {"camera": self._camera, "joints": self._joints}

    def reset(self) -> dm_env.TimeStep:
        self.step_count = 0
        return dm_env.restart(self._fill(None))

    def step(self, action: Any) -> dm_env.TimeStep:
        action = np.asarray(action, dtype=np.float64)
        self.actions.append(action.copy())
        self.step_count += 1
        obs = self._fill(action)
        reward = min(1.0, 0.1 * self.step_count)
        if self.step_count >= self.length:
            return dm_env.TimeStep(dm_env.StepType.LAST, reward, self.final_discount, obs)
        return dm_env.transition(reward, obs)

    def observation_spec(self) -> dict[str, specs.Array]:
        return {
            "camera": specs.BoundedArray((1, HEIGHT, WIDTH, 3), np.uint8, 0, 255, name="camera"),
            "joints": specs.Array((1, 4), np.float64, name="joints"),
        }

    def action_spec(self) -> specs.BoundedArray:
        return specs.BoundedArray((2,), np.float64, LOW, HIGH, name="action")

    def close(self) -> None:
        self.closed = True
