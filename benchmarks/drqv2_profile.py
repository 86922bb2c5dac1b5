"""Where the time of a pixel training step goes: DrQ-v2 and pixel SAC (prints figures; asserts nothing).

    python benchmarks/drqv2_profile.py [--algos drqv2 sac] [--device cpu|cuda] [--seed-steps 300]
        [--train-steps 120] [--task reach_duplo] [--torch-threads 1] [--out results/benchmarks/...]
    python benchmarks/drqv2_profile.py --algos drqv2:reference-arithmetic drqv2 drqv2:prefetch ...

Each algorithm trains its real ``default``-protocol entry (networks, batch, update cadence,
env settings, replay buffer) through the same code path as ``harness.train``, in two timed
phases: the seed phase (uniform actions, no updates: ``learning_starts`` = ``--seed-steps``)
and training (after a short untimed warm-up). Methods on the path are wrapped with timers;
nested ones are subtracted, so every row is exclusive and the rows add up to the wall time:

- physics: ``composer.Environment.step`` (MuJoCo steps and the state observables);
- episode resets: ``composer.Environment.reset`` (the task's episode initialisation);
- rendering: the camera observation (``wrappers.factory._render_camera``);
- wrappers + vec env: the rest of ``VecEnv.step`` (copies, frame stack, action repeat, monitor);
- action selection: ``_sample_action`` (the policy forward once training, uniform before);
- replay add: ``_store_transition`` (SB3's copy of the transition and the buffer's ``add``);
- replay sample: ``replay_buffer.sample`` minus its host-to-device copy;
- host-to-device: the buffer's ``to_torch``;
- update math: ``train`` minus sampling (augmentation, forward, backward, optimiser steps);
- callbacks: the outermost ``CallbackList.on_step`` (evaluation is off here);
- SB3 loop: what is left (``collect_rollouts``' own bookkeeping, logging).

An entry ``algo:variant`` changes the default entry by :data:`VARIANTS`: ``reference-arithmetic``
is the DrQ-v2 reference's arithmetic (fp32, NCHW, bilinear grid_sample shifts: what the ``paper``
protocol trains with), ``prefetch`` draws batches on a background thread (:mod:`drqv2.prefetch`;
only the main thread is timed, so its draws leave the "replay sample" row), ``pinned`` gathers
the stacks into page-locked memory and copies them with ``non_blocking`` (CUDA only; the
buffer's ``pin_memory``), ``pinned-prefetch`` both. With several
entries the report ends with each one's training agent steps/s against the first's.

``--limit`` adds, for each DrQ-v2 entry, the loop against this machine's own limit: one update
cycle (``train_freq`` agent steps, ``gradient_steps`` updates) can go no faster than the
encoder's convolutions alone (the floor of ``benchmarks/drqv2_update_profile.py``, timed here
on the same model, batch and threads, median of ``--floor-rounds``) plus the cycle's agent steps
at the seed phase's speed (simulation, rendering and wrappers with no update). It prints
training frames/s (agent steps x action repeat) beside the limit's, their ratio, and what
stands between them, block by block: each block's time per cycle in training over the limit's
share of it.

On CUDA every timed block synchronises the device first and last, so asynchronous kernels are
charged to the block that launched them (it slows the loop a little; the split is what counts).
The thread settings (torch threads, ``OMP_NUM_THREADS``, ``LP_NUM_THREADS`` for llvmpipe,
``MUJOCO_GL``) are printed with the figures. Compare figures only within one run: this kind of
machine varies up to 2x between days.
"""

from __future__ import annotations

import argparse
import os
import sys
import threading
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

import wrappers  # noqa: F401  (chooses the GL backend before dm_control is imported)

ROOT = Path(__file__).resolve().parent.parent
#: ``algo:variant`` -> the hyperparameters it changes in the default-protocol entry.
VARIANTS: dict[str, list[str]] = {
    "reference-arithmetic": ["compute_dtype:float32", "channels_last:False", "augmentation_mode:grid_sample"],
    "prefetch": ["prefetch:True"],
    "pinned": ["replay_buffer_kwargs:{frame_stack: 3, pin_memory: true}"],
    "pinned-prefetch": ["replay_buffer_kwargs:{frame_stack: 3, pin_memory: true}", "prefetch:True"],
}
#: Rows in print order: (label, key). "sb3_loop" is the remainder.
ROWS = [
    ("physics", "physics"),
    ("episode resets", "reset"),
    ("rendering", "render"),
    ("wrappers + vec env", "wrappers"),
    ("action selection", "action"),
    ("replay add", "store"),
    ("replay sample", "sample"),
    ("host-to-device", "to_device"),
    ("update math", "update"),
    ("callbacks", "callbacks"),
    ("SB3 loop", "sb3_loop"),
]


class Timers:
    """Inclusive seconds per key, from wrapped callables; ``sync`` runs before and after each."""

    def __init__(self, sync: Callable[[], None] | None = None) -> None:
        self.seconds: dict[str, float] = defaultdict(float)
        self.calls: dict[str, int] = defaultdict(int)
        self._sync = sync or (lambda: None)
        self._depth: dict[str, int] = defaultdict(int)

    def wrap(self, owner: Any, attr: str, key: str, outermost_only: bool = False) -> None:
        """Replace ``owner.attr`` (an instance, class or module) by a timed version."""
        original = getattr(owner, attr)

        def timed(*args: Any, **kwargs: Any) -> Any:
            # The wall time is the main thread's: a background thread's calls are not charged.
            if (outermost_only and self._depth[key]) or threading.current_thread() is not threading.main_thread():
                return original(*args, **kwargs)
            self._depth[key] += 1
            self._sync()
            start = time.perf_counter()
            try:
                return original(*args, **kwargs)
            finally:
                self._sync()
                self.seconds[key] += time.perf_counter() - start
                self.calls[key] += 1
                self._depth[key] -= 1

        setattr(owner, attr, timed)

    def snapshot(self) -> tuple[dict[str, float], dict[str, int]]:
        """Copies of the current totals."""
        return dict(self.seconds), dict(self.calls)


def exclusive(inclusive: dict[str, float], wall: float) -> dict[str, float]:
    """Turn inclusive totals of nested blocks into exclusive rows that sum to ``wall``."""
    get = inclusive.get
    rows = {
        "physics": get("physics", 0.0),
        "reset": get("reset", 0.0),
        "render": get("render", 0.0),
        "action": get("action", 0.0),
        "store": get("store", 0.0),
        "to_device": get("to_device", 0.0),
        "callbacks": get("callbacks", 0.0),
    }
    rows["wrappers"] = get("env_step", 0.0) - rows["physics"] - rows["reset"] - rows["render"]
    rows["sample"] = get("sample", 0.0) - rows["to_device"]
    rows["update"] = get("train", 0.0) - get("sample", 0.0)
    rows["sb3_loop"] = wall - sum(rows.values())
    return rows


def diff(after: dict[str, Any], before: dict[str, Any]) -> dict[str, Any]:
    """Per-key ``after - before``."""
    return {key: after[key] - before.get(key, 0) for key in after}


def build(algo: str, task: str, seed_steps: int, device: str, folder: Path, params: list[str]) -> tuple[Any, Any]:
    """The default-protocol entry changed by ``params``: model and Experiment, as ``harness.train`` builds them."""
    from harness.run.resolved import resolve
    from harness.train import build_experiment, parse_args

    argv = ["--algo", algo, "--env", task, "--protocol", "default", "-n", "1000000", "--seed", "0"]
    argv += ["--eval-freq", "-1", "--verbose", "0", "--device", device, "-f", str(folder)]
    argv += ["-params", f"learning_starts:{seed_steps}", *params]
    return build_experiment(resolve(parse_args(argv)))


def instrument(model: Any, timers: Timers) -> None:
    """Wrap every timed block of the loop (see the module docstring)."""
    from dm_control import composer
    from stable_baselines3.common.callbacks import CallbackList

    from drqv2.buffers import FrameStackReplayBuffer

    timers.wrap(composer.Environment, "step", "physics")
    timers.wrap(composer.Environment, "reset", "reset")
    timers.wrap(model.env, "step", "env_step")
    # The first learn() resets the vec env outside step(); its resets and renders belong here too.
    timers.wrap(model.env, "reset", "env_step")
    timers.wrap(model, "_sample_action", "action")
    timers.wrap(model, "_store_transition", "store")
    timers.wrap(model, "train", "train")
    timers.wrap(model.replay_buffer, "sample", "sample")
    timers.wrap(model.replay_buffer, "to_torch", "to_device")
    if isinstance(model.replay_buffer, FrameStackReplayBuffer):
        timers.wrap(model.replay_buffer, "_pinned_copy", "to_device")  # pin_memory's copy
    timers.wrap(CallbackList, "on_step", "callbacks", outermost_only=True)


def profile(entry: str, args: argparse.Namespace) -> list[dict[str, Any]]:
    """Train ``entry`` (``algo`` or ``algo:variant``) through both phases; one result row per phase."""
    import torch as th

    import wrappers.factory

    cuda = args.device.startswith("cuda")
    timers = Timers(sync=th.cuda.synchronize if cuda else None)
    # The camera callable is captured when the env is built, so it is wrapped before.
    timers.wrap(wrappers.factory, "_render_camera", "render")
    algo, _, variant = entry.partition(":")
    folder = args.folder / entry.replace(":", "-")
    model, experiment = build(
        algo, args.task, args.seed_steps, args.device, folder, VARIANTS[variant] if variant else []
    )
    instrument(model, timers)
    results: list[dict[str, Any]] = []
    phases = [("seed phase", args.seed_steps, True), ("warm-up", args.warmup_steps, False)]
    phases.append(("training", args.train_steps, True))
    first = True
    for phase, steps, keep in phases:
        before, calls_before = timers.snapshot()
        start_steps, start = model.num_timesteps, time.perf_counter()
        model.learn(steps, reset_num_timesteps=first, callback=experiment.callbacks or None)
        first = False
        wall = time.perf_counter() - start
        after, calls_after = timers.snapshot()
        if not keep:
            continue
        agent_steps = model.num_timesteps - start_steps
        calls = diff(calls_after, calls_before)
        results.append(
            {
                "algo": entry,
                "phase": phase,
                "agent_steps": agent_steps,
                "wall_s": wall,
                "updates": calls.get("train", 0),
                "rows": exclusive(diff(after, before), wall),
            }
        )
    if args.limit and algo == "drqv2":
        results[-1]["limit"] = cycle_limit(model, experiment, results[0], args.floor_rounds)
    if model.env is not None:
        model.env.close()
    return results


def cycle_limit(model: Any, experiment: Any, seed_phase: dict[str, Any], rounds: int) -> dict[str, float]:
    """The facts of the loop's limit for one DrQ-v2 model (see ``--limit`` in the module docstring)."""
    import statistics

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from drqv2_update_profile import conv_floor

    floor = conv_floor(model, model.batch_size)
    floor()  # untimed: oneDNN picks and caches its kernels on the first call
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        floor()
        times.append(time.perf_counter() - start)
    return {
        "floor_s": statistics.median(times),
        "seed_step_s": seed_phase["wall_s"] / seed_phase["agent_steps"],
        "train_freq": float(model.train_freq.frequency),
        "gradient_steps": float(model.gradient_steps),
        "action_repeat": float(experiment.run.env.action_repeat),
    }


def limit_report(result: dict[str, Any], seed_phase: dict[str, Any]) -> list[str]:
    """Training frames/s against the limit, and the blocks between them, per update cycle."""
    lim = result["limit"]
    cycle_steps = lim["train_freq"]
    frames_per_cycle = cycle_steps * lim["action_repeat"]
    floor_cycle = lim["gradient_steps"] * lim["floor_s"]
    limit_cycle = floor_cycle + cycle_steps * lim["seed_step_s"]
    cycles = result["agent_steps"] / cycle_steps
    train_cycle = result["wall_s"] / cycles
    lines = [
        f"## {result['algo']}: training against this machine's limit, per update cycle "
        f"({cycle_steps:.0f} agent steps = {frames_per_cycle:.0f} frames, {lim['gradient_steps']:.0f} update)",
        f"convolution floor (median of timed rounds)   {1000 * lim['floor_s']:>9.1f} ms",
        f"seed-phase agent step (no update)            {1000 * lim['seed_step_s']:>9.1f} ms",
        f"limit: one cycle                             {1000 * limit_cycle:>9.1f} ms = "
        f"{frames_per_cycle / limit_cycle:.2f} frames/s",
        f"training: one cycle                          {1000 * train_cycle:>9.1f} ms = "
        f"{frames_per_cycle / train_cycle:.2f} frames/s",
        f"training / limit                             {limit_cycle / train_cycle:>9.2f}x",
        "",
        "what stands between (ms per cycle: training, the limit's share, the difference)",
    ]
    seed_rows = seed_phase["rows"]
    seed_steps = seed_phase["agent_steps"]
    for label, key in ROWS:
        spent = 1000 * result["rows"][key] / cycles
        allowed = 1000 * cycle_steps * seed_rows[key] / seed_steps
        if key == "update":
            allowed += 1000 * floor_cycle
            label = "update math (floor: convs)"
        if spent or allowed:
            lines.append(f"  {label:<28}{spent:>9.1f}{allowed:>9.1f}{spent - allowed:>+9.1f}")
    lines.append("")
    return lines


def report(results: list[dict[str, Any]], header: list[str]) -> str:
    """The text table: ms per agent step and share of the wall time, per phase."""
    lines = [*header, ""]
    for result in results:
        steps, wall = result["agent_steps"], result["wall_s"]
        lines.append(
            f"## {result['algo']}, {result['phase']}: {steps} agent steps in {wall:.1f} s = "
            f"{steps / wall:.2f} agent steps/s, {result['updates']} update calls"
        )
        lines.append(f"{'block':<22}{'ms/agent step':>15}{'share':>8}")
        for label, key in ROWS:
            seconds = result["rows"][key]
            lines.append(f"{label:<22}{1000 * seconds / max(steps, 1):>15.2f}{100 * seconds / wall:>7.1f}%")
        lines.append("")
        if "limit" in result:
            seed_phase = next(r for r in results if r["algo"] == result["algo"] and r["phase"] == "seed phase")
            lines += limit_report(result, seed_phase)
    training = [r for r in results if r["phase"] == "training"]
    if len(training) > 1:
        first = training[0]
        base = first["agent_steps"] / first["wall_s"]
        lines.append(f"## training agent steps/s against {first['algo']} (same run, same machine)")
        for result in training:
            rate = result["agent_steps"] / result["wall_s"]
            lines.append(f"{result['algo']:<30}{rate:>8.2f} agent steps/s {rate / base:>7.2f}x")
        lines.append("")
    return "\n".join(lines)


def main() -> None:
    """Profile each algorithm, print the tables and write them to ``--out``."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--algos", nargs="+", default=["drqv2", "sac"])
    p.add_argument("--task", default="reach_duplo")
    p.add_argument("--device", default="cpu")
    p.add_argument("--seed-steps", type=int, default=300, help="agent steps of the seed phase")
    p.add_argument("--warmup-steps", type=int, default=10, help="untimed training steps before the timed ones")
    p.add_argument("--train-steps", type=int, default=120, help="timed training agent steps")
    p.add_argument("--torch-threads", type=int, default=0, help="0: torch's default")
    p.add_argument("--folder", type=Path, default=Path("/tmp") / f"drqv2-profile-{os.getpid()}")
    p.add_argument("--out", type=Path, help="also write the report here")
    p.add_argument("--limit", action="store_true", help="DrQ-v2 entries: training frames/s against the limit")
    p.add_argument("--floor-rounds", type=int, default=5, help="timed rounds of the convolution floor (--limit)")
    args = p.parse_args()
    for entry in args.algos:
        variant = entry.partition(":")[2]
        if variant and variant not in VARIANTS:
            p.error(f"--algos {entry}: unknown variant {variant!r}; variants: {sorted(VARIANTS)}")
    import torch as th

    from harness.records import run_record

    if args.torch_threads > 0:
        th.set_num_threads(args.torch_threads)
    results = []
    for algo in args.algos:
        results += profile(algo, args)
    machine = run_record.machine()
    card = th.cuda.get_device_name() if args.device.startswith("cuda") else "no GPU used"
    header = [
        f"# Command: python benchmarks/drqv2_profile.py {' '.join(sys.argv[1:])}",
        f"# Date: {run_record.now()}, commit {run_record.git_state()['commit']}",
        f"# {machine['hostname']}: {machine['cpus']} CPUs ({machine['cpu']}, {machine['cpu_identity']}, "
        f"{machine['cpu_capability']}), {card}",
        f"# torch {th.__version__}, {th.get_num_threads()} torch threads, device {args.device}; "
        + ", ".join(f"{k}={os.environ.get(k, '(unset)')}" for k in ("OMP_NUM_THREADS", "LP_NUM_THREADS", "MUJOCO_GL")),
        f"# task {args.task}, default protocol entries; seed phase {args.seed_steps} agent steps, "
        f"training {args.train_steps} timed after {args.warmup_steps} untimed",
    ]
    text = report(results, header)
    print(text)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text + "\n")


if __name__ == "__main__":
    main()
