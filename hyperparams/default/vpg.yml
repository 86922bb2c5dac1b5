# "default" protocol, VPG (vpg/: the paper's vanilla policy gradient): per rollout one policy
# step (Adam) and 80 value steps at lr 1e-3 on the discounted reward-to-go; GAE 0.95
# advantages, normalised; no entropy bonus, no gradient clipping.
default:
  n_timesteps: 500000
  policy: CnnPolicy
  n_envs: 2
  n_steps: 1000
  learning_rate: 3.0e-4
  vf_learning_rate: 1.0e-3
  n_vf_steps: 80
  vf_batch_size: 256       # NatureCNN: 80 full-batch steps of 2000 frames would dominate the update
  gamma: 0.99
  gae_lambda: 0.95
  normalize_advantage: true
  ent_coef: 0.0
  policy_kwargs:
    log_std_init: -0.5
  env_kwargs: {frame_stack: 3, action_repeat: 2}

# Tuned on reach_site_features (issue 21): the VPG study's best point (results/onpolicy_tuning/vpg,
# trial 2), which beat the entry below on 3 fresh seeds at 300k agent steps by the check's rule:
# mean of the last 3 evaluations 4.1 against 2.3 (results/onpolicy_check/check_vpg.md), the
# intervals overlapping and neither above the random or zero-action baseline. Normalised
# observations and rewards, 8 envs x 256-step rollouts, 400x300 tanh nets, a lower initial
# log-std, a smaller policy step and 40 value steps per rollout.
reach_site_features:
  n_timesteps: 1000000
  policy: MlpPolicy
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
  policy_kwargs:
    net_arch: {pi: [400, 300], vf: [400, 300]}
    log_std_init: -1.21143
    activation_fn: Tanh
  env_kwargs: {action_repeat: 2}

# Every other _features task: the paper's VPG at its settings (the reach_site point above is not
# checked on the other tasks).
default_features:
  n_timesteps: 1000000
  policy: MlpPolicy
  n_steps: 2000
  learning_rate: 3.0e-4
  vf_learning_rate: 1.0e-3
  n_vf_steps: 80
  gamma: 0.99
  gae_lambda: 0.95
  normalize_advantage: true
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [256, 256], vf: [256, 256]}
    log_std_init: -0.5
  env_kwargs: {action_repeat: 2}
