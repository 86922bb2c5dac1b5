# Diagnostic for issue 11: is PPO's unbounded step why it does not learn reach_site_features?
# At 1M agent steps its KL per update grew from 0.03 to 0.8, the clip fraction to 0.80 and the
# policy's std collapsed from 0.605 to 0.29 (results/cpu_features/onpolicy_long/). The paper's
# PPO stops each update's epochs at KL 0.015 (docs/protocol.md); this is the default_features PPO
# entry with that one change (SB3's target_kl stops the epochs at 1.5 x target_kl), seed 0 and
# budget and evaluations of cpu_onpolicy_long, so the two runs compare step for step.
#   python -m harness.sweep plan benchmarks/sweeps/cpu_ppo_target_kl.yml
#   python -m harness.sweep run benchmarks/sweeps/cpu_ppo_target_kl.yml -f results/cpu_features/runs --workers 1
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
  ppo:
    target_kl: 0.015
