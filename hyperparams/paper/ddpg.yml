# RMBench "paper" protocol, DDPG. MLP 512-256-128 (ReLU) on the flattened frame, 400k steps,
# 10000 random-action steps first, 50 updates every 50 env steps, Gaussian noise 0.1,
# lr 1e-3, tau 0.005, batch 100, gamma 0.99 (paper text; docs/protocol.md).
# Paper text vs code: the paper says tanh for all six MLP algorithms; the original DDPG/TD3/SAC
# code uses ReLU, and we follow the code. The paper's curves average ten 2000-step blocks
# ("episodes"): `harness.report --curve-style paper`.
# Fixes of the original code (do not reproduce):
#  - the original's optimisers held the *target* networks' parameters, so DDPG never learned;
#    SB3's DDPG optimises the online networks;
#  - replay held 2000 transitions (the config said 1e6): here it holds the whole 400k-step run,
#    which is what 1e6 means for this budget (needs about 17 GB at 84x84x3; a GPU-machine run);
#  - the random warm-up was overridden to 0 steps: here it is 10000 (learning_starts; SB3 also
#    starts updating there, not at step 1000 as the paper text says);
#  - the time limit is a truncation (SB3's replay bootstraps through it), not a terminal;
#  - pixels are scaled to [0, 1].
default: &pixels
  n_timesteps: 400000
  policy: MlpPolicy
  buffer_size: 400000
  learning_starts: 10000
  batch_size: 100
  learning_rate: 1.0e-3
  tau: 0.005
  gamma: 0.99
  train_freq: 50
  gradient_steps: 50
  noise_type: normal
  noise_std: 0.1
  policy_kwargs:
    net_arch: [512, 256, 128]
    activation_fn: ReLU
  env_kwargs: {frame_stack: 1, action_repeat: 1}

default_features:
  <<: *pixels
