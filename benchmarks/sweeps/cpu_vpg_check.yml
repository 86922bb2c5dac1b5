# Issue 21's fresh-seed check of the VPG tuning study (results/onpolicy_tuning/vpg/): its best
# point, trial 2 (objective 6.40, trial 1's point queued again): observations and rewards
# normalised, 8 envs x 256-step rollouts, 400x300 tanh nets, initial log-std -1.21, policy lr
# 8.0e-5, 40 value steps at 7.0e-4, entropy bonus 1e-3. The rule and the seeds, budget and
# evaluations are those of cpu_onpolicy_check.yml (seeds 100-102, 300k agent steps, 20
# deterministic episodes every 50k); the current default_features entry runs beside it in
# cpu_vpg_check_current.yml. The comparison:
#   python -m harness.sweep run benchmarks/sweeps/cpu_vpg_check.yml -f results/onpolicy_check/runs --workers 1
#   python -m harness.sweep run benchmarks/sweeps/cpu_vpg_check_current.yml -f results/onpolicy_check/runs --workers 1
#   python benchmarks/onpolicy_check.py results/onpolicy_check/runs/cpu_vpg_check \
#       results/onpolicy_check/runs/cpu_vpg_check_current -o results/onpolicy_check/check_vpg.md
name: cpu_vpg_check
description: the VPG tuning study's best point on reach_site_features, seeds 100-102, 300k agent steps
protocol: default
algos: [vpg]
tasks: [reach_site_features]
seeds: [100, 101, 102]
n_timesteps: 300000
eval: {freq: 50000, episodes: 20, n_envs: 1}
checkpoint_freq: 50000
algo_params:
  vpg:  # VPG study, trial 2
    n_envs: 8
    n_steps: 256
    learning_rate: 7.96078e-05
    vf_learning_rate: 6.95424e-04
    n_vf_steps: 40
    gamma: 0.992517
    gae_lambda: 0.975154
    normalize_advantage: true
    ent_coef: 0.001
    normalize: true
    policy_kwargs: {net_arch: {pi: [400, 300], vf: [400, 300]}, log_std_init: -1.21143, activation_fn: Tanh}
