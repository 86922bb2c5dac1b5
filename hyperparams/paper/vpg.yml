# RMBench "paper" protocol, VPG: SB3's A2C configured as vanilla policy gradient.
# Pixels: MLP 512-256-128 (tanh) on the flattened 84x84x3 frame, 1 frame, action repeat 1,
# 400k env steps, one policy step per 2000-step rollout (PROTOCOL.md).
# Fixes of the original code (do not reproduce):
#  - pixels are scaled to [0, 1] (SB3 normalize_images) instead of raw 0..255 into tanh units;
#  - the 250-step time limit is a truncation: SB3 bootstraps through it.
# Not expressible with A2C: the separate value optimiser (80 steps at lr 1e-3 per rollout);
# policy and value share one Adam step at lr 3e-4 with vf_coef 0.5.
default: &pixels
  n_timesteps: 400000
  policy: MlpPolicy
  n_steps: 2000
  learning_rate: 3.0e-4
  gamma: 0.99
  gae_lambda: 0.95
  normalize_advantage: true
  use_rms_prop: false      # Adam, as the original
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 1.0e+10   # the original clips nothing
  policy_kwargs:
    net_arch: {pi: [512, 256, 128], vf: [512, 256, 128]}
    activation_fn: Tanh
    log_std_init: -0.5
    ortho_init: false      # PyTorch default init, as the original
  env_kwargs: {frame_stack: 1, action_repeat: 1}

# The same learner on state vectors.
default_features:
  <<: *pixels
