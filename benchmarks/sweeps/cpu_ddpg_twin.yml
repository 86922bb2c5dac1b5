# Diagnostic for issue 11: is critic overestimation why DDPG does not learn reach_site_features
# at 100k agent steps (its critic overestimates its own returns by 85%, TD3's by 18%:
# results/cpu_features/critic_bias_reach_site.txt)? The table's DDPG entry with one change, a
# second critic (SB3 then takes the minimum of the two target Q values, TD3's clipped double
# Q-learning), on the table's seeds 0 and 1, same budget and evaluations as the table.
#   python -m harness.sweep plan benchmarks/sweeps/cpu_ddpg_twin.yml
#   python -m harness.sweep run benchmarks/sweeps/cpu_ddpg_twin.yml -f results/cpu_features/runs --workers 1
name: cpu_ddpg_twin
description: DDPG with twin critics (n_critics 2) on reach_site_features, 100k agent steps, seeds 0-1 (does clipped double Q fix it?)
protocol: default
algos: [ddpg]
tasks: [reach_site_features]
seeds: [0, 1]
n_timesteps: 100000
eval: {freq: 10000, episodes: 10, n_envs: 1}
checkpoint_freq: 25000
algo_params:
  ddpg:
    policy_kwargs: {net_arch: [256, 256], n_critics: 2}
