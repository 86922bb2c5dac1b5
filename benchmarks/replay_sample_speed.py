"""Milliseconds per replay batch of FrameStackReplayBuffer, side by side (prints figures; asserts nothing).

    python benchmarks/replay_sample_speed.py [--batch 256] [--transitions 20000] [--rounds 6]

Fills a buffer with 125-step episodes of random 3x84x84 frames (frame stack 3, 3-step returns,
DrQ-v2's reference shapes), then times ``sample(batch)`` in alternating rounds for each variant,
so that both see the same machine load (this kind of machine varies up to 2x between days):

- ``copy``: SB3's ``to_torch`` copies the gathered uint8 stacks into new tensors (today's path);
- ``zero-copy``: the gathered stacks are fresh arrays, so the tensors may share their memory.

Both give identical batches (same indices, same bytes); only the time differs.
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces

from drqv2.buffers import FrameStackReplayBuffer


def filled_buffer(transitions: int, seed: int = 0) -> FrameStackReplayBuffer:
    """A buffer of ``transitions`` steps in 125-step episodes of random frames."""
    space = spaces.Box(0, 255, (9, 84, 84), np.uint8)
    buffer = FrameStackReplayBuffer(
        transitions, space, spaces.Box(-1, 1, (9,), np.float32), device="cpu", frame_stack=3, n_steps=3, gamma=0.99
    )
    rng = np.random.default_rng(seed)
    frames = [rng.integers(0, 256, (3, 84, 84), dtype=np.uint8)] * 3
    for t in range(transitions):
        obs = np.concatenate(frames)[None]
        frames = [*frames[1:], rng.integers(0, 256, (3, 84, 84), dtype=np.uint8)]
        done = np.array([t % 125 == 124])
        action = rng.uniform(-1, 1, (1, 9)).astype(np.float32)
        buffer.add(obs, np.concatenate(frames)[None], action, np.array([0.5]), done, [{}])
        if done[0]:
            frames = [rng.integers(0, 256, (3, 84, 84), dtype=np.uint8)] * 3
    return buffer


def variant(buffer: FrameStackReplayBuffer, zero_copy: bool) -> None:
    """Make ``buffer.to_torch`` copy (SB3's default) or share memory."""
    original = FrameStackReplayBuffer.to_torch

    def to_torch(array: np.ndarray, copy: bool = True) -> th.Tensor:
        # Only the two large uint8 stacks are gathered per batch; the small arrays keep SB3's copy.
        share = zero_copy and array.dtype == np.uint8
        return original(buffer, array, copy=not share)

    buffer.to_torch = to_torch  # type: ignore[method-assign]


def time_round(buffer: FrameStackReplayBuffer, batch: int, repeats: int) -> float:
    """Mean milliseconds per ``sample(batch)`` over ``repeats`` calls."""
    start = time.perf_counter()
    for _ in range(repeats):
        buffer.sample(batch)
    return (time.perf_counter() - start) / repeats * 1000


def main() -> None:
    """Fill, warm up, alternate the variants, print median and best per variant."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--batch", type=int, default=256)
    p.add_argument("--transitions", type=int, default=20000)
    p.add_argument("--rounds", type=int, default=6)
    p.add_argument("--repeats", type=int, default=20, help="samples per round")
    p.add_argument("--threads", type=int, default=1, help="torch threads")
    args = p.parse_args()
    th.set_num_threads(args.threads)
    buffer = filled_buffer(args.transitions)
    times: dict[str, list[float]] = {"copy": [], "zero-copy": []}
    np.random.seed(0)
    for name in times:
        variant(buffer, name == "zero-copy")
        time_round(buffer, args.batch, 3)
    for _ in range(args.rounds):
        for name in times:
            variant(buffer, name == "zero-copy")
            times[name].append(time_round(buffer, args.batch, args.repeats))
    row: dict[str, Any] = {}
    print(f"# batch {args.batch} of 9x84x84 uint8 stacks, {args.rounds} alternating rounds x {args.repeats} samples")
    for name, values in times.items():
        row[name] = statistics.median(values)
        print(f"{name:<10} median {row[name]:7.2f} ms   best {min(values):7.2f} ms")
    print(f"zero-copy speed-up (medians): {row['copy'] / row['zero-copy']:.2f}x")


if __name__ == "__main__":
    main()
