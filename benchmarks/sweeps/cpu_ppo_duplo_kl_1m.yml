# Issue 21: does the paper's KL stop make PPO reliable on reach_duplo_features? In the 1M table
# (cpu_onpolicy_1m.yml) PPO learned on every seed but seed 2's returns fell over its last 300k
# steps (training return per 100k 55-58 at 300k-500k, 31-37 at 700k-1M), leaving the 3-seed
# interval wide open (61.5 [-52.5, 175.4]). Its updates overshoot PPO's trust region more and
# more there, as on reach_site (approximate KL per update 0.03 at the start, 0.10-0.19 from 300k
# on, clip fraction 0.5-0.6: the runs' console logs). The paper's PPO stops each update's epochs
# at KL 0.015 (SB3's target_kl stops them at 1.5 x target_kl). This is the table's PPO row with
# that one change: the default_features entry pinned below plus target_kl 0.015, the same seeds
# (0-2), budget and evaluations, so each run compares step for step with its table twin, and the
# table's rule, declared before training (final return: mean of the last 3 evaluations).
#   python -m harness.sweep run benchmarks/sweeps/cpu_ppo_duplo_kl_1m.yml -f results/ppo_duplo_kl_1m/runs --workers 2
#   python -m harness.report -f results/ppo_duplo_kl_1m/runs/cpu_ppo_duplo_kl_1m -o results/ppo_duplo_kl_1m --final-window 3
name: cpu_ppo_duplo_kl_1m
description: PPO with target_kl 0.015 (the paper's KL stop) x reach_duplo_features x seeds 0-2, 1M agent steps, default protocol
protocol: default
algos: [ppo]
tasks: [reach_duplo_features]
seeds: [0, 1, 2]
n_timesteps: 1000000
eval: {freq: 50000, episodes: 10, n_envs: 1}
checkpoint_freq: 50000
algo_params:
  ppo:  # hyperparams/default/ppo.yml's default_features entry (2026-12-24) plus target_kl
    n_steps: 2048
    batch_size: 64
    n_epochs: 10
    learning_rate: 3.0e-4
    clip_range: 0.2
    gamma: 0.99
    gae_lambda: 0.95
    ent_coef: 0.0
    policy_kwargs: {net_arch: {pi: [256, 256], vf: [256, 256]}, log_std_init: -0.5}
    target_kl: 0.015
