# Diagnostic for issue 11: do VPG, TRPO and PPO learn reach_site_features at the budget their
# default_features entries are written for (1M agent steps), where at 100k they stay at the
# random level? One seed each; ~2 h of one core in all (harness/data/speeds.yml).
#   python -m harness.sweep plan benchmarks/sweeps/cpu_onpolicy_long.yml
#   python -m harness.sweep run benchmarks/sweeps/cpu_onpolicy_long.yml -f results/cpu_features/runs --workers 2
name: cpu_onpolicy_long
description: VPG, TRPO, PPO on reach_site_features at 1M agent steps, seed 0 (does the 100k budget explain the random-level returns?)
protocol: default
algos: [vpg, trpo, ppo]
tasks: [reach_site_features]
seeds: [0]
n_timesteps: 1000000
eval: {freq: 50000, episodes: 10, n_envs: 1}
checkpoint_freq: 50000
