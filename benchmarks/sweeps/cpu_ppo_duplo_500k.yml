# Issue 21: a fresh-seed check of PPO on reach_duplo_features at 500k agent steps. In the 1M
# table (cpu_onpolicy_1m.yml, results/onpolicy_1m/) PPO's reach_duplo seeds ended at last-3
# means of 61.1, 107.5 and 15.8 (seed 2's deterministic evaluations fell from 50-70 to 8-24 over
# its last 300k steps), too spread for three seeds to clear the baselines. Over 400k-500k the
# same three seeds read 52.6, 41.3 and 55.2. Choosing 500k from those curves is a choice made
# after seeing them, so it is tested here on seeds 3-5, which no earlier run used: the same
# entry (default_features, untuned 256x256), the table's evaluation (10 deterministic episodes
# every 50k) and the table's rule, declared before training: a seed's final return is the mean of
# its last 3 evaluations (400k, 450k, 500k), 30 baseline episodes.
#   python -m harness.sweep run benchmarks/sweeps/cpu_ppo_duplo_500k.yml -f results/ppo_duplo_500k/runs --workers 2
#   python -m harness.report -f results/ppo_duplo_500k/runs/cpu_ppo_duplo_500k -o results/ppo_duplo_500k --final-window 3
name: cpu_ppo_duplo_500k
description: PPO (default_features entry) x reach_duplo_features x fresh seeds 3-5, 500k agent steps, default protocol
protocol: default
algos: [ppo]
tasks: [reach_duplo_features]
seeds: [3, 4, 5]
n_timesteps: 500000
eval: {freq: 50000, episodes: 10, n_envs: 1}
checkpoint_freq: 50000
