# Issue 21's fresh-seed check of VPG, the other half: the current default_features entry
# (hyperparams/default/vpg.yml) on the seeds, budget and evaluations of cpu_vpg_check.yml, so
# benchmarks/onpolicy_check.py compares the tuned point with it seed for seed. The entry is
# pinned below, so this file trains the same runs if the default entry changes.
#   python -m harness.sweep run benchmarks/sweeps/cpu_vpg_check_current.yml -f results/onpolicy_check/runs --workers 1
name: cpu_vpg_check_current
description: the current default_features entry of VPG on reach_site_features, seeds 100-102, 300k agent steps
protocol: default
algos: [vpg]
tasks: [reach_site_features]
seeds: [100, 101, 102]
n_timesteps: 300000
eval: {freq: 50000, episodes: 20, n_envs: 1}
checkpoint_freq: 50000
algo_params:
  vpg:  # the default_features entry of 2026-12-22 (hyperparams/default/vpg.yml)
    n_envs: 1
    n_steps: 2000
    learning_rate: 3.0e-4
    vf_learning_rate: 1.0e-3
    n_vf_steps: 80
    gamma: 0.99
    gae_lambda: 0.95
    normalize_advantage: true
    ent_coef: 0.0
    normalize: false
    policy_kwargs: {net_arch: {pi: [256, 256], vf: [256, 256]}, log_std_init: -0.5}
