# RMBench "paper" protocol, TD3. As ddpg.yml (same fixes), plus policy delay 2 and target
# smoothing noise N(0, 0.2) clipped at 0.5. ReLU as the original code (the paper text says tanh).
# Fix: the original's target noise was uniform in [0, 0.2) (always positive), not clipped Gaussian.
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
  policy_delay: 2
  target_policy_noise: 0.2
  target_noise_clip: 0.5
  noise_type: normal
  noise_std: 0.1
  policy_kwargs:
    net_arch: [512, 256, 128]
    activation_fn: ReLU
  env_kwargs: {frame_stack: 1, action_repeat: 1}

default_features:
  <<: *pixels
