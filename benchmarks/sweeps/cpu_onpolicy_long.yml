# Diagnostic for issue 11: do VPG, TRPO and PPO learn reach_site_features at the budget their
# default_features entries are written for (1M agent steps), where at 100k they stay at the
# random level? One seed each; ~2 h of one core in all (harness/data/speeds.yml).
#   python -m harness.sweep plan benchmarks/sweeps/cpu_onpolicy_long.yml
#   python -m harness.sweep run benchmarks/sweeps/cpu_onpolicy_long.yml -f results/cpu_features/runs --workers 2
# The entries these runs used are pinned below (the default_features entries changed on
# 2026-12-22 to the tuned ones), so this file still trains, and matches, the same runs. Its VPG
# run was trained by the earlier A2C-based vpg, which no entry can pin: the sweep refuses that
# folder until it is trained again (remove runs/cpu_onpolicy_long/vpg).
name: cpu_onpolicy_long
description: VPG, TRPO, PPO on reach_site_features at 1M agent steps, seed 0 (does the 100k budget explain the random-level returns?)
protocol: default
algos: [vpg, trpo, ppo]
tasks: [reach_site_features]
seeds: [0]
n_timesteps: 1000000
eval: {freq: 50000, episodes: 10, n_envs: 1}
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
