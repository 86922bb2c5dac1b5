# RMBench "paper" protocol, VPG (vpg/: Spinning Up's vanilla policy gradient, which the paper runs).
# Pixels: MLP 512-256-128 (tanh) on the flattened 84x84x3 frame, 1 frame, action repeat 1,
# 400k env steps; per 2000-step rollout one full-batch policy step (Adam, lr 3e-4) and 80
# full-batch value steps (Adam, lr 1e-3) on the discounted reward-to-go; GAE 0.95 advantages,
# normalised over the batch; separate policy and value networks.
# Fixes of the original code (do not reproduce):
#  - pixels are scaled to [0, 1] (SB3 normalize_images) instead of raw 0..255 into tanh units;
#  - the 250-step time limit is a truncation: SB3 bootstraps through it.
default: &pixels
  n_timesteps: 400000
  policy: MlpPolicy
  n_steps: 2000
  learning_rate: 3.0e-4
  vf_learning_rate: 1.0e-3
  n_vf_steps: 80
  vf_lambda: 1.0           # value targets: discounted reward-to-go, as the original
  gamma: 0.99
  gae_lambda: 0.95
  normalize_advantage: true
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [512, 256, 128], vf: [512, 256, 128]}
    activation_fn: Tanh
    log_std_init: -0.5
    ortho_init: false      # PyTorch default init, as the original
  env_kwargs: {frame_stack: 1, action_repeat: 1}

# The same learner on state vectors.
default_features:
  <<: *pixels
