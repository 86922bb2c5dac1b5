"""DrQ-v2 speed on this machine (prints figures; asserts nothing).

    python benchmarks/drqv2_speed.py [--device cpu|cuda] [--repeats 3] [--env-seconds 20]

Three measurements:

1. Updates per second at batch 256 on 84x84x9 uint8 observations (3 stacked RGB frames, 9-D
   actions, the reference networks), for each compute setting: fp32, fp32 + channels_last,
   bfloat16 autocast, bfloat16 + channels_last, and that with the crop augmentation mode, then
   that last one with ``prefetch`` off and on in alternating rounds (:mod:`drqv2.prefetch`), and
   on CUDA the replay's ``pin_memory`` (page-locked gather, ``non_blocking`` copy) with and
   without ``prefetch``. One
   update = sample, augment obs and next_obs,
   critic + encoder step, actor step, target update (``DrQV2.train``). Sampling and augmentation
   are timed on their own too.
2. Agent steps per second of ``reach_site`` at action repeat 2 (uniform random actions, resets
   inside the timed loop), default render quality and ``fast``.
3. Replay bytes per transition: :class:`FrameStackReplayBuffer` against SB3's ``ReplayBuffer``.

With ``--device cuda`` it times on the GPU (synchronising around each timed block) and prints
the card, its memory and the peak memory the updates allocated. Run it on an idle machine: on
2 shared cores a second busy process halves CPU numbers.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.logger import Logger

import wrappers  # before anything that imports dm_control (drqv2 does not)
from drqv2 import DrQV2
from drqv2.augmentation import RandomShiftsAug
from drqv2.buffers import FrameStackReplayBuffer
from harness.records import run_record

#: (compute_dtype, channels_last, augmentation_mode); the first is the reference's arithmetic.
SETTINGS = [
    ("float32", False, "grid_sample"),
    ("float32", True, "grid_sample"),
    ("bfloat16", False, "grid_sample"),
    ("bfloat16", True, "grid_sample"),
    ("bfloat16", True, "crop"),
]
OBS_SHAPE = (84, 84, 9)  # what wrappers.make_env gives at frame_stack 3; SB3 transposes it
ACTION_DIM = 9
EPISODE = 125  # agent steps of a manipulation episode at action repeat 2


class StackedNoiseEnv(gym.Env[np.ndarray, np.ndarray]):
    """Spaces of the real pixel tasks, for building the model without rendering."""

    def __init__(self) -> None:
        self.observation_space = spaces.Box(0, 255, OBS_SHAPE, np.uint8)
        self.action_space = spaces.Box(-1, 1, (ACTION_DIM,), np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Return a blank observation."""
        super().reset(seed=seed)
        return np.zeros(OBS_SHAPE, np.uint8), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Return a blank observation (never used: the replay is filled directly)."""
        return np.zeros(OBS_SHAPE, np.uint8), 0.0, False, False, {}


def fill_replay(buffer: FrameStackReplayBuffer, transitions: int, rng: np.random.Generator) -> None:
    """Add ``transitions`` frame-stacked steps of random frames, in 125-step episodes."""
    frames: list[np.ndarray] = []
    for t in range(transitions):
        if t % EPISODE == 0:
            frames = [rng.integers(0, 256, (3, 84, 84), dtype=np.uint8)] * 3
        obs = np.concatenate(frames)[None]
        frames = [*frames[1:], rng.integers(0, 256, (3, 84, 84), dtype=np.uint8)]
        next_obs = np.concatenate(frames)[None]
        last = (t + 1) % EPISODE == 0
        action = rng.uniform(-1, 1, (1, ACTION_DIM)).astype(np.float32)
        buffer.add(obs, next_obs, action, rng.random(1), np.array([last]), [{"TimeLimit.truncated": last}])


def timed(fn: Callable[[], object], repeats: int, device: th.device) -> float:
    """Seconds per call of ``fn``, after one untimed warm-up call."""
    fn()
    if device.type == "cuda":
        th.cuda.synchronize()
    start = time.perf_counter()
    for _ in range(repeats):
        fn()
    if device.type == "cuda":
        th.cuda.synchronize()
    return (time.perf_counter() - start) / repeats


def machine_line(device: th.device) -> str:
    """One line naming the machine and, on CUDA, the card and its memory."""
    cpu = f"{run_record.cpu_model() or 'cpu'}, {run_record.cpu_identity() or 'unknown generation'}"
    cpu += ", AMX" if th.cpu._is_amx_tile_supported() else ", no AMX"
    text = f"# {platform.node()}: {os.cpu_count()} CPUs ({cpu}), torch {th.__version__}, {th.get_num_threads()} threads"
    if device.type == "cuda":
        props = th.cuda.get_device_properties(device)
        text += f"\n# CUDA {th.version.cuda}: {props.name}, {props.total_memory / 2**30:.1f} GiB"
    return text


def filled_model(device: th.device | str, batch_size: int, **kwargs: Any) -> DrQV2:
    """A DrQ-v2 (reference networks, seed 0, ``kwargs`` on top) over a replay of 4 batches of random frames."""
    model = DrQV2(
        "CnnPolicy",
        StackedNoiseEnv(),
        buffer_size=4 * batch_size,
        batch_size=batch_size,
        learning_starts=0,
        device=device,
        seed=0,
        replay_buffer_kwargs={"frame_stack": 3},
        **kwargs,
    )
    model.set_logger(Logger(folder=None, output_formats=[]))  # train() records metrics; learn() would set it
    buffer = frame_replay(model)
    fill_replay(buffer, buffer.buffer_size, np.random.default_rng(0))
    model.num_timesteps = 100_000  # mid-schedule; the std only scales noise
    return model


def frame_replay(model: DrQV2) -> FrameStackReplayBuffer:
    """The model's replay buffer, which these timings need to be DrQ-v2's frame-storing one."""
    if not isinstance(model.replay_buffer, FrameStackReplayBuffer):
        raise TypeError(f"the timings need a FrameStackReplayBuffer, got {type(model.replay_buffer).__name__}")
    return model.replay_buffer


def bench_updates(device: th.device, batch_size: int, repeats: int) -> None:
    """Print updates/s for each compute setting."""
    model = filled_model(device, batch_size)
    buffer = frame_replay(model)
    sample = timed(lambda: buffer.sample(batch_size), repeats * 3, device)
    print(f"sample (uint8 stacks rebuilt from frames)  {sample * 1e3:8.1f} ms per batch")
    if device.type == "cuda":
        buffer.pin_memory = True
        pinned = timed(lambda: buffer.sample(batch_size), repeats * 3, device)
        buffer.pin_memory = False
        print(f"sample, pin_memory (page-locked gather)   {pinned * 1e3:8.1f} ms per batch")
    batch = buffer.sample(batch_size).observations
    for mode in ("grid_sample", "crop"):
        augment = timed(lambda: RandomShiftsAug(4, mode)(batch), repeats * 3, device)  # noqa: B023
        print(f"random-shift augmentation {mode:>11s}      {augment * 1e3:8.1f} ms per batch (twice per update)")
    header = f"{'compute_dtype':>14s} {'channels_last':>14s} {'augmentation':>12s}"
    print(f"{header} {'s/update':>9s} {'updates/s':>10s} {'speed-up':>9s}")
    baseline = None
    for dtype, channels_last, mode in SETTINGS:
        model.policy.set_compute(dtype, channels_last)
        model.augmentation = RandomShiftsAug(4, mode)
        if device.type == "cuda":
            th.cuda.reset_peak_memory_stats(device)
        seconds = timed(lambda: model.train(gradient_steps=1, batch_size=batch_size), repeats, device)
        baseline = baseline or seconds
        peak = (
            f"  peak GPU memory {th.cuda.max_memory_allocated(device) / 2**30:.2f} GiB" if device.type == "cuda" else ""
        )
        setting = f"{dtype:>14s} {channels_last!s:>14s} {mode:>12s}"
        print(f"{setting} {seconds:9.3f} {1 / seconds:10.2f} {baseline / seconds:8.2f}x{peak}", flush=True)
    bench_prefetch(model, batch_size, repeats, device, sample)


def bench_prefetch(model: DrQV2, batch_size: int, repeats: int, device: th.device, sample: float) -> None:
    """Print the update of the last setting with and without ``prefetch`` and, on CUDA, ``pin_memory``.

    Each case is timed in 3 rounds, alternating with the plain update (medians). ``hidden`` is
    the part of one sample's time the case took off the update.
    """
    buffer = frame_replay(model)
    cases = [("prefetch", True, False)]
    if device.type == "cuda":
        cases += [("pin_memory", False, True), ("pin_memory + prefetch", True, True)]

    def update_with(prefetch: bool, pinned: bool) -> float:
        model.prefetch, buffer.pin_memory = prefetch, pinned
        return timed(lambda: model.train(gradient_steps=1, batch_size=batch_size), repeats, device)

    for label, prefetch, pinned in cases:
        times: dict[bool, list[float]] = {False: [], True: []}
        for _ in range(3):
            times[False].append(update_with(False, False))
            times[True].append(update_with(prefetch, pinned))
        plain, case = (float(np.median(times[c])) for c in (False, True))
        print(
            f"{label + ' (3 alternating rounds, medians)':42s} off {plain:.3f} s/update, on {case:.3f} s/update: "
            f"{plain / case:.3f}x, hidden {(plain - case) * 1e3:.1f} of {sample * 1e3:.1f} ms sampling",
            flush=True,
        )
    update_with(False, False)


def bench_env(seconds: float) -> None:
    """Print agent steps/s of reach_site at action repeat 2."""
    print(f"{'task':12s} {'action_repeat':>13s} {'quality':>8s} {'agent steps/s':>14s} {'frames/s':>9s}")
    for quality in ("default", "fast"):
        env = wrappers.make_env("reach_site", frame_stack=3, action_repeat=2, render_quality=quality)
        rng = np.random.default_rng(0)
        env.reset(seed=0)
        for _ in range(3):
            env.step(rng.uniform(-1, 1, ACTION_DIM).astype(np.float32))
        steps, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds:
            _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, ACTION_DIM).astype(np.float32))
            steps += 1
            if terminated or truncated:
                env.reset()
        rate = steps / (time.perf_counter() - start)
        env.close()
        print(f"{'reach_site':12s} {2:>13d} {quality:>8s} {rate:>14.1f} {2 * rate:>9.1f}", flush=True)


def bench_memory() -> None:
    """Print replay bytes per transition, ours against SB3's default buffer."""
    space = spaces.Box(0, 255, (9, 84, 84), np.uint8)
    action_space = spaces.Box(-1, 1, (ACTION_DIM,), np.float32)
    n = 10_000
    ours = FrameStackReplayBuffer(n, space, action_space, device="cpu", frame_stack=3, n_steps=3, gamma=0.99)
    sb3 = ReplayBuffer(n, space, action_space, device="cpu")  # np.zeros: reserved, not touched
    sb3_bytes = sum(a.nbytes for a in (sb3.observations, sb3.next_observations, sb3.actions, sb3.rewards))
    sb3_bytes += sum(a.nbytes for a in (sb3.dones, sb3.timeouts))
    frame = 3 * 84 * 84
    print(f"{'replay':34s} {'bytes/transition':>16s} {'x one frame':>12s} {'1e6 transitions':>16s}")
    for name, per in (
        ("SB3 ReplayBuffer (obs + next_obs)", sb3_bytes / n),
        ("FrameStackReplayBuffer (allocated)", ours.nbytes / n),
    ):
        print(f"{name:34s} {per:16,.0f} {per / frame:12.2f} {per * 1e6 / 1e9:13.1f} GB")
    used = frame * (EPISODE + 1) / EPISODE
    print(f"{'  frames used, 125-step episodes':34s} {used:16,.0f} {used / frame:12.2f}")


def main() -> None:
    """Parse flags and print the three measurements."""
    parser = argparse.ArgumentParser(description="DrQ-v2 updates/s, env steps/s and replay bytes on this machine")
    parser.add_argument("--device", default="cpu", help="cpu, cuda or cuda:N")
    parser.add_argument("--repeats", type=int, default=3, help="timed updates per setting (after one warm-up)")
    parser.add_argument("--batch-size", type=int, default=256)
    parser.add_argument("--env-seconds", type=float, default=20.0, help="seconds per env case (0: skip)")
    parser.add_argument("--threads", type=int, default=0, help="torch threads (0: torch's default)")
    args = parser.parse_args()
    if args.repeats < 1 or args.batch_size < 2:
        parser.error("--repeats must be >= 1 and --batch-size >= 2")
    if args.threads > 0:
        th.set_num_threads(args.threads)
    device = th.device(args.device)
    if device.type == "cuda" and not th.cuda.is_available():
        parser.error("--device cuda: no CUDA device is available")
    print(machine_line(device))
    print(f"## updates, batch {args.batch_size}, 9x84x84 uint8, device {device}, {args.repeats} timed per setting")
    bench_updates(device, args.batch_size, args.repeats)
    if args.env_seconds > 0:
        print(f"## env, MUJOCO_GL={wrappers.select_gl_backend().backend}, {args.env_seconds:.0f} s per case")
        bench_env(args.env_seconds)
    print("## replay memory")
    bench_memory()


if __name__ == "__main__":
    main()
