# Issue 21: do VPG, TRPO and PPO learn the reach tasks within 1M agent steps with their
# entries (PPO, TRPO, VPG: reach_site_features the point tuned there, results/onpolicy_tuning/;
# reach_duplo_features the untuned default_features entry)? 3 seeds,
# both reach tasks, the table's evaluation (10 deterministic episodes) every 50k steps.
#   python -m harness.sweep plan benchmarks/sweeps/cpu_onpolicy_1m.yml
#   python -m harness.sweep run benchmarks/sweeps/cpu_onpolicy_1m.yml -f results/onpolicy_1m/runs --workers 2
#   python -m harness.report -f results/onpolicy_1m/runs/cpu_onpolicy_1m -o results/onpolicy_1m --final-window 3
# (--final-window 3: each seed's mean of its last 3 evaluations, why: results/onpolicy_1m/README.md)
name: cpu_onpolicy_1m
description: VPG, TRPO, PPO x reach_site, reach_duplo (_features) x seeds 0-2, 1M agent steps, default protocol
protocol: default
algos: [vpg, trpo, ppo]
tasks: [reach_site_features, reach_duplo_features]
seeds: [0, 1, 2]
n_timesteps: 1000000
eval: {freq: 50000, episodes: 10, n_envs: 1}
checkpoint_freq: 50000
