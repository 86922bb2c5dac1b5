"""How far an off-policy agent's critic is from the returns its policy gets (prints figures).

    python benchmarks/critic_bias.py -f results/cpu_features/runs/cpu_features --algos ddpg td3 sac \
        --task reach_site_features --seeds 0 1 2 [-n 5]

For each run's final model it plays ``-n`` deterministic episodes (episode ``i`` from
``reset(seed=2_000_000 + i)``, the evaluation seeds) and compares, at every agent step ``t``,
the first critic's ``Q(s_t, a_t)`` with what that action actually led to,

    G_t = sum_{k=t}^{T-1} gamma^(k-t) r_k  +  gamma^(T-t) Q(s_T, pi(s_T)),

the discounted return to the time limit ``T`` plus the critic's own value of the last state
(the episode is cut by a time limit, so the target bootstraps there, as training does). The
report per run: mean ``Q``, mean ``G``, their difference (the critic's bias) and the bias
relative to ``mean |G|``. A critic that overestimates, as a single DDPG critic tends to
(Fujimoto et al. 2018, the motivation of TD3's twin critics), shows a large positive bias.
Only ``t < T - 25`` is averaged, so every target still has 25 real rewards in it. The
bootstrap shares the critic's bias: a uniform bias ``d`` shows as ``d (1 - gamma^(T-t))``, so
the figures understate it (by 0.63-0.72 here at gamma 0.99, T = 125), the same way for every
algorithm. SAC's critic is a soft Q (its targets carry the entropy bonus), so its "bias" also
holds that bonus and is not comparable with DDPG's and TD3's.

Needs the final model zips (``<task>.zip``) in the run folders: run it where the sweep ran.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from harness.agents import loading as agents
from harness.agents.evaluation import DEFAULT_SEED

#: Steps at the end of an episode left out of the averages (their targets are mostly bootstrap).
TAIL = 25


def first_q(model: Any, obs: np.ndarray, action: np.ndarray) -> float:
    """The first critic's value of one (observation, action)."""
    import torch as th

    with th.no_grad():
        obs_t, _ = model.policy.obs_to_tensor(obs)
        act_t = th.as_tensor(model.policy.scale_action(action)[None], device=model.device, dtype=th.float32)
        return float(model.critic(obs_t, act_t)[0].item())


def run_bias(folder: Path, algo: str, task: str, seed: int, episodes: int) -> dict[str, float]:
    """Mean Q, mean target, bias and relative bias of one run's final model."""
    source = agents.from_run_folder(algo, task, folder, seed + 1)
    model = agents.load_model(source, "cpu")
    env = agents.make_env(source, agents.env_settings(source))
    gamma = float(model.gamma)
    qs: list[float] = []
    targets: list[float] = []
    try:
        for i in range(episodes):
            obs, _ = env.reset(seed=DEFAULT_SEED + i)
            q_values, rewards = [], []
            while True:
                action, _ = model.predict(obs, deterministic=True)
                q_values.append(first_q(model, obs, action))
                obs, reward, terminated, truncated, _ = env.step(action)
                rewards.append(float(reward))
                if terminated or truncated:
                    break
            tail = 0.0 if terminated else first_q(model, obs, model.predict(obs, deterministic=True)[0])
            returns = np.empty(len(rewards))
            running = tail
            for t in range(len(rewards) - 1, -1, -1):
                running = rewards[t] + gamma * running
                returns[t] = running
            keep = max(len(rewards) - TAIL, 1)
            qs += q_values[:keep]
            targets += list(returns[:keep])
    finally:
        env.close()
    q, g = float(np.mean(qs)), float(np.mean(targets))
    return {"q": q, "target": g, "bias": q - g, "relative": (q - g) / max(float(np.mean(np.abs(targets))), 1e-8)}


def main() -> None:
    """Print one row per run and the mean relative bias per algorithm."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("-f", "--folder", type=Path, required=True, help="log folder (rl-zoo layout: <algo>/<task>_<N>)")
    p.add_argument("--algos", nargs="+", default=["ddpg", "td3", "sac"])
    p.add_argument("--task", default="reach_site_features")
    p.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2], help="training seeds (run N = seed + 1)")
    p.add_argument("-n", "--episodes", type=int, default=5)
    args = p.parse_args()
    if args.episodes < 1:
        p.error(f"-n must be >= 1, got {args.episodes}")
    import torch as th

    th.set_num_threads(1)
    print(f"# critic bias on {args.task}, {args.episodes} deterministic episodes per run, t < T - {TAIL}")
    print(f"{'algo':6s} {'seed':>4s} {'mean Q':>9s} {'mean G':>9s} {'bias':>9s} {'relative':>9s}")
    for algo in args.algos:
        relative = []
        for seed in args.seeds:
            row = run_bias(args.folder, algo, args.task, seed, args.episodes)
            relative.append(row["relative"])
            print(
                f"{algo:6s} {seed:4d} {row['q']:9.2f} {row['target']:9.2f} {row['bias']:9.2f} {row['relative']:8.1%}",
                flush=True,
            )
        print(f"{algo:6s} mean relative bias {np.mean(relative):.1%}")


if __name__ == "__main__":
    main()
