# RMBench "paper" protocol, PPO. See vpg.yml for the shared settings and fixes.
# Clip 0.2, up to 80 full-batch epochs per 2000-step rollout with early stop at KL 0.015
# (SB3 stops at 1.5 * target_kl, as the original), GAE lambda 0.97 (the original code's value).
# Paper text vs code: the paper says lambda 0.95 for VPG, TRPO and PPO; PPO's code uses 0.97 and we
# follow the code.
# SB3 shares one optimiser: lr 3e-4 for policy and value (the original: 3e-4 / 1e-3).
default: &pixels
  n_timesteps: 400000
  policy: MlpPolicy
  n_steps: 2000
  batch_size: 2000
  n_epochs: 80
  learning_rate: 3.0e-4
  clip_range: 0.2
  target_kl: 0.01
  gamma: 0.99
  gae_lambda: 0.97
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 1.0e+10
  policy_kwargs:
    net_arch: {pi: [512, 256, 128], vf: [512, 256, 128]}
    activation_fn: Tanh
    log_std_init: -0.5
    ortho_init: false
  env_kwargs: {frame_stack: 1, action_repeat: 1}

default_features:
  <<: *pixels
