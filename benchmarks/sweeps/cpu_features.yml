# The CPU benchmark table (issue 11): six SB3 algorithms on three state-vector tasks, default
# protocol, 100k agent steps (200k control steps at action repeat 2), 3 seeds.
#   python -m harness.sweep plan benchmarks/sweeps/cpu_features.yml
#   python -m harness.sweep run benchmarks/sweeps/cpu_features.yml -f results/cpu_features/runs --workers 2
name: cpu_features
description: VPG, TRPO, PPO, DDPG, TD3, SAC x reach_site, reach_duplo, lift_brick (_features) x seeds 0-2, 100k agent steps
protocol: default
algos: [vpg, trpo, ppo, ddpg, td3, sac]
tasks: [reach_site_features, reach_duplo_features, lift_brick_features]
seeds: [0, 1, 2]
n_timesteps: 100000
eval: {freq: 10000, episodes: 10, n_envs: 1}
checkpoint_freq: 10000
