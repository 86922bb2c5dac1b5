"""Exact, kill-safe resume of a training run, for every algorithm.

A run checkpoints at the first rollout boundary (``on_rollout_start``: the previous update is
done, nothing of the next rollout is collected) after every ``checkpoint_freq`` agent steps.
A checkpoint is a folder ``<run>/resume/ckpt-<steps>/`` with

- ``model.zip``: SB3's save (parameters, optimizer states, step and update counters, schedules);
- ``replay_buffer.pkl`` for off-policy algorithms (``FrameStackReplayBuffer`` included);
- ``state.pkl``: what SB3's save leaves out: python, numpy, torch (and CUDA) random states, the
  action space's and the action noise's state, the last observation and episode starts, the
  state of every env (training and evaluation), ``VecNormalize``'s running statistics and
  returns (``normalize``), the callbacks' state (evaluation history, best score, call counters)
  and the bytes of the monitor and ``evaluations.npz`` files.

An env's state is the start of its current episode (the seed, or the dm_env's random state just
before its unseeded reset) plus the actions taken since: :class:`EpisodeRecorder` records both,
and restoring replays them, which rebuilds every wrapper's state (frame stack, monitor sums)
exactly, since the physics is deterministic. Every file is fsynced, then ``resume/latest.yml``
is replaced atomically to name the new folder; only then are older folders deleted. A kill -9
at any instant leaves ``latest.yml`` naming a complete checkpoint (or no checkpoint at all).

Resuming builds the run as ``-i <ckpt>/model.zip`` would (rl-zoo loads the replay buffer beside
it), then :func:`restore` puts back everything else; the random states are set last, in
``on_training_start``, after everything ``learn()`` does before its loop. On CPU with one
thread, a run killed and resumed ends with the same parameters and monitor rows as a run that
was never interrupted (``tests/harness/sweeps/test_sweep.py``).
"""

from __future__ import annotations

import copy
import os
import pickle
import random
import shutil
import socket
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, EvalCallback
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper, VecNormalize, VecTransposeImage

from harness.cli.errors import HarnessError
from harness.config import normalization
from harness.records.run_record import atomic_write_bytes, fsync_dir, read_mapping, write_yaml

RESUME_DIR = "resume"
LATEST = "latest.yml"
#: Files of the run folder whose bytes a checkpoint keeps: rows written after the checkpoint
#: must not survive a resume (they would be written again).
KEPT_FILE_PATTERNS = ("*.monitor.csv", "evaluations.npz")


class ResumeError(HarnessError, RuntimeError):
    """A run cannot be resumed exactly (unsupported wrapper, diverging replay, bad checkpoint)."""


# --------------------------------------------------------------------------- files


def fsync_file(path: Path) -> None:
    """Flush a file's contents to disk."""
    with path.open("rb") as handle:
        os.fsync(handle.fileno())


# --------------------------------------------------------------------------- env state


def _find_monitor(env: gym.Env[Any, Any]) -> Monitor | None:
    while isinstance(env, gym.Wrapper):
        if isinstance(env, Monitor):
            return env
        env = env.env
    return None


class RecordEpisodes:
    """A picklable ``wrapper_class``: an optional user wrapper, then :class:`EpisodeRecorder` outside it.

    :param inner: the wrapper the hyperparameters asked for (``None``: none).
    """

    def __init__(self, inner: Any = None) -> None:
        self.inner = inner

    def __call__(self, env: gym.Env[Any, Any]) -> EpisodeRecorder:  # noqa: D102
        return EpisodeRecorder(self.inner(env) if self.inner is not None else env)


class EpisodeRecorder(gym.Wrapper[Any, Any, Any, Any]):
    """Remember how the current episode started and the actions taken since, to replay it.

    The outermost wrapper of every env the harness builds; it changes nothing it passes on.
    ``episode_snapshot()`` and ``restore_episode()`` are called through ``VecEnv.env_method``.
    """

    def __init__(self, env: gym.Env[Any, Any]) -> None:
        super().__init__(env)
        self._start: dict[str, Any] | None = None
        self._actions: list[np.ndarray] = []

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        """Reset, recording the seed or, for an unseeded reset, the random state it starts from."""
        start: dict[str, Any] = {"seed": seed, "options": options}
        if seed is None and self.env.has_wrapper_attr("rng_state"):
            start["rng"] = self.env.get_wrapper_attr("rng_state")()
        self._start = start
        self._actions = []
        return self.env.reset(seed=seed, options=options)

    def step(self, action: Any) -> tuple[Any, Any, bool, bool, dict[str, Any]]:
        """Step, recording the action."""
        self._actions.append(np.array(action, copy=True))
        return self.env.step(action)

    def episode_snapshot(self) -> dict[str, Any]:
        """The current episode's start and actions, plus the monitor's elapsed time."""
        monitor = _find_monitor(self.env)
        return {
            "start": self._start,
            "actions": [a.copy() for a in self._actions],
            "monitor_elapsed": None if monitor is None else time.time() - monitor.t_start,
        }

    def restore_episode(self, snapshot: dict[str, Any]) -> Any:
        """Replay a snapshot's episode start and actions; return the observation reached.

        :raises ResumeError: when there is no episode to replay or the replay ends an episode
            the original did not (the env is not deterministic).
        """
        start = snapshot["start"]
        if start is None:
            raise ResumeError("the checkpoint holds no episode start for this env (it was never reset)")
        if start["seed"] is None and "rng" in start:
            self.env.get_wrapper_attr("set_rng_state")(start["rng"])
        obs, _ = self.reset(seed=start["seed"], options=start["options"])
        for i, action in enumerate(snapshot["actions"]):
            obs, _, terminated, truncated, _ = self.step(action)
            if terminated or truncated:
                raise ResumeError(
                    f"replaying the checkpoint's episode ended it at action {i + 1} of {len(snapshot['actions'])}: "
                    "the env is not deterministic, so this run cannot be resumed exactly"
                )
        monitor = _find_monitor(self.env)
        if monitor is not None and snapshot["monitor_elapsed"] is not None:
            # Keep the monitor's "t" column increasing across the resume: reports order the
            # episodes of several monitor files by it.
            monitor.t_start = time.time() - snapshot["monitor_elapsed"]
        return obs


def _vec_wrappers(venv: VecEnv) -> list[VecEnvWrapper]:
    chain: list[VecEnvWrapper] = []
    while isinstance(venv, VecEnvWrapper):
        chain.append(venv)
        venv = venv.venv
    return chain


#: VecEnv wrappers whose state a checkpoint keeps (VecNormalize: its running statistics and returns).
SUPPORTED_VEC_WRAPPERS = (VecTransposeImage, VecNormalize)


def _check_vec_wrappers(venv: VecEnv) -> None:
    for wrapper in _vec_wrappers(venv):
        if not isinstance(wrapper, SUPPORTED_VEC_WRAPPERS):
            raise ResumeError(
                f"exact resume does not support the VecEnv wrapper {type(wrapper).__name__} (its state is not saved); "
                f"supported: {', '.join(cls.__name__ for cls in SUPPORTED_VEC_WRAPPERS)}"
            )


def _vec_normalize(venv: VecEnv) -> VecNormalize | None:
    found = [wrapper for wrapper in _vec_wrappers(venv) if isinstance(wrapper, VecNormalize)]
    if len(found) > 1:
        raise ResumeError("exact resume supports one VecNormalize per env, found several")
    return found[0] if found else None


def snapshot_vec_env(venv: VecEnv) -> list[dict[str, Any]]:
    """The state of every env of ``venv`` (see :class:`EpisodeRecorder`)."""
    _check_vec_wrappers(venv)
    snapshots: list[dict[str, Any]] = venv.env_method("episode_snapshot")
    return snapshots


def restore_vec_env(
    venv: VecEnv, snapshots: list[dict[str, Any]], normalize_state: dict[str, Any] | None = None
) -> Any:
    """Put every env of ``venv`` back into a snapshot's state; return the batched observation.

    ``venv.reset()`` first uses up the seeds SB3 set for the next reset (they were used long
    ago in the original run), through the public API. The episodes are replayed below the
    VecEnv wrappers; a ``VecNormalize`` then gets the checkpoint's statistics back
    (``normalize_state``: the reset and nothing else touched them), and the observation is
    normalised and transposed as the wrappers would have.

    :raises ResumeError: when ``venv`` normalises and ``normalize_state`` is missing, or the reverse.
    """
    _check_vec_wrappers(venv)
    vec_normalize = _vec_normalize(venv)
    if (vec_normalize is None) != (normalize_state is None):
        have = "normalises" if vec_normalize is not None else "does not normalise"
        raise ResumeError(f"this run {have} observations (VecNormalize) and the checkpoint does not match")
    if len(snapshots) != venv.num_envs:
        raise ResumeError(f"the checkpoint has {len(snapshots)} envs, this run {venv.num_envs}")
    never_reset = [snap["start"] is None for snap in snapshots]
    if all(never_reset):
        return None  # an evaluation env before the first evaluation: leave it as built
    if any(never_reset):
        raise ResumeError("the checkpoint has envs that were never reset beside envs that were")
    venv.reset()
    per_env = [venv.env_method("restore_episode", snap, indices=[i])[0] for i, snap in enumerate(snapshots)]
    obs: Any
    if isinstance(per_env[0], dict):
        obs = {key: np.stack([o[key] for o in per_env]) for key in per_env[0]}
    else:
        obs = np.stack(per_env)
    if vec_normalize is not None and normalize_state is not None:
        normalization.set_state(vec_normalize, normalize_state)
    for wrapper in reversed(_vec_wrappers(venv)):
        if isinstance(wrapper, VecNormalize):
            obs = wrapper.normalize_obs(obs)
        elif isinstance(wrapper, VecTransposeImage):
            obs = wrapper.transpose_observations(obs)
    return obs


# --------------------------------------------------------------------------- callback state

_EVAL_FIELDS = (
    "evaluations_results",
    "evaluations_timesteps",
    "evaluations_length",
    "evaluations_successes",
    "_is_success_buffer",
    "best_mean_reward",
    "last_mean_reward",
)


def _callback_state(callback: BaseCallback) -> dict[str, Any]:
    state: dict[str, Any] = {"type": type(callback).__name__, "n_calls": callback.n_calls}
    if isinstance(callback, EvalCallback):
        state.update({name: getattr(callback, name) for name in _EVAL_FIELDS})
        state["eval_env"] = snapshot_vec_env(callback.eval_env)
        eval_normalize = _vec_normalize(callback.eval_env)
        state["eval_normalize"] = None if eval_normalize is None else normalization.state_of(eval_normalize)
    return state


def _restore_callback(callback: BaseCallback, state: dict[str, Any]) -> None:
    if type(callback).__name__ != state["type"]:
        raise ResumeError(
            f"the checkpoint's callback {state['type']} does not match this run's {type(callback).__name__}"
        )
    callback.n_calls = state["n_calls"]
    if isinstance(callback, EvalCallback):
        for name in _EVAL_FIELDS:
            setattr(callback, name, state[name])
        restore_vec_env(callback.eval_env, state["eval_env"], state.get("eval_normalize"))


def _random_states(model: BaseAlgorithm) -> dict[str, Any]:
    return {
        "python": random.getstate(),
        "numpy": np.random.get_state(),
        "torch": torch.get_rng_state(),
        "cuda": torch.cuda.get_rng_state_all() if torch.cuda.is_available() else None,
        "action_space": model.action_space.np_random.bit_generator.state,
        "action_noise": getattr(model, "action_noise", None),
    }


def _set_random_states(model: BaseAlgorithm, states: dict[str, Any]) -> None:
    random.setstate(states["python"])
    np.random.set_state(states["numpy"])
    torch.set_rng_state(states["torch"])
    if states["cuda"] is not None and torch.cuda.is_available():
        torch.cuda.set_rng_state_all(states["cuda"])
    model.action_space.np_random.bit_generator.state = states["action_space"]
    if hasattr(model, "action_noise"):
        model.action_noise = states["action_noise"]


# --------------------------------------------------------------------------- checkpoints


def _pickles_everything(buffer: Any) -> bool:
    # SB3's buffers have no __getstate__ of their own (FrameStackReplayBuffer compacts itself).
    own = getattr(type(buffer), "__getstate__", None)
    return own is None or own is getattr(object, "__getstate__", None)


def save_replay_buffer(buffer: Any, path: Path) -> None:
    """Pickle a replay buffer, leaving out the slots never written.

    SB3's ``ReplayBuffer`` preallocates ``buffer_size`` rows and pickles them all (a 1e6 buffer
    of 50-float observations is 400 MB of mostly zeros, every checkpoint); the unwritten rows
    are dropped here and restored as zeros by :func:`expand_replay_buffer`.
    """
    if _pickles_everything(buffer) and not buffer.full:
        clone = copy.copy(buffer)
        names = [
            name
            for name, value in vars(buffer).items()
            if isinstance(value, np.ndarray) and value.shape[:1] == (buffer.buffer_size,)
        ]
        for name in names:
            setattr(clone, name, getattr(buffer, name)[: buffer.pos])
        clone._compacted = (buffer.buffer_size, names)
        buffer = clone
    with path.open("wb") as handle:
        pickle.dump(buffer, handle, protocol=pickle.HIGHEST_PROTOCOL)


def expand_replay_buffer(buffer: Any) -> None:
    """Undo :func:`save_replay_buffer`'s compaction in a loaded buffer (in place)."""
    compacted = vars(buffer).pop("_compacted", None)
    if compacted is None:
        return
    size, names = compacted
    for name in names:
        stored = getattr(buffer, name)
        full = np.zeros((size, *stored.shape[1:]), dtype=stored.dtype)
        full[: len(stored)] = stored
        setattr(buffer, name, full)


def latest_checkpoint(run_folder: Path) -> Path | None:
    """The complete checkpoint folder named by ``resume/latest.yml``, or ``None``.

    :raises ResumeError: when ``latest.yml`` names a folder that is missing or incomplete
        (a checkpoint is only named once all its files are on disk, so this means tampering).
    """
    pointer = run_folder / RESUME_DIR / LATEST
    if not pointer.is_file():
        return None
    record = read_mapping(pointer)
    folder = run_folder / RESUME_DIR / str(record.get("checkpoint"))
    if not (folder / "model.zip").is_file() or not (folder / "state.pkl").is_file():
        raise ResumeError(f"{pointer} names {folder.name!r}, which is missing or incomplete")
    return folder


def clean_stale_checkpoints(run_folder: Path) -> None:
    """Delete checkpoint folders that ``latest.yml`` names neither as newest nor as previous.

    Those are left by a kill mid-write. The previous checkpoint is kept until the next one is
    complete, so a newest checkpoint damaged on disk still leaves one to resume from.
    """
    resume = run_folder / RESUME_DIR
    if not resume.is_dir():
        return
    keep = latest_checkpoint(run_folder)
    pointer = read_mapping(resume / LATEST) if (resume / LATEST).is_file() else {}
    previous = resume / str(pointer["previous"]) if pointer.get("previous") else None
    for child in resume.iterdir():
        if child.is_dir() and child not in (keep, previous):
            shutil.rmtree(child)
        elif child.is_file() and child.name != LATEST:
            child.unlink()


def _sizes(folder: Path) -> dict[str, int]:
    return {path.name: path.stat().st_size for path in sorted(folder.iterdir()) if path.is_file()}


def _check_checkpoint(folder: Path, sizes: dict[str, int] | None) -> dict[str, Any]:
    """Verify a checkpoint folder and return its state; raise ResumeError saying what is wrong."""
    import zipfile

    if not (folder / "model.zip").is_file() or not (folder / "state.pkl").is_file():
        raise ResumeError(f"{folder.name} is missing or incomplete")
    for name, size in (sizes or {}).items():
        found = (folder / name).stat().st_size if (folder / name).is_file() else None
        if found != size:
            raise ResumeError(f"{folder.name}/{name} has {found} bytes, {size} were written")
    try:
        with zipfile.ZipFile(folder / "model.zip") as archive:
            bad = archive.testzip()
        if bad is not None:
            raise ResumeError(f"{folder.name}/model.zip: {bad} is damaged")
        return load_state(folder)
    except (zipfile.BadZipFile, pickle.UnpicklingError, EOFError, OSError, ValueError, AttributeError) as exc:
        raise ResumeError(f"{folder.name} is damaged ({type(exc).__name__}: {exc})") from None


def usable_checkpoint(run_folder: Path) -> tuple[Path, dict[str, Any]] | None:
    """The newest checkpoint that verifies (sizes, zip, state), with its state; ``None`` when there is none.

    When the newest is damaged (a disk error cut a file short), the previous one is used and a
    line on stderr says so; the run then trains again the steps between the two.

    :raises ResumeError: when checkpoints exist but none verifies: never a silent fresh start.
    """
    import sys

    pointer_path = run_folder / RESUME_DIR / LATEST
    if not pointer_path.is_file():
        return None
    pointer = read_mapping(pointer_path)
    candidates = [(str(pointer.get("checkpoint")), pointer.get("sizes"))]
    if pointer.get("previous"):
        candidates.append((str(pointer["previous"]), pointer.get("previous_sizes")))
    problems = []
    for name, sizes in candidates:
        folder = run_folder / RESUME_DIR / name
        try:
            state = _check_checkpoint(folder, sizes)
        except ResumeError as exc:
            problems.append(str(exc))
            continue
        if problems:
            print(f"checkpoint {problems[0]}; resuming from the previous one, {name}", file=sys.stderr, flush=True)
        return folder, state
    raise ResumeError(f"no usable checkpoint in {run_folder / RESUME_DIR}: " + "; ".join(problems))


def load_state(checkpoint: Path) -> dict[str, Any]:
    """Read a checkpoint's ``state.pkl`` (written by this project; never load one from elsewhere)."""
    with (checkpoint / "state.pkl").open("rb") as handle:
        state: dict[str, Any] = pickle.load(handle)
    return state


def restore_run_files(run_folder: Path, state: dict[str, Any]) -> None:
    """Put the monitor and evaluation files back as they were at the checkpoint.

    Call before the envs are built: the monitor then appends to the restored file.
    """
    for pattern in KEPT_FILE_PATTERNS:
        for path in run_folder.glob(pattern):
            if path.name not in state["files"]:
                path.unlink()
    for name, data in state["files"].items():
        atomic_write_bytes(run_folder / name, data)


class ResumeCallback(BaseCallback):
    """Write checkpoints at rollout boundaries; stop cleanly when asked; resume exactly.

    :param run_folder: the run folder (checkpoints go to ``<run_folder>/resume/``).
    :param checkpoint_freq: agent steps between checkpoints.
    :param callbacks: the run's other callbacks, whose state a checkpoint keeps (in this order).
    :param heartbeat_s: seconds between writes of ``progress.yml`` (step count and speed).
    """

    def __init__(
        self, run_folder: Path, checkpoint_freq: int, callbacks: list[BaseCallback], heartbeat_s: float = 20.0
    ) -> None:
        super().__init__(verbose=0)
        self.run_folder = Path(run_folder)
        self.checkpoint_freq = checkpoint_freq
        self.tracked = callbacks
        self.heartbeat_s = heartbeat_s
        self.next_checkpoint = checkpoint_freq
        self.stop_requested = False
        #: Stop requests received: the second stops at once, without a checkpoint.
        self.stop_count = 0
        self.stopped_at_checkpoint = False
        self.restore_states: dict[str, Any] | None = None
        #: Seconds trained before this process started (from the checkpoint), for speeds and ETAs.
        self.elapsed_before = 0.0
        self._segment_start = time.time()
        self._segment_steps = 0
        self._last_heartbeat = 0.0

    # -- stopping: a signal handler calls request_stop(). Every algorithm runs on to its next
    # -- rollout boundary (on-policy: the end of the current rollout and its update) and
    # -- checkpoints there, so a clean stop loses no step; a second request stops at once.
    def request_stop(self) -> None:
        """Stop training at the next safe point (called from a signal handler); a second call stops now."""
        self.stop_requested = True
        self.stop_count += 1

    def _on_training_start(self) -> None:
        self._segment_start = time.time()
        self._segment_steps = self.num_timesteps
        if self.restore_states is not None:
            # Last of all: learn() has done everything it does before its loop (action noise
            # reset included), so the random streams continue exactly where they stopped.
            _set_random_states(self.model, self.restore_states)
            self.restore_states = None

    def _on_rollout_start(self) -> None:
        if self.model.num_timesteps >= self.next_checkpoint or self.stop_requested:
            self.save()
            self.stopped_at_checkpoint = self.stop_requested
            freq = self.checkpoint_freq
            self.next_checkpoint = (self.model.num_timesteps // freq + 1) * freq

    def _on_step(self) -> bool:
        now = time.time()
        if now - self._last_heartbeat >= self.heartbeat_s:
            self.write_progress()
        return not (self.stop_requested and (self.stopped_at_checkpoint or self.stop_count >= 2))

    def elapsed(self) -> float:
        """Training seconds so far, over every segment of the run."""
        return self.elapsed_before + time.time() - self._segment_start

    def write_progress(self) -> None:
        """Write ``progress.yml``: steps, speed of this segment, when (read by ``sweep status``)."""
        now = time.time()
        self._last_heartbeat = now
        seconds = max(now - self._segment_start, 1e-9)
        write_yaml(
            self.run_folder / "progress.yml",
            {
                "num_timesteps": int(self.model.num_timesteps),
                "steps_per_s": round((self.model.num_timesteps - self._segment_steps) / seconds, 2),
                "elapsed_s": round(self.elapsed(), 1),
                "updated_at": now,
                "host": socket.gethostname(),
                "pid": os.getpid(),
            },
        )

    def save(self) -> Path:
        """Write a checkpoint of the model and everything else this run needs to continue."""
        model = self.model
        steps = int(model.num_timesteps)
        resume = self.run_folder / RESUME_DIR
        resume.mkdir(exist_ok=True)
        folder = resume / f"ckpt-{steps:012d}"
        if folder.exists():
            shutil.rmtree(folder)
        folder.mkdir()
        vec_normalize = _vec_normalize(model.get_env())  # type: ignore[arg-type]
        files = {}
        for pattern in KEPT_FILE_PATTERNS:
            for path in sorted(self.run_folder.glob(pattern)):
                files[path.name] = path.read_bytes()
        state = {
            "num_timesteps": steps,
            "random": _random_states(model),
            "last_obs": model._last_obs,
            "last_episode_starts": model._last_episode_starts,
            "last_original_obs": getattr(model, "_last_original_obs", None),
            "episode_num": model._episode_num,
            "train_env": snapshot_vec_env(model.get_env()),  # type: ignore[arg-type]
            "normalize": None if vec_normalize is None else normalization.state_of(vec_normalize),
            "callbacks": [_callback_state(cb) for cb in self.tracked],
            "next_checkpoint": (steps // self.checkpoint_freq + 1) * self.checkpoint_freq,
            "elapsed_s": self.elapsed(),
            "files": files,
        }
        model.save(folder / "model.zip")
        written = [folder / "model.zip"]
        if isinstance(model, OffPolicyAlgorithm) and model.replay_buffer is not None:
            save_replay_buffer(model.replay_buffer, folder / "replay_buffer.pkl")
            written.append(folder / "replay_buffer.pkl")
        with (folder / "state.pkl").open("wb") as handle:
            pickle.dump(state, handle, protocol=pickle.HIGHEST_PROTOCOL)
        written.append(folder / "state.pkl")
        for path in written:
            fsync_file(path)
        fsync_dir(folder)
        # The previous checkpoint stays until this one is complete; latest.yml names both, with
        # the byte size of each file, so a file cut short later is detected on resume.
        old = read_mapping(resume / LATEST) if (resume / LATEST).is_file() else {}
        previous = old.get("checkpoint") if old.get("checkpoint") != folder.name else old.get("previous")
        record: dict[str, Any] = {
            "checkpoint": folder.name,
            "num_timesteps": steps,
            "written_at": time.time(),
            "sizes": _sizes(folder),
        }
        if previous and (resume / str(previous)).is_dir():
            record["previous"] = previous
            record["previous_sizes"] = (
                old.get("sizes") if previous == old.get("checkpoint") else old.get("previous_sizes")
            )
        write_yaml(resume / LATEST, record)
        clean_stale_checkpoints(self.run_folder)
        self.write_progress()
        return folder


def restore(
    model: BaseAlgorithm, callbacks: list[BaseCallback], resume_callback: ResumeCallback, state: dict[str, Any]
) -> None:
    """Put a model built from a checkpoint's ``model.zip`` back into the checkpoint's state.

    :param model: the loaded model, with its envs (already wrapped as the run wraps them).
    :param callbacks: the run's callbacks, in the order the checkpoint recorded them.
    :param resume_callback: receives the random states to set when training starts.
    :param state: the checkpoint's ``state.pkl``.
    :raises ResumeError: when the run does not match the checkpoint.
    """
    if int(model.num_timesteps) != state["num_timesteps"]:
        raise ResumeError(f"model.zip is at step {model.num_timesteps}, state.pkl at {state['num_timesteps']}")
    if len(callbacks) != len(state["callbacks"]):
        raise ResumeError(f"the checkpoint has {len(state['callbacks'])} callbacks, this run {len(callbacks)}")
    env = model.get_env()
    if env is None:
        raise ResumeError("the model has no env to restore")
    if isinstance(model, OffPolicyAlgorithm):
        if model.replay_buffer is None or (model.replay_buffer.size() == 0 and state["num_timesteps"] > 0):
            raise ResumeError("the checkpoint's replay buffer was not loaded")
        expand_replay_buffer(model.replay_buffer)
    # The replayed observation and the saved one must agree: a cheap end-to-end check.
    obs = restore_vec_env(env, state["train_env"], state.get("normalize"))
    if not _same_obs(obs, state["last_obs"]):
        raise ResumeError("replaying the checkpoint's episodes gave other observations than it saved")
    model._last_obs = state["last_obs"]
    model._last_episode_starts = state["last_episode_starts"]
    if state["last_original_obs"] is not None:
        model._last_original_obs = state["last_original_obs"]
    model._episode_num = state["episode_num"]
    for callback, cb_state in zip(callbacks, state["callbacks"], strict=True):
        _restore_callback(callback, cb_state)
    resume_callback.next_checkpoint = state["next_checkpoint"]
    resume_callback.elapsed_before = state["elapsed_s"]
    resume_callback.restore_states = state["random"]


def _same_obs(a: Any, b: Any) -> bool:
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    return bool(np.array_equal(a, b))
