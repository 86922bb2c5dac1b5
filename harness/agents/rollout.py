"""Play whole episodes with any policy: the one loop behind evaluation, baselines and videos.

Episode ``i`` starts from ``env.reset(seed=seed + i)``, so two policies evaluated with the same
seed face the same initial states, and an evaluation is reproducible from its seed alone.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from harness.cli.errors import ConfigError, check_episode_seeds, check_int, choice_error

#: A policy maps one (unbatched) observation to one action.
Policy = Callable[[Any], np.ndarray]

VIDEO_SUFFIXES = (".mp4", ".gif")


@dataclass(frozen=True)
class EpisodeStats:
    """Returns of a set of episodes.

    :param returns: the undiscounted return of each episode.
    :param lengths: the agent steps of each episode.
    """

    returns: tuple[float, ...]
    lengths: tuple[int, ...]

    @property
    def mean(self) -> float:
        """Mean return."""
        return float(np.mean(self.returns))

    @property
    def std(self) -> float:
        """Population standard deviation of the returns."""
        return float(np.std(self.returns))


@dataclass
class FrameRecorder:
    """Collects ``env.render()`` frames of the first ``n_episodes`` episodes.

    :param n_episodes: how many episodes to film (from the first).
    :param max_frames: stop filming after this many frames (``None``: no limit).
    """

    n_episodes: int = 1
    max_frames: int | None = None
    frames: list[np.ndarray] = field(default_factory=list)

    def wants(self, episode: int) -> bool:
        """Whether a frame of ``episode`` should be taken now."""
        full = self.max_frames is not None and len(self.frames) >= self.max_frames
        return episode < self.n_episodes and not full

    def capture(self, env: gym.Env[Any, Any]) -> None:
        """Append the env's current rgb frame."""
        frame = env.render()
        if not isinstance(frame, np.ndarray) or frame.ndim != 3:
            kind = type(frame).__name__
            raise ConfigError(f"the env's render() returned {kind}, not an RGB frame; use render_mode rgb_array")
        self.frames.append(frame)


def check_video_path(path: str | Path) -> Path:
    """Return ``path`` as a Path if its suffix is a video format we write, else raise ConfigError."""
    path = Path(path)
    if path.suffix.lower() not in VIDEO_SUFFIXES:
        raise choice_error(f"the suffix of video file {str(path)!r}", path.suffix, VIDEO_SUFFIXES)
    return path


def write_video(frames: list[np.ndarray], path: str | Path, fps: int) -> Path:
    """Write ``frames`` (H x W x 3 uint8) as an mp4 (H.264 via imageio-ffmpeg) or a gif."""
    import imageio.v2 as imageio

    path = check_video_path(path)
    if not frames:
        raise ConfigError(f"no frames to write to {str(path)!r}")
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".gif":
        imageio.mimsave(path, list[Any](frames), duration=1000 / fps, loop=0)
    else:
        # macro_block_size=1 keeps odd sizes as they are instead of resizing with a warning.
        imageio.mimsave(path, list[Any](frames), fps=fps, macro_block_size=1)
    return path


def play_episodes(
    env: gym.Env[Any, Any],
    policy: Policy,
    n_episodes: int,
    seed: int,
    recorder: FrameRecorder | None = None,
) -> EpisodeStats:
    """Play ``n_episodes`` full episodes of ``env`` with ``policy``.

    :param env: a gymnasium env (for a recorder, built with ``render_mode="rgb_array"``).
    :param policy: observation -> action.
    :param n_episodes: number of episodes (not steps).
    :param seed: episode ``i`` is reset with ``seed + i``.
    :param recorder: films the first episodes when given.
    """
    check_int("the number of episodes", n_episodes)
    check_episode_seeds("the first episode seed", seed, n_episodes)
    returns, lengths = [], []
    for episode in range(n_episodes):
        obs, _ = env.reset(seed=seed + episode)
        filming = recorder is not None and recorder.wants(episode)
        if filming and recorder is not None:
            recorder.capture(env)
        total, steps, done = 0.0, 0, False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(policy(obs))
            total += float(reward)
            steps += 1
            done = bool(terminated or truncated)
            if filming and recorder is not None and recorder.wants(episode):
                recorder.capture(env)
        returns.append(total)
        lengths.append(steps)
    return EpisodeStats(tuple(returns), tuple(lengths))
