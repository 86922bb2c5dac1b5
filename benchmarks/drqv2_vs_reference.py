"""A short DrQ-v2 run of ours beside the reference's own ``train.py``, quantity by quantity.

Issue 39's item 6: when a pixel curve falls short of the reference's, compare the intermediate
quantities of a short run on the same seed with facebookresearch/drqv2's own loop. Both runs
use reach_duplo at the reference's settings (4000 seed frames, then one update every 4 frames);
this script runs either side and then prints, per 250-frame training episode, what the
reference's logger reports (its per-episode means of every update's metrics) for both:
the episode's return, the mean n-step reward of the batches, the critic's target and Q1, the
critic and actor losses, and the exploration std. The two runs draw different random numbers
(the reference's torch and numpy streams against SB3's), so the rows agree in distribution and
trend, not number for number; what the environment gives both is compared exactly by
``--check-env`` (same seed, same actions: rewards, discounts, episode ends and pixels).

Ours (the harness's own ``harness.train``, with DrQ-v2's updates recorded as they run)::

    python benchmarks/drqv2_vs_reference.py ours --seed 1 --frames 8000 --out OUT/ours

The reference (a checkout of facebookresearch/drqv2 at c0c650b with the compatibility lines of
``results/benchmarks/drqv2_loop_vs_reference/reference_compat.diff``, its extra packages in
DEPS, see ``results/benchmarks/drqv2_vs_reference.md``)::

    python benchmarks/drqv2_vs_reference.py reference --reference-dir REF --deps REF/DEPS \
        --seed 1 --frames 8000 --out OUT/reference
    python benchmarks/drqv2_vs_reference.py check-env --reference-dir REF --deps REF/DEPS --seed 1
    python benchmarks/drqv2_vs_reference.py compare OUT/ours OUT/reference
"""

from __future__ import annotations

import argparse
import csv
import functools
import importlib.util
import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

#: The reference logger's per-episode columns this script compares, in print order.
COLUMNS = ("episode_reward", "batch_reward", "critic_target_q", "critic_q1", "critic_loss", "actor_loss", "stddev")
#: Frames per agent step (the reference's and the default protocol's action repeat).
ACTION_REPEAT = 2
#: Agent steps per reach_duplo episode (250 control steps at action repeat 2).
EPISODE_STEPS = 125
#: The reference's seed phase: 4000 frames.
SEED_FRAMES = 4000
#: The exploration std schedule of the reference's reach_duplo config and the default protocol.
STDDEV_SCHEDULE = "linear(1.0,0.1,500000)"
#: ``check-update``: the largest relative difference of a logged metric (losses, Q, target).
METRIC_TOLERANCE = 1e-4
#: ``check-update``: the largest ``|ours - theirs| / |theirs|`` (L2, over a module's parameters).
PARAMETER_TOLERANCE = 1e-3


def _record_updates(done: Callable[[dict[str, float]], None]) -> None:
    """Hand every DrQ-v2 update's metrics (and its batch's mean reward) to ``done``, as it runs.

    The row is handed on once the actor's metrics are in it, so a caller can write the rows as
    they come (a stopped run keeps what it recorded).
    """
    from drqv2.drqv2 import DrQV2

    critic_step = DrQV2._critic_step
    actor_step = DrQV2._actor_step
    row: dict[str, float] = {}  # the update in progress: its critic's half, then its actor's

    @functools.wraps(critic_step)
    def recording_critic_step(self: DrQV2, obs: Any, replay_data: Any, next_obs: Any, std: float) -> Any:
        features, metrics = critic_step(self, obs, replay_data, next_obs, std)
        row.clear()
        row.update(step=float(self.num_timesteps), batch_reward=replay_data.rewards.mean().item(), stddev=std)
        row.update(metrics)
        return features, metrics

    @functools.wraps(actor_step)
    def recording_actor_step(self: DrQV2, features: Any, std: float) -> dict[str, float]:
        metrics = actor_step(self, features, std)
        row.update(metrics)
        done(row)
        return metrics

    DrQV2._critic_step = recording_critic_step  # type: ignore[method-assign]
    DrQV2._actor_step = recording_actor_step  # type: ignore[method-assign]


def run_ours(seed: int, frames: int, out: Path, threads: int) -> None:
    """Train with ``harness.train`` (default protocol, float32) and write ``updates.csv``."""
    from harness import train

    out.mkdir(parents=True, exist_ok=True)
    sink = (out / "updates.csv").open("w", newline="")
    writer: csv.DictWriter[str] | None = None
    recorded = 0

    def write(row: dict[str, float]) -> None:
        nonlocal writer, recorded
        if writer is None:  # the columns are known once the first update has run
            writer = csv.DictWriter(sink, fieldnames=sorted(row))
            writer.writeheader()
        writer.writerow(row)
        sink.flush()
        recorded += 1

    _record_updates(write)
    steps = frames // ACTION_REPEAT
    argv = [
        "--algo", "drqv2", "--env", "reach_duplo", "-n", str(steps), "--seed", str(seed),
        "--num-threads", str(threads), "--eval-freq", "0", "-f", str(out),
        "-params", "compute_dtype:float32",
    ]  # fmt: skip
    try:
        code = train.main(argv)
    finally:
        sink.close()
    if code:
        raise SystemExit(code)
    print(f"ours: {recorded} updates recorded in {out / 'updates.csv'}")


def run_reference(reference_dir: Path, deps: Path, seed: int, frames: int, out: Path, threads: int) -> None:
    """Run the reference's ``train.py`` for ``frames`` frames; its ``train.csv`` lands in ``out``."""
    env = dict(os.environ, MUJOCO_GL="egl", PYTHONPATH=str(deps.resolve()))
    env.update(OMP_NUM_THREADS=str(threads), MKL_NUM_THREADS=str(threads), LP_NUM_THREADS=str(threads))
    command = [
        sys.executable, "train.py", "task@_global_=reach_duplo", "device=cpu", "use_tb=true",
        "save_video=false", f"num_train_frames={frames + ACTION_REPEAT}", "replay_buffer_num_workers=1",
        f"seed={seed}", f"hydra.run.dir={out.resolve()}",
    ]  # fmt: skip
    print("reference:", " ".join(command[1:]))
    subprocess.run(command, cwd=reference_dir, env=env, check=True)


def _ours_episodes(folder: Path) -> list[dict[str, float]]:
    """Per-episode rows of our run, as the reference's logger forms them.

    The reference logs an episode once its first update has run, with the means of the updates
    made during it; an update made at agent step ``t`` belongs to the episode that step is in.
    """
    (updates_csv,) = folder.glob("**/updates.csv")
    updates = list(csv.DictReader(updates_csv.open()))
    (monitor_csv,) = folder.glob("**/*monitor.csv")
    lines = monitor_csv.read_text().splitlines()[1:]  # the first line is Monitor's JSON header
    returns = [float(r["r"]) for r in csv.DictReader(lines)]
    rows = []
    for episode, episode_return in enumerate(returns):
        first, last = episode * EPISODE_STEPS, (episode + 1) * EPISODE_STEPS
        # Our first update is at num_timesteps 2002 (after the step), the reference's at step
        # 2000 (before it): both the first update cycle after the seed phase.
        mine = [u for u in updates if first < float(u["step"]) <= last]
        if not mine:
            continue
        row = {"frame": float(last * ACTION_REPEAT), "episode_reward": episode_return}
        for key in COLUMNS[1:]:
            row[key] = float(np.mean([float(u[key]) for u in mine]))
        rows.append(row)
    return rows


def _reference_episodes(folder: Path) -> list[dict[str, float]]:
    """The reference's ``train.csv`` rows (its exploration std from its schedule, not logged)."""
    rows = []
    for row in csv.DictReader((folder / "train.csv").open()):
        step = float(row["frame"]) / ACTION_REPEAT
        values = {key: float(row[key]) for key in COLUMNS[:-1]}
        # STDDEV_SCHEDULE at the episode's middle agent step (a half step: parse_schedule takes ints)
        values["stddev"] = 1.0 - 0.9 * min((step - EPISODE_STEPS / 2) / 500_000, 1.0)
        rows.append({"frame": float(row["frame"]), **values})
    return rows


def compare(ours: Path, reference: Path) -> None:
    """Print both runs' per-episode rows side by side, then each column's mean over the episodes."""
    mine, theirs = _ours_episodes(ours), _reference_episodes(reference)
    header = " | ".join(f"{c} (ours / ref)" for c in COLUMNS)
    print(f"| frame | {header} |")
    print("|---" * (len(COLUMNS) + 1) + "|")
    for a, b in zip(mine, theirs, strict=False):
        cells = " | ".join(f"{a[c]:.3g} / {b[c]:.3g}" for c in COLUMNS)
        print(f"| {int(a['frame'])} / {int(b['frame'])} | {cells} |")
    n = min(len(mine), len(theirs))
    print(f"\nmeans over the {n} training episodes both have:")
    for c in COLUMNS:
        ours_mean, reference_mean = np.mean([r[c] for r in mine[:n]]), np.mean([r[c] for r in theirs[:n]])
        print(f"  {c}: ours {ours_mean:.4g}, reference {reference_mean:.4g}")


def check_env(reference_dir: Path, deps: Path, seed: int, episodes: int) -> int:
    """Same seed, same uniform actions: the reference's ``dmc.make`` against our ``make_env``.

    Prints per episode the agent steps, both returns, the largest gap between a step's two
    rewards, and how many of the newest frames differ and by how much; returns 1 when a reward
    differs by more than 1e-6 or a discount or an episode end differs.
    """
    sys.path[:0] = [str(reference_dir.resolve()), str(deps.resolve())]
    os.environ.setdefault("MUJOCO_GL", "egl")
    import dmc  # the reference's env module

    from wrappers.factory import make_env

    ref = dmc.make("reach_duplo", 3, ACTION_REPEAT, seed)
    ours = make_env("reach_duplo", observation="pixels", frame_stack=3, action_repeat=ACTION_REPEAT)
    rng = np.random.default_rng(0)
    mismatch = 0
    for episode in range(episodes):
        time_step = ref.reset()
        obs, _ = ours.reset(seed=seed) if episode == 0 else ours.reset()
        differing, worst, steps, rewarded = 0, 0, 0, 0
        returns, reward_gap = [0.0, 0.0], 0.0
        while True:
            action = rng.uniform(-1, 1, size=ref.action_spec().shape).astype(np.float32)
            time_step = ref.step(action)
            obs, reward, terminated, truncated, _ = ours.step(action)
            steps += 1
            newest_ref = time_step.observation[-3:].astype(int)
            newest_ours = np.moveaxis(np.asarray(obs), -1, 0)[-3:].astype(int)
            diff = np.abs(newest_ref - newest_ours)
            differing += int(diff.max() > 0)
            worst = max(worst, int(diff.max()))
            returns[0] += float(time_step.reward)
            returns[1] += float(reward)
            rewarded += int(time_step.reward > 0)
            reward_gap = max(reward_gap, abs(float(time_step.reward) - float(reward)))
            if time_step.discount != 1.0 - float(terminated):
                mismatch = 1
            if time_step.last() or terminated or truncated:
                break
        if not (time_step.last() and truncated and not terminated) or reward_gap > 1e-6:
            mismatch = 1
        print(
            f"episode {episode}: {steps} agent steps, {rewarded} rewarded; return reference {returns[0]:.6f}, "
            f"ours {returns[1]:.6f} (largest gap of a step's reward {reward_gap:.2g}); "
            f"newest frame differs at {differing} of {steps} steps, by at most {worst}/255"
        )
    print("rewards, discounts and episode ends: " + ("DIFFER" if mismatch else "identical"))
    return mismatch


def _copy_into(source: Any, target: Any, what: str) -> None:
    """Copy ``source``'s parameters into ``target`` in order (the two name them differently)."""
    theirs, mine = list(source.state_dict().values()), target.state_dict()
    if [tuple(t.shape) for t in theirs] != [tuple(t.shape) for t in mine.values()]:
        raise SystemExit(f"{what}: the reference's parameters do not line up with ours")
    target.load_state_dict(dict(zip(mine, theirs, strict=True)))


def _the_batch(batch: Any, _batch_size: int) -> Any:
    return batch


def check_update(
    reference_dir: Path, updates: int, seed: int, augmentation_mode: str = "grid_sample", channels_last: bool = False
) -> int:
    """The reference's ``DrQV2Agent.update`` and ours from the same weights, batches and random numbers.

    Our model is built with the default protocol's DrQ-v2 settings (float32) and the reference's
    exact path by default (``augmentation_mode: grid_sample``, ``channels_last: false``), or the
    pixel sweep's (``crop``, ``channels_last: true``: the float32 summation order differs); the
    reference's agent with its own config's values. The reference's weights are copied into ours; each
    update gets the same batch (random pixels, actions and n-step rewards) and starts from the
    same torch seed, so both draw the same shifts and noises in the same order. Prints each
    update's metrics on both sides and each module's relative L2 parameter difference after it;
    returns 1 when a metric differs by more than ``METRIC_TOLERANCE`` relative or a module's
    parameters by more than ``PARAMETER_TOLERANCE``.
    """
    import gymnasium as gym
    import torch as th
    from stable_baselines3.common.logger import configure
    from stable_baselines3.common.type_aliases import ReplayBufferSamples

    from drqv2.drqv2 import DrQV2

    # The reference's module is also called drqv2 (ours is the package imported above): load it
    # under another name, with its directory on the path for its ``import utils``.
    sys.path.insert(0, str(reference_dir.resolve()))
    spec = importlib.util.spec_from_file_location("reference_drqv2", reference_dir / "drqv2.py")
    if spec is None or spec.loader is None:
        raise SystemExit(f"--reference-dir {reference_dir}: no drqv2.py there (a facebookresearch/drqv2 checkout)")
    reference = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(reference)

    obs_space = gym.spaces.Box(0, 255, (9, 84, 84), np.uint8)
    act_space = gym.spaces.Box(-1.0, 1.0, (9,), np.float32)

    class Spaces(gym.Env[np.ndarray, np.ndarray]):
        observation_space, action_space = obs_space, act_space

    th.manual_seed(seed)
    agent = reference.DrQV2Agent(
        obs_shape=(9, 84, 84), action_shape=(9,), device="cpu", lr=1e-4, feature_dim=50, hidden_dim=1024,
        critic_target_tau=0.01, num_expl_steps=2000, update_every_steps=2,
        stddev_schedule=STDDEV_SCHEDULE, stddev_clip=0.3, use_tb=True,
    )  # fmt: skip
    model = DrQV2(
        "CnnPolicy", Spaces(), buffer_size=10, learning_starts=0, batch_size=256, learning_rate=1e-4,
        tau=0.01, gamma=0.99, n_steps=3, replay_buffer_kwargs={"frame_stack": 3},
        stddev_schedule=STDDEV_SCHEDULE, stddev_clip=0.3, augmentation_pad=4,
        augmentation_mode=augmentation_mode,
        compute_dtype="float32", channels_last=channels_last,
        policy_kwargs={"feature_dim": 50, "net_arch": [1024, 1024]}, seed=seed, device="cpu",
    )  # fmt: skip
    model.set_logger(configure(None, []))
    _copy_into(agent.encoder, model.encoder, "encoder")
    _copy_into(agent.actor, model.actor, "actor")
    _copy_into(agent.critic, model.critic, "critic")
    _copy_into(agent.critic_target, model.critic_target, "target critic")

    rng = np.random.default_rng(seed)
    worst_metric = worst_params = 0.0
    step = 20_000  # an agent step after the seed phase: std 0.964
    for update in range(updates):
        obs, next_obs = (rng.integers(0, 256, (256, 9, 84, 84), dtype=np.uint8) for _ in range(2))
        action = rng.uniform(-1, 1, (256, 9)).astype(np.float32)
        reward = rng.uniform(0, 6, (256, 1)).astype(np.float32)
        discount = np.full((256, 1), 0.99**3, dtype=np.float32)
        batch = ReplayBufferSamples(
            observations=th.as_tensor(obs), actions=th.as_tensor(action), next_observations=th.as_tensor(next_obs),
            dones=th.zeros(256, 1), rewards=th.as_tensor(reward), discounts=th.as_tensor(discount),
        )  # fmt: skip
        th.manual_seed(seed + update)
        theirs = agent.update(iter([(obs, action, reward, discount, next_obs)]), step)
        model._next_batch = functools.partial(_the_batch, batch)  # type: ignore[method-assign]
        model.num_timesteps = step
        th.manual_seed(seed + update)
        model.train(gradient_steps=1, batch_size=256)
        mine = {k.split("/")[1]: float(v) for k, v in model.logger.name_to_value.items() if k.startswith("train/")}
        for key in ("critic_loss", "critic_q1", "critic_target_q", "actor_loss"):
            ref_value = float(theirs[key])
            worst_metric = max(worst_metric, abs(mine[key] - ref_value) / max(abs(ref_value), 1e-8))
            print(f"update {update}: {key} ours {mine[key]:.9g} reference {ref_value:.9g}")
        for name, a, b in (
            ("encoder", agent.encoder, model.encoder),
            ("actor", agent.actor, model.actor),
            ("critic", agent.critic, model.critic),
            ("target critic", agent.critic_target, model.critic_target),
        ):
            pairs = list(zip(b.state_dict().values(), a.state_dict().values(), strict=True))
            gap = float(
                th.sqrt(sum(((x - y) ** 2).sum() for x, y in pairs)) / th.sqrt(sum((y**2).sum() for _, y in pairs))
            )
            worst_params = max(worst_params, gap)
            print(f"update {update}: {name} parameters, relative L2 difference {gap:.3g}")
        step += 2
    same = worst_metric <= METRIC_TOLERANCE and worst_params <= PARAMETER_TOLERANCE
    print(
        f"over {updates} updates: metrics within {worst_metric:.3g} relative (tolerance {METRIC_TOLERANCE:g}), "
        f"parameters within {worst_params:.3g} relative L2 (tolerance {PARAMETER_TOLERANCE:g}): "
        + ("the same update" if same else "DIFFERENT")
    )
    return int(not same)


def main(argv: list[str] | None = None) -> int:
    """Run one side, check the env, or compare two finished runs."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    ours = sub.add_parser("ours", help="our short run")
    reference = sub.add_parser("reference", help="the reference's train.py")
    env = sub.add_parser("check-env", help="the two env pipelines on the same seed and actions")
    for p in (ours, reference, env):
        p.add_argument("--seed", type=int, default=1)
    for p in (ours, reference):
        p.add_argument("--frames", type=int, default=8000, help="training budget in frames (4000 are seed phase)")
        p.add_argument("--out", type=Path, required=True)
        p.add_argument("--threads", type=int, default=1)
    for p in (reference, env):
        p.add_argument("--reference-dir", type=Path, required=True, help="facebookresearch/drqv2 at c0c650b")
        p.add_argument("--deps", type=Path, required=True, help="its extra packages (pip --target)")
    env.add_argument("--episodes", type=int, default=2)
    update = sub.add_parser("check-update", help="one update of each from the same weights and batch")
    update.add_argument("--reference-dir", type=Path, required=True, help="facebookresearch/drqv2 at c0c650b")
    update.add_argument("--updates", type=int, default=3)
    update.add_argument("--seed", type=int, default=1)
    update.add_argument("--augmentation-mode", choices=("grid_sample", "crop"), default="grid_sample")
    update.add_argument("--channels-last", action="store_true", help="as the pixel sweep runs (with crop)")
    both = sub.add_parser("compare", help="print two finished runs side by side")
    both.add_argument("ours", type=Path)
    both.add_argument("reference", type=Path)
    args = parser.parse_args(argv)
    if args.command in ("ours", "reference") and args.frames <= SEED_FRAMES:
        parser.error(f"--frames {args.frames} ends inside the {SEED_FRAMES}-frame seed phase: no update would run")
    if args.command == "ours":
        run_ours(args.seed, args.frames, args.out, args.threads)
    elif args.command == "reference":
        run_reference(args.reference_dir, args.deps, args.seed, args.frames, args.out, args.threads)
    elif args.command == "check-update":
        return check_update(args.reference_dir, args.updates, args.seed, args.augmentation_mode, args.channels_last)
    elif args.command == "check-env":
        return check_env(args.reference_dir, args.deps, args.seed, args.episodes)
    else:
        compare(args.ours, args.reference)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
