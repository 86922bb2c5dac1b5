"""Evaluating an agent or a baseline for whole episodes: the result and its report.

The report also says how the episodes compare with those a hub folder recorded.
:func:`evaluate` is what ``python -m harness.evaluate`` and ``push_to_hub`` run; episode ``i``
starts from ``reset(seed=seed + i)``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from harness.agents.baselines import BASELINES, ESTIMATE_SEED, baseline_policy
from harness.agents.loading import (
    AgentSource,
    check_spaces,
    env_settings,
    load_model,
    load_stats,
    make_env,
)
from harness.agents.rollout import EpisodeStats, FrameRecorder, Policy, check_video_path, play_episodes, write_video
from harness.cli.errors import check_int

#: Default first episode seed, the baseline estimate's (so an evaluation's first episodes are its
#: episodes): apart from training seeds (small) and training-time evaluation (+1e6).
DEFAULT_SEED = ESTIMATE_SEED


@dataclass(frozen=True)
class Evaluation:
    """The result of :func:`evaluate`.

    :param source: what was evaluated.
    :param stats: episode returns and lengths.
    :param seed: the first episode's seed.
    :param deterministic: whether actions were the policy's mode.
    :param env_kwargs: the env settings used.
    :param video: the video written, if any, and its frame count.
    :param overridden: whether ``--env-kwargs`` changed the recorded settings.
    :param overridden_keys: the settings ``--env-kwargs`` gave.
    """

    source: AgentSource
    stats: EpisodeStats
    seed: int
    deterministic: bool
    env_kwargs: dict[str, Any]
    video: Path | None = None
    video_frames: int = 0
    overridden: bool = False
    overridden_keys: tuple[str, ...] = ()

    def as_dict(self) -> dict[str, Any]:
        """The machine-readable form written by ``--json``."""
        return {
            "algo": self.source.algo,
            "task": self.source.task,
            "origin": self.source.origin,
            "model": str(self.source.model_path) if self.source.model_path else None,
            "env_kwargs": self.env_kwargs,
            "env_settings_from": self.source.settings_source or "--env-kwargs",
            "seed": self.seed,
            "deterministic": self.deterministic,
            "n_episodes": len(self.stats.returns),
            "mean_return": self.stats.mean,
            "std_return": self.stats.std,
            "returns": list(self.stats.returns),
            "lengths": list(self.stats.lengths),
            "video": str(self.video) if self.video else None,
            "video_frames": self.video_frames,
        }


def model_policy(model: Any, stats: Any, deterministic: bool) -> Policy:
    """``model``'s actions for one observation, normalised by its frozen ``VecNormalize`` ``stats`` when given.

    The statistics are the run's own (``harness.agents.loading.load_stats``), so the model sees what
    its evaluation callback showed it during training.
    """
    if stats is None:
        return lambda obs: model.predict(obs, deterministic=deterministic)[0]
    return lambda obs: model.predict(stats.normalize_obs(obs), deterministic=deterministic)[0]


def evaluate(
    source: AgentSource,
    n_episodes: int = 10,
    *,
    seed: int = DEFAULT_SEED,
    deterministic: bool = True,
    env_overrides: dict[str, Any] | None = None,
    video: str | Path | None = None,
    video_episodes: int = 1,
    video_size: int = 256,
    video_max_frames: int | None = None,
    fps: int = 25,
    device: str = "auto",
) -> Evaluation:
    """Play ``n_episodes`` with the agent of ``source`` in the env it was trained in."""
    check_int("-n/--n-episodes", n_episodes)
    video_path = check_video_path(video) if video is not None else None
    env_kwargs = env_settings(source, env_overrides)
    model = load_model(source, device) if source.algo not in BASELINES else None
    stats = load_stats(source) if model is not None else None
    env = make_env(source, env_kwargs, video_size if video_path else None)
    try:
        policy: Policy
        if model is None:
            policy = baseline_policy(source.algo, env, seed)
        else:
            check_spaces(model, env, source)
            if stats is not None:
                from harness.config import normalization

                normalization.check_matches(stats, model, str(source.stats), source.origin, source.task)
            policy = model_policy(model, stats, deterministic)
        recorder = FrameRecorder(video_episodes, video_max_frames) if video_path else None
        stats = play_episodes(env, policy, n_episodes, seed, recorder)
    finally:
        env.close()
    frames = 0
    if video_path is not None and recorder is not None:
        write_video(recorder.frames, video_path, fps)
        frames = len(recorder.frames)
    given = tuple(sorted(env_overrides or {}))
    return Evaluation(source, stats, seed, deterministic, env_kwargs, video_path, frames, bool(env_overrides), given)


#: Env settings that change how frames are rendered, not what happens in an episode of a state-vector task.
RENDER_KEYS = {"render_quality", "render_size", "render_mode"}


def _differing(recorded: dict[str, Any], here: dict[str, Any]) -> list[str]:
    # The settings in which two evaluations' episodes can differ (not the video's rendering of a
    # state-vector task).
    ignored = RENDER_KEYS if str(here.get("observation")) == "features" else set()
    return sorted(k for k in {*recorded, *here} - ignored if recorded.get(k) != here.get(k))


def _override_note(result: Evaluation) -> str:
    # On a state-vector task the camera only films the video: saying the settings were
    # "overridden" would suggest the episodes changed, which render settings cannot do there.
    render_only = set(result.overridden_keys) <= RENDER_KEYS
    if render_only and str(result.env_kwargs.get("observation")) == "features":
        keys = ", ".join(result.overridden_keys)
        return f"--env-kwargs {keys}: the video's rendering only; the episodes are the same"
    return "overridden by --env-kwargs"


def report(result: Evaluation) -> str:
    """The lines printed for a human."""
    s = result.stats
    mode = "" if result.source.algo in BASELINES else ("deterministic, " if result.deterministic else "stochastic, ")
    lines = [
        f"{result.source.algo} on {result.source.task} ({result.source.origin}), "
        f"{mode}seeds {result.seed}..{result.seed + len(s.returns) - 1}",
        f"env settings: {result.env_kwargs} (from {result.source.settings_source or '--env-kwargs'}"
        + (f", {_override_note(result)})" if result.overridden else ")"),
        "returns: " + " ".join(f"{r:.2f}" for r in s.returns),
        f"mean {s.mean:.3f} std {s.std:.3f} over {len(s.returns)} episodes (mean length {np.mean(s.lengths):.0f} "
        f"agent steps = {np.mean(s.lengths) * int(result.env_kwargs.get('action_repeat', 1)):.0f} control steps)",
    ]
    if result.video:
        lines.append(f"video: {result.video} ({result.video_frames} frames)")
    note = recorded_note(result)
    if note:
        lines.append(note)
    return "\n".join(lines)


def recorded_note(result: Evaluation) -> str | None:
    """How this evaluation compares with the ``results.json`` a hub folder ships, or ``None`` without one.

    Replays of the recorded episodes match bitwise only on the kind of CPU that recorded them
    (contact dynamics amplify last-bit differences over an episode), so the note says which.
    """
    from harness.records import run_record

    folder = result.source.folder
    path = folder / "results.json" if folder is not None else None
    if path is None or not path.is_file():
        return None
    try:
        recorded = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        return f"{path} is not readable JSON ({exc}); nothing to compare these episodes with"
    if not isinstance(recorded, dict):
        return f"{path} does not hold a mapping; nothing to compare these episodes with"
    n = min(len(recorded.get("returns", [])), len(result.stats.returns))
    if recorded.get("seed") != result.seed or not n:
        mean = recorded.get("mean_return", float("nan"))
        return (
            f"results.json: {recorded.get('n_episodes')} other episodes (seed {recorded.get('seed')}), mean {mean:.3f}"
        )
    # The settings it replays and the episode lengths first: returns are often 0 on these tasks,
    # so equal returns alone say little (an action repeat of 4 instead of 2 halves the lengths).
    recorded_env = recorded.get("env_kwargs")
    differ = _differing(recorded_env, result.env_kwargs) if isinstance(recorded_env, dict) else []
    if isinstance(recorded_env, dict) and differ:
        here = result.env_kwargs
        shown = ", ".join(f"{k} {recorded_env.get(k)!r} there, {here.get(k)!r} here" for k in differ)
        return f"results.json: recorded with other env settings ({shown}); these episodes are not comparable"
    lengths = recorded.get("lengths")
    if isinstance(lengths, list) and list(lengths[:n]) != list(result.stats.lengths[:n]):
        return (
            f"results.json: the first {n} episodes last {sorted(set(result.stats.lengths[:n]))} agent steps here "
            f"and {sorted(set(lengths[:n]))} there: another model, settings or code"
        )
    same = np.allclose(recorded["returns"][:n], result.stats.returns[:n], rtol=0, atol=1e-6)
    then = recorded.get("eval_machine") or {}
    now = run_record.machine()

    def kind(m: dict[str, Any]) -> str:
        return f"{m.get('cpu', '?')} ({m.get('cpu_capability', '?')})"

    if same:
        return f"results.json: these {n} episodes match the recorded ones (recorded on {kind(then)})"
    where = (
        f"recorded on {kind(then)}, this machine is {kind(now)}: on another CPU kind the episodes differ and only "
        "the distribution of returns is comparable"
        if kind(then) != kind(now)
        else f"recorded on this CPU kind ({kind(now)}) and still different: another model, settings or code?"
    )
    then_mean = float(np.mean(recorded["returns"][:n]))
    return f"results.json: the first {n} episodes differ from the recorded ones (mean {then_mean:.3f}); {where}"
