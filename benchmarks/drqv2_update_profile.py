"""Where one DrQ-v2 update's time goes, operation by operation, beside the convolution floor (prints figures).

    python benchmarks/drqv2_update_profile.py [--threads 2] [--updates 20] [--rounds 5]
    # and the reference's own update beside ours (a facebookresearch/drqv2 checkout, outside
    # this repo, with hydra-core importable: pip install --target DEPS hydra-core):
    PYTHONPATH=DEPS python benchmarks/drqv2_update_profile.py --reference PATH/TO/drqv2

The update is the default protocol's (batch 256, 3x84x84 frame stacks, compute_dtype auto,
channels_last, crop shifts) on a replay of random frames (``benchmarks/drqv2_speed.py``'s).

1. **Floor**: the encoder's four convolutions alone, as the update runs them: 256 augmented
   observations forward and backward (weight gradients, as the critic loss needs), 256 next
   observations forward without gradients; alternated with whole updates, ``--rounds`` times,
   medians. The ratio update / floor is what issue 26 measures.
2. **Phases**: ``torch.profiler`` over ``--updates`` updates, with a ``record_function`` around
   each part of ``DrQV2.train`` (sample, augment, encoder forward, target, critic forward and
   loss, backward, each optimizer step, actor, target update): inclusive time per update.
3. **Operations**: the same profile by operator (self time, calls, FLOPs where torch counts
   them, input shapes), grouped into convolution, linear (matmul), LayerNorm, element-wise,
   casts and copies, optimizer and the rest, with the bytes the copies and casts move.

With ``--reference``, each round also times the reference's ``DrQV2Agent.update`` (its default
config: lr 1e-4, feature_dim 50, hidden_dim 1024, tau 0.01, reach_duplo's stddev schedule) on one
batch of the same replay, handed to it as its data loader would (numpy arrays; its loader runs
in worker processes, so the sampling is outside its timing, while ours includes ``sample``).

The profiler adds a little overhead per operator; phase and operation tables are shares of the
profiled time, the floor ratio comes from unprofiled timings.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import torch as th

sys.path.insert(0, str(Path(__file__).parent))
from drqv2_speed import filled_model, machine_line

from drqv2 import DrQV2
from drqv2.policies import DrQV2Encoder

#: Operator name patterns of each group, first match wins (aten names and autograd nodes).
GROUPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("convolution", ("conv", "Convolution")),
    ("linear (matmul)", ("addmm", "aten::mm", "aten::bmm", "matmul", "linear", "MmBackward", "AddmmBackward")),
    ("LayerNorm", ("layer_norm", "LayerNorm")),
    ("optimizer (Adam)", ("_foreach", "adam", "Adam", "lerp", "addcdiv", "addcmul", "sqrt")),
    ("casts and copies", ("aten::to", "_to_copy", "copy_", "contiguous", "clone", "ToCopyBackward", "empty_like")),
    ("augmentation (crop, pad)", ("pad", "gather", "index", "slice", "narrow", "unfold")),
)


def group_of(name: str) -> str:
    """The group of an operator (``other`` when no pattern matches)."""
    for group, patterns in GROUPS:
        if any(p in name for p in patterns):
            return group
    return "other (element-wise, reductions, autograd bookkeeping)"


def _encoder(model: DrQV2) -> DrQV2Encoder:
    encoder = model.policy.features_extractor
    if not isinstance(encoder, DrQV2Encoder):
        raise TypeError(f"not a DrQ-v2 encoder: {type(encoder).__name__}")
    return encoder


def conv_floor(model: DrQV2, batch_size: int) -> Callable[[], None]:
    """The update's convolutions alone: obs forward + weight-gradient backward, next_obs forward."""
    encoder = _encoder(model)
    if model.replay_buffer is None:
        raise ValueError("the model has no replay buffer")
    batch = model.replay_buffer.sample(batch_size)
    obs = model.augmentation(batch.observations).float() / 255.0 - 0.5
    nxt = model.augmentation(batch.next_observations).float() / 255.0 - 0.5
    if encoder.channels_last:
        obs, nxt = (x.contiguous(memory_format=th.channels_last) for x in (obs, nxt))
    bf16 = encoder.compute_dtype == "bfloat16"
    convnet = encoder.convnet

    convs = [layer for layer in convnet if isinstance(layer, th.nn.Conv2d)]

    def stack(x: th.Tensor) -> th.Tensor:
        for conv in convs:  # the convolutions only: no ReLU, no normalisation, no flatten
            x = conv(x)
        return x

    def run() -> None:
        with th.autocast(device_type=obs.device.type, dtype=th.bfloat16, enabled=bf16):
            out = stack(obs)
        th.autograd.backward(out.float().sum())
        with th.no_grad(), th.autocast(device_type=nxt.device.type, dtype=th.bfloat16, enabled=bf16):
            stack(nxt)
        for p in convnet.parameters():
            p.grad = None

    return run


def conv_flops(model: DrQV2, batch_size: int) -> float:
    """FLOPs of :func:`conv_floor` (2 per multiply-add).

    obs: forward, weight gradients, and input gradients of every layer but the first (the
    images need none); next_obs: forward.
    """
    shape = model.observation_space.shape
    if shape is None:
        raise ValueError("the model's observation space has no shape")
    x = th.zeros(1, *shape)
    forward, first = 0.0, 0.0
    for layer in _encoder(model).convnet:
        y = layer(x)
        if isinstance(layer, th.nn.Conv2d):
            flops = 2.0 * layer.kernel_size[0] * layer.kernel_size[1] * layer.in_channels * y.numel()
            first = first or flops
            forward += flops
        x = y
    return batch_size * (forward * 3 - first + forward)


def reference_update(reference: Path, model: DrQV2, batch_size: int) -> Callable[[], None]:
    """The reference's own ``DrQV2Agent.update`` (facebookresearch/drqv2 at ``reference``) on one batch.

    The agent is built with the reference's default config on this model's shapes; the batch is
    one sample of this model's replay as numpy arrays, served as the reference's replay iterator
    would serve it. Its file is loaded under another module name (it is also ``drqv2``).
    """
    import importlib.util
    import itertools

    source = reference / "drqv2.py"
    if not source.is_file():
        raise FileNotFoundError(f"--reference {reference}: no drqv2.py there (a facebookresearch/drqv2 checkout)")
    sys.path.insert(0, str(reference))  # its ``import utils``
    spec = importlib.util.spec_from_file_location("reference_drqv2", source)
    if spec is None or spec.loader is None:
        raise ImportError(source)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    obs_shape, action_shape = model.observation_space.shape, model.action_space.shape
    agent = module.DrQV2Agent(
        obs_shape=obs_shape,
        action_shape=action_shape,
        device="cpu",
        lr=1e-4,
        feature_dim=50,
        hidden_dim=1024,
        critic_target_tau=0.01,
        num_expl_steps=2000,
        update_every_steps=2,
        stddev_schedule="linear(1.0,0.1,500000)",
        stddev_clip=0.3,
        use_tb=True,
    )
    if model.replay_buffer is None:
        raise ValueError("the model has no replay buffer")
    sample = model.replay_buffer.sample(batch_size)
    discounts = getattr(sample, "discounts", None)  # gamma^n per sample (n-step windows)
    discount = (discounts if discounts is not None else th.full_like(sample.rewards, 0.99**3)).numpy()
    batch = (
        sample.observations.numpy(),
        sample.actions.numpy(),
        sample.rewards.numpy(),
        discount,
        sample.next_observations.numpy(),
    )
    replay = itertools.repeat(batch)
    return lambda: agent.update(replay, 100_000)


@contextmanager
def phases(model: DrQV2) -> Iterator[None]:
    """Wrap the parts of ``DrQV2.train`` in ``record_function`` scopes (undone on exit)."""
    from torch.profiler import record_function

    patched: list[tuple[Any, str, Any]] = []

    def wrap(owner: Any, attr: str, label: str) -> None:
        original = getattr(owner, attr)

        def wrapped(*args: Any, **kwargs: Any) -> Any:
            with record_function(label):
                return original(*args, **kwargs)

        patched.append((owner, attr, original))
        setattr(owner, attr, wrapped)

    policy = model.policy
    wrap(model, "_next_batch", "phase: replay sample")
    wrap(model, "augmentation", "phase: augmentation (x2)")
    wrap(model, "_target_q", "phase: target (next encode, actor, target critic; no grad)")
    wrap(model, "_actor_step", "phase: actor step (forward, backward, Adam)")
    wrap(policy.encoder_optimizer, "step", "phase: encoder Adam")
    wrap(policy.critic_optimizer, "step", "phase: critic Adam")
    wrap(th.autograd, "backward", "phase: backward")
    wrap(model.encoder, "forward", "phase: encoder forward")
    wrap(model.critic, "forward", "phase: critic forward")
    import drqv2.drqv2 as module

    wrap(module, "polyak_update", "phase: target critic Polyak update")
    try:
        yield
    finally:
        for owner, attr, original in reversed(patched):
            setattr(owner, attr, original)


def profile(model: DrQV2, batch_size: int, updates: int) -> None:
    """Print the phase and operation tables of ``updates`` profiled updates."""
    from torch.profiler import ProfilerActivity
    from torch.profiler import profile as torch_profile

    model.train(gradient_steps=2, batch_size=batch_size)  # warm-up
    with phases(model), torch_profile(activities=[ProfilerActivity.CPU], record_shapes=True, with_flops=True) as prof:
        start = time.perf_counter()
        model.train(gradient_steps=updates, batch_size=batch_size)
        wall = time.perf_counter() - start
    print(f"\n## Profiled: {updates} updates, {wall / updates * 1e3:.0f} ms per update under the profiler\n")
    events = prof.key_averages()
    rows = [(e.key, e.cpu_time_total / updates / 1e3, e.count / updates) for e in events if e.key.startswith("phase:")]
    print(
        "| phase (inclusive; phases nest: the actor step holds its own forward and backward) | ms per update | calls |"
    )
    print("|---|---|---|")
    for key, ms, calls in sorted(rows, key=lambda r: -r[1]):
        print(f"| {key.removeprefix('phase: ')} | {ms:.1f} | {calls:g} |")
    ops = [e for e in events if not e.key.startswith("phase:") and not e.key.startswith("ProfilerStep")]
    total_self = sum(e.self_cpu_time_total for e in ops) / updates / 1e3
    by_group: dict[str, list[float]] = defaultdict(lambda: [0.0, 0.0])
    for e in ops:
        entry = by_group[group_of(e.key)]
        entry[0] += e.self_cpu_time_total / updates / 1e3
        entry[1] += (e.flops or 0) / updates
    print("\n| operation group | self ms per update | share | GFLOP per update (torch's count) | GFLOP/s |")
    print("|---|---|---|---|---|")
    for group, (ms, flops) in sorted(by_group.items(), key=lambda g: -g[1][0]):
        speed = f"{flops / 1e9 / (ms / 1e3):.0f}" if flops and ms else ""
        print(f"| {group} | {ms:.1f} | {ms / total_self:.0%} | {flops / 1e9:.2f} | {speed} |")
    print(f"| all operators | {total_self:.1f} | 100% | | |")
    print("\n| operator | group | self ms per update | calls per update | GFLOP | input shapes (first) |")
    print("|---|---|---|---|---|---|")
    shaped = prof.key_averages(group_by_input_shape=True)
    top = sorted((e for e in shaped if not e.key.startswith("phase:")), key=lambda e: -e.self_cpu_time_total)[:30]
    for e in top:
        shapes = str(e.input_shapes)[:70]
        gflop = f"{(e.flops or 0) / updates / 1e9:.2f}" if e.flops else ""
        print(
            f"| {e.key} | {group_of(e.key)} | {e.self_cpu_time_total / updates / 1e3:.1f} | "
            f"{e.count / updates:g} | {gflop} | {shapes} |"
        )


def main(argv: list[str] | None = None) -> int:
    """Floor, phases and operations of the default DrQ-v2 update on this machine."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=2, help="torch threads")
    parser.add_argument("--updates", type=int, default=20, help="profiled updates")
    parser.add_argument("--rounds", type=int, default=5, help="alternating timed rounds of update and floor")
    parser.add_argument("--batch-size", type=int, default=256)
    parser.add_argument("--setting", action="append", default=[], help="key=value DrQ-v2 arguments on top")
    parser.add_argument("--reference", type=Path, help="a facebookresearch/drqv2 checkout: time its update too")
    args = parser.parse_args(argv)
    th.set_num_threads(args.threads)
    th.manual_seed(0)
    kwargs: dict[str, Any] = {"compute_dtype": "auto", "channels_last": True, "augmentation_mode": "crop"}
    for item in args.setting:
        key, _, value = item.partition("=")
        kwargs[key] = {"true": True, "false": False}.get(value, value)
    model = filled_model("cpu", args.batch_size, **kwargs)
    print(machine_line(th.device("cpu")))
    print(f"# settings: {kwargs} (compute_dtype in use: {model.compute_dtype_in_use}), batch {args.batch_size}")
    floor = conv_floor(model, args.batch_size)
    update = lambda: model.train(gradient_steps=1, batch_size=args.batch_size)  # noqa: E731
    timed: dict[str, tuple[Callable[[], Any], list[float]]] = {"update": (update, []), "floor": (floor, [])}
    if args.reference is not None:
        timed["reference"] = (reference_update(args.reference, model, args.batch_size), [])
    for fn, _ in timed.values():
        fn()
    for _ in range(args.rounds):
        for fn, out in timed.values():
            start = time.perf_counter()
            fn()
            out.append(time.perf_counter() - start)
    updates, floors = timed["update"][1], timed["floor"][1]
    f, u = statistics.median(floors), statistics.median(updates)
    flops = conv_flops(model, args.batch_size)
    rate = flops / f / 1e12
    print(
        f"\nupdate {u * 1e3:.0f} ms; convolution floor {f * 1e3:.0f} ms ({flops / 1e9:.0f} GFLOP, {rate:.2f} TFLOP/s)"
    )
    each = [round(x * 1e3) for x in updates]
    print(f"update / floor = {u / f:.2f} (medians of {args.rounds} alternating rounds; updates {each} ms)")
    if args.reference is not None:
        r = statistics.median(timed["reference"][1])
        each = [round(x * 1e3) for x in timed["reference"][1]]
        print(
            f"reference update {r * 1e3:.0f} ms ({each} ms): reference / ours = {r / u:.2f}, "
            f"reference / floor = {r / f:.2f}"
        )
    profile(model, args.batch_size, args.updates)
    return 0


if __name__ == "__main__":
    sys.exit(main())
