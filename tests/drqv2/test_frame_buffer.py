"""FrameStackReplayBuffer: same samples as a buffer of full stacks, n-step maths, memory, pickling.

The reference for "same samples" is :class:`NaiveStackedBuffer` below: it stores obs and
next_obs stacks per transition and computes n-step windows with plain loops. SB3's own
ReplayBuffer and NStepReplayBuffer are checked against too where their semantics coincide.
"""

from __future__ import annotations

import io
import pickle
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from stable_baselines3.common.buffers import NStepReplayBuffer, ReplayBuffer

from drqv2.buffers import FrameStackReplayBuffer, check_buffer_kwargs
from drqv2.errors import DrQV2ConfigError

TERMINATED, TRUNCATED, INTERRUPTED = "terminated", "truncated", "interrupted"


@dataclass
class Step:
    """One transition of every env, as SB3's collect_rollouts hands it to ``add``."""

    obs: np.ndarray
    next_obs: np.ndarray
    action: np.ndarray
    reward: np.ndarray
    done: np.ndarray
    infos: list[dict[str, Any]]
    #: Per env: this step's obs starts a new episode without a done before it (a reset between
    #: two learn() calls). Only the naive buffer is told; the frame buffer must find it itself.
    cut_before: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))


def make_stream(
    rng: np.random.Generator,
    n_envs: int,
    n_steps_total: int,
    frame_stack: int,
    frame_shape: tuple[int, ...] = (2, 3, 3),
    max_len: int = 8,
    values: int = 3,
    channel_last: bool = False,
) -> list[Step]:
    """Random episodes of frame-stacked observations, first frame repeated at most resets.

    Few distinct pixel values make equal frames common. After an interruption (a reset with no
    done) the new first frame differs from the last one, so that the reset is visible in pixels.
    """

    class Episode:
        def __init__(self, avoid: np.ndarray | None = None) -> None:
            self.remaining = int(rng.integers(1, max_len + 1))
            self.ending = [TERMINATED, TRUNCATED, INTERRUPTED][int(rng.integers(0, 3))]
            first = rng.integers(0, values, size=frame_shape, dtype=np.uint8)
            while avoid is not None and np.array_equal(first, avoid):
                first = rng.integers(0, values, size=frame_shape, dtype=np.uint8)
            self.frames: deque[np.ndarray] = deque([first] * frame_stack, maxlen=frame_stack)
            if rng.random() < 0.3:  # SB3's VecFrameStack fills a reset stack with zeros instead
                self.frames.extendleft([np.zeros_like(first)] * (frame_stack - 1))

        def stack(self) -> np.ndarray:
            axis = -1 if channel_last else 0
            frames = [np.moveaxis(f, 0, -1) for f in self.frames] if channel_last else list(self.frames)
            return np.concatenate(frames, axis=axis)

    episodes = [Episode() for _ in range(n_envs)]
    cut = np.zeros(n_envs, dtype=bool)
    steps = []
    for _ in range(n_steps_total):
        obs = np.stack([e.stack() for e in episodes])
        next_obs, done, infos = [], np.zeros(n_envs, dtype=bool), []
        for i, episode in enumerate(episodes):
            episode.frames.append(rng.integers(0, values, size=frame_shape, dtype=np.uint8))
            next_obs.append(episode.stack())
            episode.remaining -= 1
            info: dict[str, Any] = {}
            if episode.remaining == 0 and episode.ending != INTERRUPTED:
                done[i] = True
                info["TimeLimit.truncated"] = episode.ending == TRUNCATED
            infos.append(info)
        action = rng.uniform(-1, 1, size=(n_envs, 2)).astype(np.float32)
        reward = rng.normal(size=n_envs).astype(np.float32)
        steps.append(Step(obs, np.stack(next_obs), action, reward, done, infos, cut.copy()))
        cut = np.zeros(n_envs, dtype=bool)
        for i, episode in enumerate(episodes):
            if episode.remaining == 0:
                cut[i] = episode.ending == INTERRUPTED
                episodes[i] = Episode(avoid=episode.frames[-1] if cut[i] else None)
    return steps


class NaiveStackedBuffer:
    """Full stacks per transition, a ring of ``size`` slots, n-step windows by plain loops."""

    def __init__(self, size: int, n_envs: int, n_steps: int, gamma: float, handle_timeout: bool = True) -> None:
        self.size, self.n_envs, self.n_steps, self.gamma = size, n_envs, n_steps, gamma
        self.handle_timeout = handle_timeout
        self.slots: list[Step | None] = [None] * size
        self.ends: list[np.ndarray] = [np.zeros(n_envs, dtype=bool)] * size
        self.written = 0  # transitions ever added (per env)

    def add(self, step: Step) -> None:
        if self.written and step.cut_before.any():
            previous = (self.written - 1) % self.size
            self.ends[previous] = self.ends[previous] | step.cut_before
        self.slots[self.written % self.size] = step
        self.ends[self.written % self.size] = step.done.copy()
        self.written += 1

    def valid(self) -> list[int]:
        """Flat indices (slot * n_envs + env) whose full window lies in one episode."""
        out = []
        oldest = max(0, self.written - self.size)
        for t in range(oldest, self.written):
            for env in range(self.n_envs):
                window = range(t, t + self.n_steps)
                if window[-1] >= self.written:
                    continue
                if any(self.ends[u % self.size][env] for u in window[:-1]):
                    continue
                out.append((t % self.size) * self.n_envs + env)
        return sorted(out)

    def get(self, flat: int) -> dict[str, Any]:
        slot, env = divmod(flat, self.n_envs)
        steps = [self.slots[(slot + i) % self.size] for i in range(self.n_steps)]
        assert all(s is not None for s in steps)
        first, last = steps[0], steps[-1]
        assert first is not None and last is not None
        ret = np.float32(0.0)
        for i, s in enumerate(steps):
            assert s is not None
            ret += np.float32(self.gamma**i) * s.reward[env]
        timeout = last.infos[env].get("TimeLimit.truncated", False) and self.handle_timeout
        return {
            "obs": first.obs[env],
            "next_obs": last.next_obs[env],
            "action": first.action[env],
            "reward": ret,
            "done": float(last.done[env] and not timeout),
            "discount": self.gamma**self.n_steps,
        }


def feed(steps: list[Step], *buffers: Any, announce_resets: bool = False) -> None:
    """Add the steps to every buffer; ``announce_resets`` also calls ``mark_segment_ends``."""
    for step in steps:
        for buffer in buffers:
            if isinstance(buffer, NaiveStackedBuffer):
                buffer.add(step)
                continue
            if announce_resets and step.cut_before.all() and isinstance(buffer, FrameStackReplayBuffer):
                buffer.mark_segment_ends()
            buffer.add(step.obs, step.next_obs, step.action, step.reward, step.done, step.infos)


def frame_buffer(
    size: int, obs_shape: tuple[int, ...], n_envs: int = 1, frame_stack: int = 3, **kwargs: Any
) -> FrameStackReplayBuffer:
    space = spaces.Box(0, 255, obs_shape, np.uint8)
    action_space = spaces.Box(-1, 1, (2,), np.float32)
    kwargs.setdefault("stack_axis", 0)  # tiny frames would fool the smallest-axis-is-channels guess
    return FrameStackReplayBuffer(
        size * n_envs, space, action_space, device="cpu", n_envs=n_envs, frame_stack=frame_stack, **kwargs
    )


def assert_same_samples(buffer: FrameStackReplayBuffer, naive: NaiveStackedBuffer, indices: np.ndarray) -> None:
    if len(indices) == 0:
        return
    got = buffer._get_samples(np.asarray(indices))
    for row, flat in enumerate(indices):
        want = naive.get(int(flat))
        np.testing.assert_array_equal(got.observations[row].numpy(), want["obs"])
        np.testing.assert_array_equal(got.next_observations[row].numpy(), want["next_obs"])
        np.testing.assert_array_equal(got.actions[row].numpy(), want["action"])
        np.testing.assert_allclose(got.rewards[row, 0].item(), want["reward"], rtol=1e-5, atol=1e-6)
        assert got.dones[row, 0].item() == want["done"]
        if naive.n_steps > 1:
            assert got.discounts is not None
            assert got.discounts[row, 0].item() == pytest.approx(want["discount"])
        else:
            assert got.discounts is None


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 2**31 - 1),
    n_envs=st.integers(1, 2),
    frame_stack=st.integers(1, 3),
    n_steps=st.integers(1, 3),
    size=st.integers(3, 30),
    total=st.integers(1, 70),
    channel_last=st.booleans(),
    announce_resets=st.booleans(),
)
def test_same_samples_as_a_buffer_of_full_stacks(
    seed: int,
    n_envs: int,
    frame_stack: int,
    n_steps: int,
    size: int,
    total: int,
    channel_last: bool,
    announce_resets: bool,
) -> None:
    rng = np.random.default_rng(seed)
    steps = make_stream(rng, n_envs, total, frame_stack, channel_last=channel_last)
    obs_shape = steps[0].obs.shape[1:]
    gamma = 0.9
    # Room for every frame, so no transition loses its frames to the ring: the valid sets must match.
    extra = size * n_envs * frame_stack
    axis = -1 if channel_last else 0
    buffer = frame_buffer(
        size, obs_shape, n_envs, frame_stack, n_steps=n_steps, gamma=gamma, extra_frames=extra, stack_axis=axis
    )
    naive = NaiveStackedBuffer(size, n_envs, n_steps, gamma)
    feed(steps, buffer, naive, announce_resets=announce_resets)
    valid = buffer.valid_indices()
    assert valid.tolist() == naive.valid()
    assert_same_samples(buffer, naive, valid)
    if len(valid):
        drawn = buffer.sample_indices(64)
        assert set(drawn.tolist()) <= set(valid.tolist())


@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), n_steps=st.integers(1, 3), size=st.integers(3, 25), total=st.integers(1, 60))
def test_matches_sb3_buffers_where_their_semantics_agree(seed: int, n_steps: int, size: int, total: int) -> None:
    # n=1: every stored transition, as SB3's ReplayBuffer. n>1: every full window inside an
    # episode equals SB3's NStepReplayBuffer (which also samples shortened windows; we do not).
    steps = make_stream(np.random.default_rng(seed), 1, total, 3, max_len=6)
    obs_shape = steps[0].obs.shape[1:]
    space, action_space = spaces.Box(0, 255, obs_shape, np.uint8), spaces.Box(-1, 1, (2,), np.float32)
    sb3: ReplayBuffer
    if n_steps == 1:
        sb3 = ReplayBuffer(size, space, action_space, device="cpu")
    else:
        sb3 = NStepReplayBuffer(size, space, action_space, device="cpu", n_steps=n_steps, gamma=0.9)
    ours = frame_buffer(size, obs_shape, n_steps=n_steps, gamma=0.9, extra_frames=4 * size)
    feed(steps, ours, sb3)
    # SB3's buffers do not see resets without a done; compare only windows without one.
    naive = NaiveStackedBuffer(size, 1, n_steps, 0.9)
    feed([Step(s.obs, s.next_obs, s.action, s.reward, s.done, s.infos, np.zeros(1, bool)) for s in steps], naive)
    indices = np.array(sorted(set(ours.valid_indices().tolist()) & set(naive.valid())), dtype=np.int64)
    if n_steps == 1:
        assert len(ours.valid_indices()) == sb3.size()
    if len(indices) == 0:
        return
    a, b = ours._get_samples(indices), sb3._get_samples(indices)
    for name in ("observations", "next_observations", "actions", "dones"):
        np.testing.assert_array_equal(getattr(a, name).numpy(), getattr(b, name).numpy(), err_msg=name)
    np.testing.assert_allclose(a.rewards.numpy(), b.rewards.numpy(), rtol=1e-5, atol=1e-6)
    if n_steps == 1:
        assert a.discounts is None
    else:
        assert a.discounts is not None and b.discounts is not None
        np.testing.assert_allclose(a.discounts.numpy(), b.discounts.numpy(), rtol=1e-6)


def _episode(rewards: list[float], ending: str, first: int, frame_shape: tuple[int, ...] = (3, 4, 4)) -> list[Step]:
    # Frame t of the episode is filled with first + t, so stacks show which steps they hold.
    def frame(t: int) -> np.ndarray:
        return np.full(frame_shape, first + t, dtype=np.uint8)

    def stack(t: int) -> np.ndarray:
        return np.concatenate([frame(max(0, t - 2 + i)) for i in range(3)], axis=0)[None]

    steps = []
    for t, r in enumerate(rewards):
        last = t == len(rewards) - 1
        done = np.array([last and ending != INTERRUPTED])
        info = {"TimeLimit.truncated": ending == TRUNCATED} if done[0] else {}
        steps.append(
            Step(stack(t), stack(t + 1), np.full((1, 2), t / 10, np.float32), np.array([r], np.float32), done, [info])
        )
    return steps


def test_n_step_targets_by_hand() -> None:
    # Episode A: 5 steps ending in a time limit; B: 4 steps ending in a termination. n=3, gamma 0.5.
    steps = _episode([1, 2, 3, 4, 5], TRUNCATED, first=0) + _episode([10, 20, 30, 40], TERMINATED, first=100)
    buffer = frame_buffer(20, (9, 4, 4), n_steps=3, gamma=0.5)
    feed(steps, buffer)
    # A's windows start at 0, 1, 2 (2-3-4 ends at the truncation); B's at 5, 6. None crosses A|B.
    assert buffer.valid_indices().tolist() == [0, 1, 2, 5, 6]
    got = buffer._get_samples(np.array([0, 2, 5, 6]))
    np.testing.assert_allclose(got.rewards[:, 0].numpy(), [1 + 1 + 0.75, 3 + 2 + 1.25, 10 + 10 + 7.5, 20 + 15 + 10])
    assert got.discounts is not None
    np.testing.assert_allclose(got.discounts[:, 0].numpy(), [0.125] * 4)
    # Bootstrapped: A's truncation (index 2) and B's mid-episode window; not bootstrapped: B ends terminated.
    assert got.dones[:, 0].tolist() == [0.0, 0.0, 0.0, 1.0]
    # next_obs is the stack after the window's last step: A index 2 -> A's terminal stack (frames 3, 4, 5).
    assert got.next_observations[1, ::3, 0, 0].tolist() == [3, 4, 5]
    assert got.observations[0, ::3, 0, 0].tolist() == [0, 0, 0]  # the reset stack repeats frame 0
    assert got.next_observations[3, ::3, 0, 0].tolist() == [102, 103, 104]
    # Without time-limit handling, the truncation counts as a termination (SB3's semantics).
    plain = frame_buffer(20, (9, 4, 4), n_steps=3, gamma=0.5, handle_timeout_termination=False)
    feed(steps, plain)
    assert plain._get_samples(np.array([2])).dones[0, 0].item() == 1.0


def test_a_reset_without_done_is_a_segment_end() -> None:
    # Two learn() calls: the env is reset in between, with no done stored. No window may cross it,
    # and the last transition before it bootstraps (dones 0).
    steps = _episode([1, 1, 1, 1], INTERRUPTED, first=0) + _episode([2, 2, 2, 2], TRUNCATED, first=50)
    buffer = frame_buffer(20, (9, 4, 4), n_steps=2, gamma=0.9)
    feed(steps, buffer)
    assert buffer.valid_indices().tolist() == [0, 1, 2, 4, 5, 6]
    got = buffer._get_samples(np.array([2]))
    assert got.dones[0, 0].item() == 0.0 and got.rewards[0, 0].item() == pytest.approx(1.9)
    assert got.next_observations[0, ::3, 0, 0].tolist() == [2, 3, 4]


@pytest.mark.parametrize(
    ("shape", "axis", "frame_shape"), [((9, 84, 84), 0, (3, 84, 84)), ((84, 84, 9), 2, (3, 84, 84))]
)
def test_stack_axis_defaults_to_the_channel_axis(
    shape: tuple[int, ...], axis: int, frame_shape: tuple[int, ...]
) -> None:
    space = spaces.Box(0, 255, shape, np.uint8)
    buffer = FrameStackReplayBuffer(10, space, spaces.Box(-1, 1, (2,)), device="cpu", frame_stack=3)
    assert buffer.stack_axis == axis and buffer.frame_shape == frame_shape


def test_wrong_frame_stack_is_refused() -> None:
    steps = _episode([1, 2, 3], TRUNCATED, first=0)  # 3 stacked 3-channel frames
    buffer = frame_buffer(10, (9, 4, 4), frame_stack=9)  # declares 9 one-channel frames
    with pytest.raises(ValueError, match="next_obs is not obs shifted by one frame"):
        feed(steps, buffer)
    with pytest.raises(DrQV2ConfigError, match="not divisible into frame_stack=2 frames"):
        frame_buffer(10, (9, 4, 4), frame_stack=2)
    with pytest.raises(DrQV2ConfigError, match="gamma must be in"):
        frame_buffer(10, (9, 4, 4), n_steps=3)
    with pytest.raises(DrQV2ConfigError, match="already stores each frame once"):
        frame_buffer(10, (9, 4, 4), optimize_memory_usage=True)


def test_frames_lost_to_the_ring_are_never_sampled() -> None:
    # One-step episodes need two frames per transition; with no spare frames the ring laps the
    # transitions, and the oldest ones must drop out rather than show other frames.
    rng = np.random.default_rng(0)
    steps = make_stream(rng, 1, 60, 3, max_len=1, values=200)
    buffer = frame_buffer(20, steps[0].obs.shape[1:], n_steps=1, extra_frames=0)
    naive = NaiveStackedBuffer(20, 1, 1, 0.9)
    feed(steps, buffer, naive)
    valid = buffer.valid_indices()
    assert 0 < len(valid) < len(naive.valid())
    assert_same_samples(buffer, naive, valid)
    assert set(buffer.sample_indices(256).tolist()) <= set(valid.tolist())


def test_sampling_is_uniform_over_valid_transitions() -> None:
    steps = make_stream(np.random.default_rng(1), 1, 200, 3, max_len=10)
    buffer = frame_buffer(100, steps[0].obs.shape[1:], n_steps=3, gamma=0.99)
    feed(steps, buffer)
    valid = buffer.valid_indices()
    np.random.seed(0)
    counts = np.bincount(buffer.sample_indices(200_000), minlength=100)
    assert set(np.flatnonzero(counts)) == set(valid.tolist())
    expected = 200_000 / len(valid)
    assert np.abs(counts[valid] - expected).max() < 6 * np.sqrt(expected)


def test_empty_or_windowless_buffer_says_why() -> None:
    buffer = frame_buffer(10, (9, 4, 4), n_steps=3, gamma=0.9)
    with pytest.raises(ValueError, match="empty"):
        buffer.sample(4)
    feed(_episode([1, 2], TRUNCATED, first=0), buffer)  # shorter than one window
    with pytest.raises(ValueError, match="no transition has a complete 3-step window"):
        buffer.sample(4)


def test_memory_per_transition_is_within_10_percent_of_one_frame() -> None:
    space = spaces.Box(0, 255, (9, 32, 32), np.uint8)
    action_space = spaces.Box(-1, 1, (9,), np.float32)
    ours = FrameStackReplayBuffer(10_000, space, action_space, device="cpu", frame_stack=3, n_steps=3, gamma=0.99)
    frame_bytes = 3 * 32 * 32
    assert ours.nbytes / 10_000 <= 1.10 * frame_bytes
    sb3 = ReplayBuffer(10_000, space, action_space, device="cpu")
    sb3_bytes = sum(a.nbytes for a in (sb3.observations, sb3.next_observations, sb3.actions, sb3.rewards, sb3.dones))
    assert sb3_bytes / 10_000 > 6 * frame_bytes  # SB3 keeps two stacks of three frames
    # Filled with 63-step episodes (action repeat 4), the frames actually used stay near one per step.
    steps = make_stream(np.random.default_rng(0), 1, 2000, 3, frame_shape=(3, 4, 4), max_len=63, values=250)
    buffer = frame_buffer(2000, (9, 4, 4), n_steps=3, gamma=0.99)
    feed(steps, buffer)
    assert buffer.frames_written / buffer.size() < 1.10


def test_pickle_round_trip_keeps_samples_and_drops_the_unfilled_part() -> None:
    steps = make_stream(np.random.default_rng(3), 2, 40, 3, frame_shape=(3, 8, 8), max_len=9)
    buffer = frame_buffer(1000, steps[0].obs.shape[1:], n_envs=2, n_steps=3, gamma=0.99)
    feed(steps[:30], buffer)
    blob = pickle.dumps(buffer)
    assert len(blob) < buffer.nbytes / 10, "unwritten slots must not be pickled"
    copy = pickle.loads(blob)
    assert copy.frames.shape == buffer.frames.shape and copy.pos == buffer.pos
    valid = buffer.valid_indices()
    assert copy.valid_indices().tolist() == valid.tolist()
    a, b = buffer._get_samples(valid), copy._get_samples(valid)
    for x, y in zip(a, b, strict=True):
        if x is None or y is None:
            assert x is None and y is None
        else:
            np.testing.assert_array_equal(x.numpy(), y.numpy())
    # Both keep accepting the same stream after the round trip.
    feed(steps[30:], buffer, copy)
    assert copy.valid_indices().tolist() == buffer.valid_indices().tolist()
    full = frame_buffer(10, steps[0].obs.shape[1:], n_envs=2)
    feed(steps, full)
    assert full.full
    again = pickle.loads(pickle.dumps(full))
    np.testing.assert_array_equal(again.frames, full.frames)
    stream = io.BytesIO()
    pickle.dump(full, stream)
    assert stream.getbuffer().nbytes > full.frames.nbytes  # a full buffer is stored whole


def test_sampled_observations_never_alias_the_stored_frames() -> None:
    # Samples share memory with their own gathered arrays (no second copy): writing into a
    # sample must never change the replay.
    space = spaces.Box(0, 255, (6, 8, 8), np.uint8)
    buffer = FrameStackReplayBuffer(50, space, spaces.Box(-1, 1, (2,), np.float32), frame_stack=2)
    rng = np.random.default_rng(0)
    obs = rng.integers(0, 256, (1, 6, 8, 8), dtype=np.uint8)
    for _ in range(20):
        nxt = np.concatenate([obs[:, 3:], rng.integers(0, 256, (1, 3, 8, 8), dtype=np.uint8)], axis=1)
        buffer.add(obs, nxt, np.zeros((1, 2), np.float32), np.zeros(1), np.zeros(1), [{}])
        obs = nxt
    frames = buffer.frames.copy()
    batch = buffer.sample(8)
    batch.observations.fill_(0)
    batch.next_observations.fill_(0)
    np.testing.assert_array_equal(buffer.frames, frames)


class _FakeEvent:
    """Stands in for ``torch.cuda.Event`` on the CPU: counts records and waits."""

    log: list[str] = []

    def record(self) -> None:
        self.log.append("record")

    def synchronize(self) -> None:
        self.log.append("synchronize")


@pytest.mark.parametrize("channel_last", [False, True])
def test_pinned_staging_gives_the_same_batches_and_waits_before_reuse(
    monkeypatch: pytest.MonkeyPatch, channel_last: bool
) -> None:
    # pin_memory's gather into reused staging memory, run on the CPU: torch.empty without pinning
    # and a fake CUDA event. Each batch must equal the plain path's, a staging set must wait for
    # its previous copy before it is overwritten, and the ring alternates between two sets.
    steps = make_stream(np.random.default_rng(5), 2, 60, 3, channel_last=channel_last, max_len=11)
    axis = -1 if channel_last else 0
    buffer = frame_buffer(50, steps[0].obs.shape[1:], n_envs=2, n_steps=2, gamma=0.9, stack_axis=axis)
    feed(steps, buffer)
    real_empty = th.empty
    monkeypatch.setattr(th, "empty", lambda *a, pin_memory=False, **k: real_empty(*a, **k))
    monkeypatch.setattr(th.cuda, "Event", _FakeEvent)
    _FakeEvent.log = []
    staged_buffer = pickle.loads(pickle.dumps(buffer))
    staged_buffer.pin_memory = True  # on a CPU device: the constructor would refuse it
    rng = np.random.default_rng(1)
    valid = buffer.valid_indices()
    tensors = set()
    for draw in range(5):
        indices = rng.choice(valid, size=7)
        want, got = buffer._get_samples(indices), staged_buffer._get_samples(indices)
        for name in ("observations", "next_observations"):
            np.testing.assert_array_equal(getattr(got, name).numpy(), getattr(want, name).numpy())
        np.testing.assert_array_equal(got.rewards.numpy(), want.rewards.numpy())
        tensors.add(staged_buffer._staging._tensors[staged_buffer._staging._turn].data_ptr())
        assert _FakeEvent.log.count("synchronize") == max(draw - 1, 0)
    assert len(tensors) == 2, "two staging sets, reused in turn"
    assert _FakeEvent.log.count("record") == 5


def test_pin_memory_needs_a_cuda_device() -> None:
    with pytest.raises(DrQV2ConfigError, match=r"pin_memory: true needs a CUDA device, got device cpu"):
        frame_buffer(10, (9, 4, 4), pin_memory=True)
    with pytest.raises(DrQV2ConfigError, match="pin_memory must be true or false, got 'yes'"):
        check_buffer_kwargs({"pin_memory": "yes"})
