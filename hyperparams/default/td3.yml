# "default" protocol (see sac.yml for the pixel settings): TD3 with Gaussian exploration 0.2.
default:
  n_timesteps: 500000
  policy: CnnPolicy
  buffer_size: 800000  # frames stored once (see sac.yml)
  replay_buffer_class: FrameStackReplayBuffer
  replay_buffer_kwargs: {frame_stack: 3}
  learning_starts: 2000
  batch_size: 256
  learning_rate: 1.0e-4
  tau: 0.01
  gamma: 0.99
  train_freq: 2
  gradient_steps: 1
  policy_delay: 2
  target_policy_noise: 0.2
  target_noise_clip: 0.5
  noise_type: normal
  noise_std: 0.2
  policy_kwargs:
    net_arch: [256, 256]
  env_kwargs: {frame_stack: 3, action_repeat: 2}

default_features:
  n_timesteps: 300000
  policy: MlpPolicy
  buffer_size: 1000000
  learning_starts: 5000
  batch_size: 256
  learning_rate: 1.0e-3
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  policy_delay: 2
  target_policy_noise: 0.2
  target_noise_clip: 0.5
  noise_type: normal
  noise_std: 0.2
  policy_kwargs:
    net_arch: [256, 256]
  env_kwargs: {action_repeat: 2}
