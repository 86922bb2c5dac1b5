"""Agent steps per second of the wrapped tasks on this machine (prints figures; asserts nothing).

    python benchmarks/env_speed.py [--seconds 20]

Cases: reach_site pixels at action repeat 1 and 2, default and fast render quality, and
reach_site_features. Uniform random actions; resets (which rebuild physics and GL context in
dm_control) are inside the timed loop, as they are in training. Run it on an idle machine: a
second busy process halves these numbers on 2 cores.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import time

import numpy as np

import wrappers

CASES: list[tuple[str, dict[str, object]]] = [
    ("reach_site", {"action_repeat": 1, "render_quality": "default"}),
    ("reach_site", {"action_repeat": 2, "render_quality": "default"}),
    ("reach_site", {"action_repeat": 1, "render_quality": "fast"}),
    ("reach_site", {"action_repeat": 2, "render_quality": "fast"}),
    ("reach_site_features", {"action_repeat": 1}),
    ("reach_site_features", {"action_repeat": 2}),
]


def measure(task: str, kwargs: dict[str, object], seconds: float, seed: int = 0) -> tuple[float, int]:
    """Return (agent steps/s, steps) for ``seconds`` of random actions after a short warm-up."""
    env = wrappers.make_env(task, **kwargs)  # type: ignore[arg-type]
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    for _ in range(5):
        env.step(rng.uniform(-1, 1, 9).astype(np.float32))
    steps = 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 9).astype(np.float32))
        steps += 1
        if terminated or truncated:
            env.reset()
    elapsed = time.perf_counter() - start
    env.close()
    return steps / elapsed, steps


def main() -> None:
    """Print one line per case and a header describing the machine."""
    parser = argparse.ArgumentParser(description="agent steps/s of the wrapped tasks")
    parser.add_argument("--seconds", type=float, default=20.0)
    args = parser.parse_args()
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    print(
        f"# commit {commit or 'unknown'}, {platform.node()}, {os.cpu_count()} CPUs, "
        f"MUJOCO_GL={wrappers.select_gl_backend().backend}, {args.seconds:.0f} s per case"
    )
    print(f"{'task':22s} {'action_repeat':>13s} {'quality':>8s} {'agent steps/s':>14s} {'control steps/s':>16s}")
    for task, kwargs in CASES:
        rate, _ = measure(task, kwargs, args.seconds)
        repeat = int(kwargs["action_repeat"])  # type: ignore[call-overload]
        quality = str(kwargs.get("render_quality", "-"))
        print(f"{task:22s} {repeat:>13d} {quality:>8s} {rate:>14.1f} {rate * repeat:>16.1f}", flush=True)


if __name__ == "__main__":
    main()
