# Issue 21's fresh-seed check, the other half: the current default_features entries of PPO and
# TRPO (hyperparams/default/) on the seeds, budget and evaluations of cpu_onpolicy_check.yml, so
# benchmarks/onpolicy_check.py compares the tuned point with them seed for seed.
#   python -m harness.sweep run benchmarks/sweeps/cpu_onpolicy_check_current.yml -f results/onpolicy_check/runs --workers 1
name: cpu_onpolicy_check_current
description: the current default_features entries of PPO and TRPO on reach_site_features, seeds 100-102, 300k agent steps
protocol: default
algos: [ppo, trpo]
tasks: [reach_site_features]
seeds: [100, 101, 102]
n_timesteps: 300000
eval: {freq: 50000, episodes: 20, n_envs: 1}
checkpoint_freq: 50000
