# Issue 21's fresh-seed check, the other half: the current default_features entries of PPO and
# TRPO (hyperparams/default/) on the seeds, budget and evaluations of cpu_onpolicy_check.yml, so
# benchmarks/onpolicy_check.py compares the tuned point with them seed for seed.
#   python -m harness.sweep run benchmarks/sweeps/cpu_onpolicy_check_current.yml -f results/onpolicy_check/runs --workers 1
# The entries these runs used are pinned below (the default_features entries changed on
# 2026-12-22 to the tuned ones), so this file still trains, and matches, the same runs.
name: cpu_onpolicy_check_current
description: the then-current default_features entries of PPO and TRPO on reach_site_features, seeds 100-102, 300k agent steps
protocol: default
algos: [ppo, trpo]
tasks: [reach_site_features]
seeds: [100, 101, 102]
n_timesteps: 300000
eval: {freq: 50000, episodes: 20, n_envs: 1}
checkpoint_freq: 50000
algo_params:
  ppo:  # the default_features entry until 2026-12-22 (hyperparams/default/ppo.yml before issue 21's check)
    n_envs: 1
    n_steps: 2048
    batch_size: 64
    n_epochs: 10
    learning_rate: 3.0e-4
    clip_range: 0.2
    gamma: 0.99
    gae_lambda: 0.95
    ent_coef: 0.0
    max_grad_norm: 0.5
    normalize: false
    policy_kwargs: {net_arch: {pi: [256, 256], vf: [256, 256]}, log_std_init: -0.5}
  trpo:  # the default_features entry until 2026-12-22
    n_envs: 1
    n_steps: 2048
    batch_size: 128
    n_critic_updates: 20
    learning_rate: 1.0e-3
    target_kl: 0.01
    cg_max_steps: 15
    gamma: 0.99
    gae_lambda: 0.95
    normalize: false
    policy_kwargs: {net_arch: {pi: [256, 256], vf: [256, 256]}, log_std_init: -0.5}
