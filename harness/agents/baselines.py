"""Reference policies every report carries: uniform random actions and the zero action.

RMBench's table sits near these levels on most tasks (docs/protocol.md), so a number means little
without them. Both run through the same env construction and episode loop as trained agents.
"""

from __future__ import annotations

import hashlib
import json
import os
from importlib import metadata
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import wrappers
from harness.agents.rollout import EpisodeStats, FrameRecorder, Policy, play_episodes
from harness.cli.errors import choice_error
from harness.records.run_record import atomic_write_bytes

BASELINES = ("random", "zero")
#: The one baseline estimate per task that every report, published agent's claim and the demo
#: quote: this many episodes, episode i seeded ``ESTIMATE_SEED + i`` (chosen when a pixel task's
#: episodes were rendered; they no longer are, :func:`played_as`). The seeds are the evaluation
#: episodes' (:data:`ESTIMATE_SEED`), so an agent evaluated from the default seed plays the same
#: episodes first.
ESTIMATE_EPISODES = 30
#: The first episode seed of evaluations and of the baseline estimate: apart from training seeds
#: (small) and from training-time evaluation (seed + 1e6).
ESTIMATE_SEED = 2_000_000
#: Where :func:`cached_baseline` keeps its files: ``$RMBENCH_CACHE_DIR/baselines``, else
#: ``$XDG_CACHE_HOME/rmbench/baselines`` (``~/.cache`` by default).
CACHE_ENV = "RMBENCH_CACHE_DIR"
#: What a baseline's returns depend on besides its arguments: the env code and the simulator.
_CODE_PACKAGES = ("dm_control", "mujoco", "numpy", "gymnasium")

__all__ = [
    "BASELINES",
    "ESTIMATE_EPISODES",
    "ESTIMATE_SEED",
    "EpisodeStats",
    "baseline_policy",
    "cache_dir",
    "cached_baseline",
    "check_baseline",
    "code_digest",
    "estimate",
    "played_as",
    "run_baseline",
]


def check_baseline(policy: str) -> None:
    """Raise ConfigError unless ``policy`` names a baseline."""
    if policy not in BASELINES:
        raise choice_error("the baseline policy", policy, BASELINES)


def baseline_policy(policy: str, env: gym.Env[Any, Any], seed: int) -> Policy:
    """The ``random`` (uniform in the action box, seeded) or ``zero`` policy for ``env``.

    :raises ConfigError: for an unknown policy name.
    """
    check_baseline(policy)
    space = env.action_space
    space.seed(seed)
    if policy == "random":
        return lambda _obs: np.asarray(space.sample())
    zero = np.zeros_like(space.sample())
    return lambda _obs: zero


def run_baseline(
    policy: str,
    task: str,
    n_episodes: int,
    seed: int,
    env_kwargs: dict[str, Any] | None = None,
    recorder: FrameRecorder | None = None,
) -> EpisodeStats:
    """Play ``n_episodes`` of ``task`` with a baseline policy; episode i is seeded ``seed + i``.

    :param policy: ``random`` or ``zero``.
    :raises ConfigError: for an unknown policy.
    :raises wrappers.errors.EnvConfigError: for invalid env kwargs.
    """
    check_baseline(policy)  # before the (slow) env is built
    env = wrappers.make_env(task, **(env_kwargs or {}))
    try:
        return play_episodes(env, baseline_policy(policy, env, seed), n_episodes, seed, recorder)
    finally:
        env.close()


def played_as(task: str, env_kwargs: dict[str, Any] | None = None) -> tuple[str, dict[str, Any]]:
    """The task and env settings that play ``task``'s baseline episodes: a pixel task's ``_features`` twin.

    Only the action repeat is kept, for any task: it sums rewards, while the frame stack, the
    observation mode and the render quality change only what is observed.

    A baseline's actions never depend on what it observes, and what a task observes changes
    neither its physics, its reward nor its seeded start: dm_control builds both variants from
    one task class with other observables, none of them noisy. So the twin plays the same
    episodes return for return, without rendering (tens of seconds an episode from pixels on
    this project's CPU, under one from features); ``tests/harness/agents/test_baselines.py``
    checks the equality on episodes with large returns.

    :raises wrappers.errors.EnvConfigError: for settings ``task`` itself does not take.
    """
    from wrappers.factory import resolve_settings

    spec = wrappers.resolve_task(task)
    settings = resolve_settings(spec, **(env_kwargs or {}))  # refused as the task itself would refuse them
    twin = spec if spec.modality is not wrappers.Modality.VISION else wrappers.resolve_task(f"{spec.base}_features")
    return twin.name, {"action_repeat": settings.action_repeat}


def cache_dir() -> Path:
    """The baseline cache's folder (see :data:`CACHE_ENV`)."""
    root = os.environ.get(CACHE_ENV)
    if root:
        return Path(root) / "baselines"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "rmbench" / "baselines"


def code_digest() -> str:
    """A digest of what a baseline's episodes depend on: the env wrappers, the episode loop and the simulator.

    The source of ``wrappers/`` and of this module and ``harness.agents.rollout``, and the installed
    versions of :data:`_CODE_PACKAGES`; any change gives a new digest, so cached episodes are
    never reused across a change that could alter them.
    """
    digest = hashlib.sha256()
    here = Path(__file__).resolve()
    sources = [here, here.parent / "rollout.py", *sorted(Path(wrappers.__file__).resolve().parent.glob("*.py"))]
    for path in sources:
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    for package in _CODE_PACKAGES:
        digest.update(f"{package}=={metadata.version(package)}\0".encode())
    return digest.hexdigest()


def cached_baseline(
    policy: str, task: str, n_episodes: int, seed: int, env_kwargs: dict[str, Any] | None = None
) -> EpisodeStats:
    """:func:`run_baseline`, played once per (policy, task, episodes, seed, env settings, code).

    A pixel task's episodes are played on its ``_features`` twin (:func:`played_as`): the same
    returns without rendering a frame.

    The episodes are kept in :func:`cache_dir` under a key that digests every input and
    :func:`code_digest`, so a report regenerated with the same inputs replays nothing, and a
    changed episode count, env setting or env code plays again. An unreadable cache file is
    played again and replaced.

    :raises ConfigError: for an unknown policy.
    """
    check_baseline(policy)
    task, env_kwargs = played_as(task, env_kwargs)
    key = {
        "policy": policy,
        "task": task,
        "n_episodes": n_episodes,
        "seed": seed,
        "env_kwargs": {k: env_kwargs[k] for k in sorted(env_kwargs)},
        "code": code_digest(),
    }
    name = hashlib.sha256(json.dumps(key, sort_keys=True, default=str).encode()).hexdigest()[:32]
    path = cache_dir() / f"{policy}-{task}-{name}.json"
    try:
        data = json.loads(path.read_text())
        if data.get("key") == json.loads(json.dumps(key, default=str)):
            return EpisodeStats(tuple(float(r) for r in data["returns"]), tuple(int(n) for n in data["lengths"]))
    except (OSError, ValueError, KeyError, TypeError):
        pass  # missing or unreadable: played again below, and the file replaced
    stats = run_baseline(policy, task, n_episodes, seed, env_kwargs)
    path.parent.mkdir(parents=True, exist_ok=True)
    record = {"key": key, "returns": list(stats.returns), "lengths": list(stats.lengths)}
    atomic_write_bytes(path, json.dumps(record, default=str).encode())
    return stats


def estimate(policy: str, task: str, env_kwargs: dict[str, Any] | None = None) -> EpisodeStats:
    """The baseline estimate of ``task`` that every report and published claim uses.

    :data:`ESTIMATE_EPISODES` episodes from :data:`ESTIMATE_SEED`, played once and cached
    (:func:`cached_baseline`).

    :raises ConfigError: for an unknown policy.
    """
    return cached_baseline(policy, task, ESTIMATE_EPISODES, ESTIMATE_SEED, env_kwargs)
