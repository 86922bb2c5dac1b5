"""Does ``torch.compile`` speed up the DrQ-v2 update? Eager and compiled side by side (prints figures).

    python benchmarks/drqv2_compile.py [--device cpu|cuda] [--rounds 4] [--repeats 3] [--threads 1]

Two models with the same seed and the default protocol's arithmetic (bfloat16 autocast,
channels_last, crop shifts, batch 256, 9x84x84 uint8, the reference networks); in the second the
encoder, actor and critics are wrapped by ``torch.compile`` (inductor, default mode: forward and
backward are compiled; the optimiser steps and the Polyak update stay eager). One warm-up update
each (the compiled one's includes compilation, printed), then ``--rounds`` alternating rounds of
``--repeats`` updates, so both see the same machine load; the medians are compared. Nothing here
changes what the project trains with: the figure decides whether compilation becomes an option.
"""

from __future__ import annotations

import argparse
import statistics
import time

import torch as th
from drqv2_speed import filled_model, machine_line

from drqv2 import DrQV2


def make_model(device: str, batch_size: int) -> DrQV2:
    """A DrQ-v2 of the default protocol's arithmetic over a filled replay of random frames."""
    return filled_model(device, batch_size, compute_dtype="bfloat16", channels_last=True, augmentation_mode="crop")


def compile_networks(model: DrQV2) -> None:
    """Wrap encoder, actor and both critics in ``torch.compile`` (the aliases follow)."""
    policy = model.policy
    for name in ("encoder", "actor", "critic", "critic_target"):
        setattr(policy, name, th.compile(getattr(policy, name)))
    model._create_aliases()


def seconds_per_update(model: DrQV2, repeats: int, device: th.device) -> float:
    """Mean seconds of one ``train`` call over ``repeats``."""
    if device.type == "cuda":
        th.cuda.synchronize()
    start = time.perf_counter()
    for _ in range(repeats):
        model.train(gradient_steps=1, batch_size=model.batch_size)
    if device.type == "cuda":
        th.cuda.synchronize()
    return (time.perf_counter() - start) / repeats


def main() -> None:
    """Build both, warm up, alternate, print."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--device", default="cpu")
    p.add_argument("--batch-size", type=int, default=256)
    p.add_argument("--rounds", type=int, default=4)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--threads", type=int, default=1, help="torch threads (0: torch's default)")
    args = p.parse_args()
    if args.rounds < 1 or args.repeats < 1:
        p.error("--rounds and --repeats must be >= 1")
    if args.threads > 0:
        th.set_num_threads(args.threads)
    device = th.device(args.device)
    print(machine_line(device))
    models = {"eager": make_model(args.device, args.batch_size), "compiled": make_model(args.device, args.batch_size)}
    compile_networks(models["compiled"])
    for name, model in models.items():
        start = time.perf_counter()
        model.train(gradient_steps=1, batch_size=args.batch_size)
        print(f"{name:9s} first update {time.perf_counter() - start:7.1f} s (compilation included)", flush=True)
    times: dict[str, list[float]] = {name: [] for name in models}
    for _ in range(args.rounds):
        for name, model in models.items():
            times[name].append(seconds_per_update(model, args.repeats, device))
    medians = {name: statistics.median(values) for name, values in times.items()}
    print(f"# {args.rounds} alternating rounds x {args.repeats} updates, batch {args.batch_size}, device {device}")
    for name, value in medians.items():
        print(f"{name:9s} median {value:.3f} s/update   best {min(times[name]):.3f}")
    print(f"compiled speed-up (medians): {medians['eager'] / medians['compiled']:.2f}x")


if __name__ == "__main__":
    main()
