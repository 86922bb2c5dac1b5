# Issue 21's fresh-seed check of the on-policy tuning studies (results/onpolicy_tuning/): the
# point PPO's study ranks first (trial 5, objective 12.4; trial 2's point, queued again), for PPO
# and for TRPO (TRPO's trial 5, the same point, has the best mean of its last three evaluations,
# 7.6, though its final one is 0.8): normalised observations, 4 envs x 2048-step rollouts, 64x64
# tanh nets, initial log-std -1.92. Seeds 100-102 (no trial used them), the studies' 300k agent
# steps, evaluated every 50k with 20 deterministic episodes. The current default_features entries
# run on the same seeds and budget in cpu_onpolicy_check_current.yml; the comparison:
#   python -m harness.sweep run benchmarks/sweeps/cpu_onpolicy_check.yml -f results/onpolicy_check/runs --workers 1
#   python -m harness.sweep run benchmarks/sweeps/cpu_onpolicy_check_current.yml -f results/onpolicy_check/runs --workers 1
#   python benchmarks/onpolicy_check.py results/onpolicy_check/runs/cpu_onpolicy_check \
#       results/onpolicy_check/runs/cpu_onpolicy_check_current -o results/onpolicy_check/check.md
name: cpu_onpolicy_check
description: the tuning studies' best point for PPO and TRPO on reach_site_features, seeds 100-102, 300k agent steps
protocol: default
algos: [ppo, trpo]
tasks: [reach_site_features]
seeds: [100, 101, 102]
n_timesteps: 300000
eval: {freq: 50000, episodes: 20, n_envs: 1}
checkpoint_freq: 50000
algo_params:
  ppo:  # PPO study, trial 5
    n_envs: 4
    n_steps: 2048
    batch_size: 64
    n_epochs: 5
    learning_rate: 2.94445e-05
    clip_range: 0.3
    gamma: 0.979324
    gae_lambda: 0.998105
    ent_coef: 0.000169515
    max_grad_norm: 0.707526
    normalize: {norm_obs: true, norm_reward: false}
    policy_kwargs: {net_arch: {pi: [64, 64], vf: [64, 64]}, log_std_init: -1.91612, activation_fn: Tanh}
  trpo:  # TRPO study, trial 5
    n_envs: 4
    n_steps: 2048
    batch_size: 64
    n_critic_updates: 5
    learning_rate: 2.00019e-04
    target_kl: 0.00255434
    cg_max_steps: 15
    gamma: 0.979324
    gae_lambda: 0.998105
    normalize: {norm_obs: true, norm_reward: false}
    policy_kwargs: {net_arch: {pi: [64, 64], vf: [64, 64]}, log_std_init: -1.91612, activation_fn: Tanh}
