# Diagnostic for issue 11: is PPO's unbounded step why it does not learn reach_site_features?
# At 1M agent steps its KL per update grew from 0.03 to 0.8, the clip fraction to 0.80 and the
# policy's std collapsed from 0.605 to 0.29 (results/cpu_features/onpolicy_long/). The paper's
# PPO stops each update's epochs at KL 0.015 (docs/protocol.md); this is the default_features PPO
# entry with that one change (SB3's target_kl stops the epochs at 1.5 x target_kl), seed 0 and
# budget and evaluations of cpu_onpolicy_long, so the two runs compare step for step.
#   python -m harness.sweep plan benchmarks/sweeps/cpu_ppo_target_kl.yml
#   python -m harness.sweep run benchmarks/sweeps/cpu_ppo_target_kl.yml -f results/cpu_features/runs --workers 1
# The entries these runs used are pinned below (the default_features entries changed on
# 2026-12-22 to the tuned ones), so this file still trains, and matches, the same runs.
name: cpu_ppo_target_kl
description: PPO with target_kl 0.015 (the paper's KL early stop) on reach_site_features at 1M agent steps, seed 0
protocol: default
algos: [ppo]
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
    target_kl: 0.015
