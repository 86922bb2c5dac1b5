"""A replay buffer for frame-stacked observations that stores each frame once.

SB3's ``ReplayBuffer`` keeps ``obs`` and ``next_obs`` per transition: two full stacks, 127,008 B
for a 9x84x84 uint8 observation. Consecutive stacks share all but one frame, so
:class:`FrameStackReplayBuffer` keeps one ring of single frames and, per transition, the indices
of the frames that make up its observation; stacks are rebuilt when a batch is sampled. A
transition then costs one 3x84x84 frame (21,168 B) plus a few dozen bytes, and one extra frame
per episode start (the first frame, repeated in the reset stack, is stored once).

Samples are exactly what a buffer storing full stacks would give (the tests check it):

- Each ``add`` checks that ``next_obs`` is ``obs`` shifted by one frame; an env that does not
  stack frames as declared (``frame_stack``) raises instead of being stored wrongly.
- An observation that does not continue the previous ``next_obs`` of its env (an episode start
  after a done, or a reset between two ``learn`` calls) starts a new segment: its frames are
  stored, and the previous transition is marked as a segment end, so no n-step window crosses
  it (a reset without a done bootstraps there, like a truncation). :meth:`mark_segment_ends`
  declares a reset explicitly (DrQ-v2 does at each ``learn`` that resets the envs), for the
  case of a reset whose pixels happen to continue the previous stack.

n-step returns follow the DrQ-v2 reference: only full windows of ``n_steps`` transitions inside
one episode are sampled (never across an episode end); the return is ``sum_i gamma^i r_i``, the
bootstrap discount ``gamma^n``, and ``dones`` is 1 only when the window ends in a termination (a
time-limit truncation bootstraps, with ``handle_timeout_termination``). The last ``n - 1``
transitions of an episode are therefore never the first of a window, as in the reference; SB3's
``NStepReplayBuffer`` instead shortens those windows. Unlike the reference (which loads only
finished episodes), a window can be sampled as soon as all its transitions are stored. With
``n_steps=1`` every stored transition is sampled, exactly as SB3's ``ReplayBuffer``, and
``discounts`` is None so SAC/TD3/DDPG use their own ``gamma``.

Works as ``replay_buffer_class`` for SB3's SAC/TD3/DDPG as well as DrQ-v2 (pass
``replay_buffer_kwargs={"frame_stack": 3}`` and, for n-step returns, ``n_steps`` and ``gamma``).
It pickles (``save_replay_buffer``/``load_replay_buffer``) without the unfilled part.
"""

from __future__ import annotations

import warnings
from typing import Any, cast

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import BaseBuffer, ReplayBuffer
from stable_baselines3.common.preprocessing import is_image_space_channels_first
from stable_baselines3.common.type_aliases import ReplayBufferSamples
from stable_baselines3.common.vec_env import VecNormalize

from drqv2.errors import DrQV2ConfigError, check_int, did_you_mean

#: Rejection rounds before :meth:`FrameStackReplayBuffer.sample` falls back to listing every
#: valid index (only when valid transitions are rare, e.g. in a nearly empty buffer).
_REJECTION_ROUNDS = 8


def _positive_int(name: str, value: object, minimum: int = 1) -> int:
    return check_int(f"replay_buffer_kwargs {name}", value, minimum)


def _true_or_false(name: str, value: object) -> bool:
    if not isinstance(value, bool):
        raise DrQV2ConfigError(f"replay_buffer_kwargs {name} must be true or false, got {value!r}")
    return value


#: The keyword arguments a ``replay_buffer_kwargs`` mapping may give the frame-stack buffer (the
#: algorithm passes the others: sizes, spaces, device, number of envs).
BUFFER_KWARGS = (
    "handle_timeout_termination",
    "frame_stack",
    "n_steps",
    "gamma",
    "stack_axis",
    "extra_frames",
    "pin_memory",
)


def check_buffer_kwargs(kwargs: object) -> dict[str, object]:
    """Validate ``replay_buffer_kwargs`` for :class:`FrameStackReplayBuffer` before anything is built.

    Checks the names and the values that need no spaces (the rest is checked on construction).

    :raises DrQV2ConfigError: for a non-mapping, an unknown key (with "did you mean") or a bad value.
    """
    if not isinstance(kwargs, dict):
        raise DrQV2ConfigError(f"replay_buffer_kwargs must be a mapping, got {kwargs!r}")
    for key, value in kwargs.items():
        if key not in BUFFER_KWARGS:
            raise DrQV2ConfigError(
                f"unknown replay_buffer_kwargs key {key!r} for FrameStackReplayBuffer."
                f"{did_you_mean(str(key), BUFFER_KWARGS)} Allowed: {', '.join(BUFFER_KWARGS)}"
            )
        if key in ("frame_stack", "n_steps"):
            _positive_int(key, value)
        elif key == "extra_frames" and value is not None:
            _positive_int(key, value, minimum=0)
        elif key in ("handle_timeout_termination", "pin_memory"):
            _true_or_false(key, value)
        elif key == "stack_axis" and value is not None:
            check_int("replay_buffer_kwargs stack_axis", value, None)
        elif key == "gamma" and value is not None and not _is_discount(value):
            raise DrQV2ConfigError(f"replay_buffer_kwargs gamma must be a number in (0, 1], got {value!r}")
    return kwargs


def _is_discount(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and 0.0 < value <= 1.0


def _available_memory() -> int | None:
    # Linux's estimate of memory available without swapping (page cache counts as available).
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        return None  # not Linux: no check, as SB3 without psutil
    return None


def _warn_if_too_large(nbytes: int) -> None:
    # As SB3's buffers: np.zeros only reserves memory, so a buffer too large for the machine
    # would fail (or swap) only once it fills, hours into a run.
    available = _available_memory()
    if available is not None and nbytes > available:
        warnings.warn(
            f"the replay buffer's frames need {nbytes / 1e9:.1f} GB once full, more than the "
            f"{available / 1e9:.1f} GB of memory available now; lower buffer_size",
            stacklevel=3,
        )


class FrameStackReplayBuffer(ReplayBuffer):
    """Replay of frame-stacked observations, one stored frame per transition, with n-step returns.

    :param buffer_size: the number of transitions kept (over all envs, as SB3 counts).
    :param observation_space: a ``Box`` whose ``stack_axis`` holds ``frame_stack`` frames.
    :param action_space: the action space.
    :param device: where sampled tensors go.
    :param n_envs: the number of parallel envs.
    :param optimize_memory_usage: must be False (this buffer is the memory optimisation).
    :param handle_timeout_termination: bootstrap through time-limit truncations
        (``TimeLimit.truncated`` in ``infos``), as SB3's buffers do.
    :param frame_stack: how many frames each observation stacks (the env's ``frame_stack``).
    :param n_steps: the n of n-step returns (1: plain one-step transitions).
    :param gamma: the discount of the n-step return; required when ``n_steps > 1``.
    :param stack_axis: the observation axis frames are concatenated on; default: the channel
        axis (0 for channel-first images, else the last axis).
    :param extra_frames: frame slots beyond one per transition, for episode starts (default
        ``buffer_size // 32``: enough for episodes of 32+ steps). When episodes are shorter, the
        oldest transitions lose their frames before their slot is reused and are not sampled.
    :param pin_memory: gather the observation stacks of a batch into page-locked host memory and
        copy them to the CUDA device with ``non_blocking`` (needs a CUDA ``device``); see
        :meth:`_to_device_pinned`. Batches are the same as without it.
    :raises DrQV2ConfigError: for unsupported spaces or settings.
    """

    frames: np.ndarray
    obs_frame_ids: np.ndarray
    next_frame_ids: np.ndarray
    segment_ends: np.ndarray

    def __init__(
        self,
        buffer_size: int,
        observation_space: spaces.Space[Any],
        action_space: spaces.Space[Any],
        device: th.device | str = "auto",
        n_envs: int = 1,
        optimize_memory_usage: bool = False,
        handle_timeout_termination: bool = True,
        frame_stack: int = 3,
        n_steps: int = 1,
        gamma: float | None = None,
        stack_axis: int | None = None,
        extra_frames: int | None = None,
        pin_memory: bool = False,
    ) -> None:
        if not isinstance(observation_space, spaces.Box):
            raise DrQV2ConfigError(f"FrameStackReplayBuffer needs Box observations, got {observation_space}")
        if optimize_memory_usage:
            raise DrQV2ConfigError(
                "FrameStackReplayBuffer already stores each frame once; set optimize_memory_usage=False"
            )
        # ReplayBuffer.__init__ would allocate two full-stack arrays; only the base is needed.
        BaseBuffer.__init__(self, buffer_size, observation_space, action_space, device, n_envs=n_envs)
        self.buffer_size = max(_positive_int("buffer_size", buffer_size) // n_envs, 1)
        self.optimize_memory_usage = False
        self.handle_timeout_termination = handle_timeout_termination
        self.frame_stack = _positive_int("frame_stack", frame_stack)
        self.n_steps = _positive_int("n_steps", n_steps)
        if self.n_steps > 1 and (gamma is None or not 0.0 < gamma <= 1.0):
            raise DrQV2ConfigError(f"replay_buffer_kwargs gamma must be in (0, 1] when n_steps > 1, got {gamma!r}")
        self.gamma = gamma

        shape = self.obs_shape
        if stack_axis is None:
            channel_first = len(shape) == 3 and is_image_space_channels_first(observation_space)
            stack_axis = 0 if channel_first else len(shape) - 1
        if not -len(shape) <= stack_axis < len(shape):
            raise DrQV2ConfigError(f"stack_axis {stack_axis} is out of range for observations of shape {shape}")
        self.stack_axis = stack_axis % len(shape)
        stacked = shape[self.stack_axis]
        if stacked % self.frame_stack:
            raise DrQV2ConfigError(
                f"observations have {stacked} entries on axis {self.stack_axis}, not divisible into "
                f"frame_stack={self.frame_stack} frames; set replay_buffer_kwargs frame_stack to the env's"
            )
        rest = tuple(s for i, s in enumerate(shape) if i != self.stack_axis)
        # Frames are kept with the stack axis first: (per-frame channels, *other axes).
        self.frame_shape = (stacked // self.frame_stack, *rest)

        transitions = self.buffer_size * n_envs
        if extra_frames is None:
            extra_frames = transitions // 32 + self.frame_stack
        self.n_frames = transitions + _positive_int("extra_frames", extra_frames, minimum=0) + self.frame_stack
        frame_bytes = int(np.prod(self.frame_shape)) * np.dtype(observation_space.dtype).itemsize
        _warn_if_too_large(self.n_frames * frame_bytes)  # before numpy reserves it
        self.frames = np.zeros((self.n_frames, *self.frame_shape), dtype=observation_space.dtype)
        # Frame ids count every frame ever written (int64, never wraps); slot = id % n_frames.
        self.obs_frame_ids = np.zeros((self.buffer_size, n_envs, self.frame_stack), dtype=np.int64)
        self.next_frame_ids = np.zeros((self.buffer_size, n_envs), dtype=np.int64)
        self.actions = np.zeros(
            (self.buffer_size, n_envs, self.action_dim), dtype=self._maybe_cast_dtype(action_space.dtype)
        )
        self.rewards = np.zeros((self.buffer_size, n_envs), dtype=np.float32)
        self.dones = np.zeros((self.buffer_size, n_envs), dtype=np.float32)
        self.timeouts = np.zeros((self.buffer_size, n_envs), dtype=np.float32)
        # A done, or a discontinuity found at the next add: no n-step window runs past it.
        self.segment_ends = np.zeros((self.buffer_size, n_envs), dtype=bool)
        self.frames_written = 0
        # Per env: the frame ids of the latest next_obs, and whether there is one.
        self._last_next_ids = np.zeros((n_envs, self.frame_stack), dtype=np.int64)
        self._has_last = np.zeros(n_envs, dtype=bool)
        if _true_or_false("pin_memory", pin_memory) and self.device.type != "cuda":
            raise DrQV2ConfigError(
                f"replay_buffer_kwargs pin_memory: true needs a CUDA device, got device {self.device}; "
                "set pin_memory: false (the default)"
            )
        self.pin_memory = pin_memory
        self._staging = _PinnedStaging()

    # ------------------------------------------------------------------ storage

    @property
    def nbytes(self) -> int:
        """Bytes held by the buffer's arrays (allocated capacity, not the filled part)."""
        arrays = (
            self.frames,
            self.obs_frame_ids,
            self.next_frame_ids,
            self.actions,
            self.rewards,
            self.dones,
            self.timeouts,
            self.segment_ends,
        )
        return int(sum(a.nbytes for a in arrays))

    def _as_frames(self, obs: np.ndarray) -> np.ndarray:
        # (n_envs, *obs_shape) -> (n_envs, frame_stack, *frame_shape), a view where possible.
        moved = np.moveaxis(obs, 1 + self.stack_axis, 1)
        return moved.reshape(self.n_envs, self.frame_stack, *self.frame_shape)

    def _write_frame(self, frame: np.ndarray) -> int:
        frame_id = self.frames_written
        self.frames[frame_id % self.n_frames] = frame
        self.frames_written += 1
        return frame_id

    def _start_segment(self, frames: np.ndarray) -> np.ndarray:
        # Store a stack's frames; equal neighbours (the repeated first frame at a reset) once.
        ids = np.empty(self.frame_stack, dtype=np.int64)
        for i in range(self.frame_stack):
            if i > 0 and np.array_equal(frames[i], frames[i - 1]):
                ids[i] = ids[i - 1]
            else:
                ids[i] = self._write_frame(frames[i])
        return ids

    def _frames_by_id(self, ids: np.ndarray) -> np.ndarray:
        frames: np.ndarray = self.frames[ids % self.n_frames]
        return frames

    def add(
        self,
        obs: np.ndarray,
        next_obs: np.ndarray,
        action: np.ndarray,
        reward: np.ndarray,
        done: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:
        """Store one step of every env (SB3's ``ReplayBuffer.add`` signature).

        :param obs: the stacked observations, ``(n_envs, *obs_shape)``.
        :param next_obs: the next stacked observations (the terminal one when ``done``).
        :param action: the (scaled) actions.
        :param reward: the rewards.
        :param done: terminated or truncated, per env.
        :param infos: per-env info dicts; ``TimeLimit.truncated`` marks a time limit.
        :raises ValueError: when ``next_obs`` is not ``obs`` shifted by one frame.
        """
        obs_frames = self._as_frames(np.asarray(obs).reshape(self.n_envs, *self.obs_shape))
        next_frames = self._as_frames(np.asarray(next_obs).reshape(self.n_envs, *self.obs_shape))
        if not np.array_equal(next_frames[:, :-1], obs_frames[:, 1:]):
            raise ValueError(
                f"next_obs is not obs shifted by one frame: the env does not stack frame_stack={self.frame_stack} "
                f"frames on axis {self.stack_axis}; set replay_buffer_kwargs frame_stack to the env's frame_stack"
            )
        pos = self.pos
        previous = (pos - 1) % self.buffer_size
        for env in range(self.n_envs):
            ids = self._last_next_ids[env] if self._has_last[env] else None
            if ids is None or not np.array_equal(self._frames_by_id(ids), obs_frames[env]):
                if self._has_last[env]:
                    self.segment_ends[previous, env] = True  # a reset without a done: no window crosses it
                ids = self._start_segment(obs_frames[env])
            self.obs_frame_ids[pos, env] = ids
            new_id = self._write_frame(next_frames[env, -1])
            self.next_frame_ids[pos, env] = new_id
            self._last_next_ids[env, :-1] = ids[1:]
            self._last_next_ids[env, -1] = new_id
            self._has_last[env] = True
        self.actions[pos] = np.asarray(action).reshape(self.n_envs, self.action_dim)
        self.rewards[pos] = np.asarray(reward)
        self.dones[pos] = np.asarray(done)
        self.segment_ends[pos] = np.asarray(done, dtype=bool)
        if self.handle_timeout_termination:
            self.timeouts[pos] = np.array([info.get("TimeLimit.truncated", False) for info in infos])
        self.pos += 1
        if self.pos == self.buffer_size:
            self.full = True
            self.pos = 0

    def mark_segment_ends(self) -> None:
        """Declare that the envs were reset: the next ``add`` starts new segments.

        ``add`` finds a reset by itself when the new observation does not continue the last
        ``next_obs``; this also covers a reset that happens to render the very same pixels.
        DrQ-v2 calls it whenever ``learn`` resets the envs.
        """
        if self.pos or self.full:
            previous = (self.pos - 1) % self.buffer_size
            self.segment_ends[previous] |= self._has_last
        self._has_last[:] = False

    def reset(self) -> None:
        """Empty the buffer (the arrays are kept)."""
        super().reset()
        self.frames_written = 0
        self._has_last[:] = False
        self.segment_ends[:] = False

    # ------------------------------------------------------------------ sampling

    def _filled(self) -> int:
        return (self.buffer_size if self.full else self.pos) * self.n_envs

    def is_valid(self, flat_indices: np.ndarray) -> np.ndarray:
        """Whether each flat index (``slot * n_envs + env``) starts a sampleable transition.

        Valid: the slot is filled, its frames are still in the frame ring, all ``n_steps``
        transitions of its window are stored, and none but the last ends a segment.
        """
        flat_indices = np.asarray(flat_indices, dtype=np.int64)
        slots, envs = flat_indices // self.n_envs, flat_indices % self.n_envs
        valid = flat_indices < self._filled()
        valid &= self.obs_frame_ids[slots, envs, 0] >= self.frames_written - self.n_frames
        if self.n_steps > 1:
            newest = (self.pos - 1) % self.buffer_size
            valid &= (newest - slots) % self.buffer_size >= self.n_steps - 1
            window = (slots[:, None] + np.arange(self.n_steps - 1)) % self.buffer_size
            valid &= ~self.segment_ends[window, envs[:, None]].any(axis=1)
        return valid

    def valid_indices(self) -> np.ndarray:
        """Every flat index that :meth:`sample` may return, ascending."""
        return np.flatnonzero(self.is_valid(np.arange(self._filled())))

    def sample_indices(self, batch_size: int) -> np.ndarray:
        """Draw ``batch_size`` flat indices uniformly from the valid ones (with replacement).

        Rejection sampling keeps every draw uniform over the valid set, which is nearly all of
        a filled buffer; when valid ones are rare it lists them instead.

        :raises ValueError: when no transition can be sampled yet.
        """
        filled = self._filled()
        if filled == 0:
            raise ValueError("the replay buffer is empty")
        indices = np.random.randint(0, filled, size=batch_size)
        valid = self.is_valid(indices)
        for _ in range(_REJECTION_ROUNDS):
            if valid.all():
                return indices
            redo = np.flatnonzero(~valid)
            indices[redo] = np.random.randint(0, filled, size=redo.size)
            valid[redo] = self.is_valid(indices[redo])
        if not valid.all():
            candidates = self.valid_indices()
            if candidates.size == 0:
                raise ValueError(
                    f"no transition has a complete {self.n_steps}-step window inside one episode yet; "
                    "collect more steps first (learning_starts)"
                )
            redo = np.flatnonzero(~valid)
            indices[redo] = candidates[np.random.randint(0, candidates.size, size=redo.size)]
        return indices

    def sample(self, batch_size: int, env: VecNormalize | None = None) -> ReplayBufferSamples:
        """Sample a batch of (n-step) transitions, observations as stored (uint8 stays uint8).

        :param batch_size: the number of transitions.
        :param env: a ``VecNormalize`` to normalise observations and rewards with, if any.
        """
        return self._get_samples(self.sample_indices(batch_size), env=env)

    def _stacks(self, ids: np.ndarray) -> np.ndarray:
        # ids (B, frame_stack) -> observations (B, *obs_shape), rebuilt from the frame ring.
        frames = self._frames_by_id(ids)  # (B, k, c, *rest)
        stacked = frames.reshape(len(ids), self.frame_stack * self.frame_shape[0], *self.frame_shape[1:])
        return np.moveaxis(stacked, 1, 1 + self.stack_axis)

    def _get_samples(self, batch_inds: np.ndarray, env: VecNormalize | None = None) -> ReplayBufferSamples:
        """The transitions starting at flat indices ``batch_inds`` (see :meth:`is_valid`)."""
        slots, envs = batch_inds // self.n_envs, batch_inds % self.n_envs
        window = (slots[:, None] + np.arange(self.n_steps)) % self.buffer_size  # (B, n)
        last = window[:, -1]
        rewards = self._normalize_reward(self.rewards[window, envs[:, None]], env)
        if self.n_steps > 1:
            gamma = cast(float, self.gamma)  # __init__ refuses n_steps > 1 without a gamma
            returns = (rewards * gamma ** np.arange(self.n_steps, dtype=np.float32)).sum(axis=1)
            discounts: np.ndarray | None = np.full((len(slots), 1), gamma**self.n_steps, dtype=np.float32)
        else:
            returns, discounts = rewards[:, 0], None
        dones = self.dones[last, envs] * (1.0 - self.timeouts[last, envs])
        obs_ids = self.obs_frame_ids[slots, envs]
        next_ids = np.concatenate([self.obs_frame_ids[last, envs, 1:], self.next_frame_ids[last, envs, None]], axis=1)
        if self.pin_memory and env is None:
            obs_t, next_obs_t = self._to_device_pinned(obs_ids, next_ids)
        else:
            # The stacks were gathered for this batch alone (fancy indexing copies), so on the CPU
            # the tensors share their memory instead of copying 2 x 16 MB again: 3.7x faster
            # sampling of a 256 x 9 x 84 x 84 batch here (benchmarks/replay_sample_speed.py).
            obs_t = self.to_torch(self._normalize_obs(self._stacks(obs_ids), env), copy=False)  # type: ignore[arg-type]
            next_obs_t = self.to_torch(self._normalize_obs(self._stacks(next_ids), env), copy=False)  # type: ignore[arg-type]
        return ReplayBufferSamples(
            observations=obs_t,
            actions=self.to_torch(self.actions[slots, envs]),
            next_observations=next_obs_t,
            dones=self.to_torch(dones.reshape(-1, 1).astype(np.float32)),
            rewards=self.to_torch(returns.reshape(-1, 1).astype(np.float32)),
            discounts=None if discounts is None else self.to_torch(discounts),
        )

    def _to_device_pinned(self, obs_ids: np.ndarray, next_ids: np.ndarray) -> tuple[th.Tensor, th.Tensor]:
        """Gather both stacks straight into page-locked staging memory, then copy asynchronously.

        A pageable source makes CUDA copy through a driver bounce buffer, synchronously; from
        pinned memory the copy is a DMA queued on the current stream, after the kernels already
        queued there, so the update that uses the batch sees it complete. The staging memory is
        reused: :class:`_PinnedStaging` keeps two sets and waits for a set's last copy before
        overwriting it (with ``prefetch``, batch ``k + 1`` is gathered while batch ``k`` is in use).
        """
        batch = len(obs_ids)
        shape = (2, batch, self.frame_stack, *self.frame_shape)
        staged = self._staging.next(shape, self.frames.dtype)
        flat = staged.numpy().reshape(2 * batch * self.frame_stack, *self.frame_shape)
        ids = np.concatenate([obs_ids, next_ids]).reshape(-1) % self.n_frames
        # mode="wrap" (the ids are in range already): with the default "raise", numpy gathers into
        # a temporary buffer and copies it into out, a second pass over 2 x 16 MB.
        np.take(self.frames, ids, axis=0, out=flat, mode="wrap")
        on_device = self._pinned_copy(staged)
        # (2, B, k, c, *rest) -> two (B, *obs_shape) views, stacked on stack_axis as _stacks does.
        stacked = on_device.reshape(2, batch, self.frame_stack * self.frame_shape[0], *self.frame_shape[1:])
        obs, next_obs = (th.movedim(s, 1, 1 + self.stack_axis) for s in stacked.unbind(0))
        return obs, next_obs

    def _pinned_copy(self, staged: th.Tensor) -> th.Tensor:
        # Its own method so that benchmarks/drqv2_profile.py charges it to "host-to-device".
        on_device = staged.to(self.device, non_blocking=True)
        self._staging.copied()
        return on_device

    # ------------------------------------------------------------------ pickling

    _PER_TRANSITION = ("obs_frame_ids", "next_frame_ids", "actions", "rewards", "dones", "timeouts", "segment_ends")

    def __getstate__(self) -> dict[str, Any]:
        # Leave out what was never written (a partly filled 1e6 buffer would pickle 21 GB of zeros).
        state = self.__dict__.copy()
        state["_staging"] = _PinnedStaging()  # page-locked memory and CUDA events do not pickle
        if not self.full:
            for name in self._PER_TRANSITION:
                state[name] = state[name][: self.pos].copy()
        if self.frames_written < self.n_frames:
            state["frames"] = self.frames[: self.frames_written].copy()
        state["_capacity"] = (self.buffer_size, self.n_frames)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        buffer_size, n_frames = state.pop("_capacity")
        for name in (*self._PER_TRANSITION, "frames"):
            stored = state[name]
            size = n_frames if name == "frames" else buffer_size
            if len(stored) < size:
                full = np.zeros((size, *stored.shape[1:]), dtype=stored.dtype)
                full[: len(stored)] = stored
                state[name] = full
        state.setdefault("pin_memory", False)  # buffers pickled before pin_memory existed
        state.setdefault("_staging", _PinnedStaging())
        self.__dict__.update(state)


class _PinnedStaging:
    """Two reusable page-locked host tensors, each with the CUDA event of its last copy.

    A set is only overwritten once the copy queued from it has finished (its event), so an
    asynchronous copy never reads memory the next gather is writing.
    """

    def __init__(self) -> None:
        self._tensors: list[th.Tensor | None] = [None, None]
        self._events: list[Any] = [None, None]
        self._turn = 0

    def next(self, shape: tuple[int, ...], dtype: np.dtype[Any]) -> th.Tensor:
        """The staging tensor of the next turn, of ``shape`` and ``dtype``, free to overwrite."""
        self._turn ^= 1
        event = self._events[self._turn]
        if event is not None:
            event.synchronize()
        tensor = self._tensors[self._turn]
        if tensor is None or tuple(tensor.shape) != shape:
            tensor = th.empty(shape, dtype=th.from_numpy(np.empty(0, dtype=dtype)).dtype, pin_memory=True)
            self._tensors[self._turn] = tensor
        return tensor

    def copied(self) -> None:
        """Record that a copy from this turn's tensor was queued on the current CUDA stream."""
        event = th.cuda.Event()  # type: ignore[no-untyped-call]
        event.record()
        self._events[self._turn] = event
