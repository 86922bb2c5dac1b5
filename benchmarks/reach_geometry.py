"""Where the reward is on the two reach tasks, for the policies that know nothing (prints figures).

    python benchmarks/reach_geometry.py [--episodes 50] [--action-repeat 2]

For reach_site_features and reach_duplo_features it plays ``--episodes`` episodes of the
project's random and zero-action baselines (``harness.agents.baselines.baseline_policy``, seeded 0;
episode ``i`` from ``reset(seed=3_000_000 + i)``), at the entries' action repeat, and
reads the hand's tool centre point and the target from the physics after every control step.
Per task and policy it prints:

- the hand-to-target distance at the start of an episode (median and 10-90% range) and how much
  of it is vertical: the angle between the hand-to-target direction and straight down (median,
  and the share of episodes within 30 degrees of it);
- the closest the hand comes in an episode (median) and the share of control steps within 10 cm
  (reward at least 0.1: ``rewards.tolerance`` with bounds (0, 5 cm) and a 5 cm Gaussian margin)
  and within 5 cm (reward 1);
- the mean episode return in agent steps (the rewards of repeated steps summed, as training sees it).

dm_control's workspaces decide these (``dm_control/manipulation/reach.py``): reach_duplo puts the
brick on the floor within 10 cm of the centre and the hand 20-40 cm above that square, so the
target lies almost straight below the hand in every episode; reach_site draws the target and the
hand independently in the same 40 x 40 x 38 cm box, so the direction to go is different each
episode and a policy has to read it from the observation.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

import wrappers
from harness.agents.baselines import BASELINES, baseline_policy

TASKS = ("reach_site_features", "reach_duplo_features")
#: Episode seeds apart from the evaluation seeds (2_000_000 + i) and the training seeds.
SEED_BASE = 3_000_000


@dataclass
class Episode:
    """What one episode showed: distances in metres, angle in degrees."""

    start_distance: float
    start_angle_from_down: float
    closest: float
    steps_within_10cm: int
    steps_within_5cm: int
    control_steps: int
    episode_return: float


def _positions(env: gym.Env[Any, Any]) -> tuple[np.ndarray, np.ndarray]:
    # The task's hand and target are private attributes of dm_control's reach task; its reward
    # reads the same two positions (Reach.get_reward).
    inner = env.unwrapped.inner_env  # type: ignore[attr-defined]
    task, physics = inner.task, inner.physics
    hand = np.array(physics.bind(task._hand.tool_center_point).xpos)
    target = np.array(physics.bind(task._target).xpos)
    return hand, target


def play(task: str, policy: str, episodes: int, action_repeat: int) -> list[Episode]:
    """Play ``episodes`` episodes of ``policy`` on ``task`` and measure each one."""
    env = wrappers.make_env(task, action_repeat=1)
    act = baseline_policy(policy, env, seed=0)
    out = []
    for i in range(episodes):
        observation, _ = env.reset(seed=SEED_BASE + i)
        hand, target = _positions(env)
        offset = target - hand
        distance = float(np.linalg.norm(offset))
        angle = float(np.degrees(np.arccos(np.clip(-offset[2] / max(distance, 1e-9), -1.0, 1.0))))
        closest, within_10, within_5, steps, total = distance, 0, 0, 0, 0.0
        done = False
        while not done:
            action = act(observation)
            for _ in range(action_repeat):  # what ActionRepeat does, with the positions read in between
                observation, reward, terminated, truncated, _ = env.step(action)
                hand, target = _positions(env)
                d = float(np.linalg.norm(target - hand))
                closest = min(closest, d)
                within_10 += d <= 0.10
                within_5 += d <= 0.05
                steps += 1
                total += float(reward)
                done = terminated or truncated
                if done:
                    break
        out.append(Episode(distance, angle, closest, within_10, within_5, steps, total))
    env.close()
    return out


def main() -> None:
    """Print the machine header and one line per task and policy."""
    parser = argparse.ArgumentParser(description="where the reward is on the two reach tasks")
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--action-repeat", type=int, default=2)
    args = parser.parse_args()
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    print(f"# commit {commit or 'unknown'}, {platform.node()}, {os.cpu_count()} CPUs")
    print(f"# {args.episodes} episodes per task and policy, action repeat {args.action_repeat}")
    header = (
        f"{'task':22s} {'policy':7s} {'start dist m':>22s} {'angle from down':>16s} {'within 30deg':>12s} "
        f"{'closest m':>9s} {'steps <=10cm':>12s} {'steps <=5cm':>11s} {'return':>7s}"
    )
    print(header)
    for task in TASKS:
        for policy in BASELINES:
            eps = play(task, policy, args.episodes, args.action_repeat)
            start = np.array([e.start_distance for e in eps])
            angle = np.array([e.start_angle_from_down for e in eps])
            steps = sum(e.control_steps for e in eps)
            p10, p50, p90 = np.percentile(start, [10, 50, 90])
            print(
                f"{task:22s} {policy:7s} {p50:8.3f} [{p10:.3f}, {p90:.3f}] {np.median(angle):16.1f} "
                f"{np.mean(angle <= 30):12.0%} {np.median([e.closest for e in eps]):9.3f} "
                f"{sum(e.steps_within_10cm for e in eps) / steps:12.2%} "
                f"{sum(e.steps_within_5cm for e in eps) / steps:11.2%} "
                f"{np.mean([e.episode_return for e in eps]):7.1f}",
                flush=True,
            )


if __name__ == "__main__":
    main()
