# "default" protocol: what we recommend. Pixels: images scaled to [0, 1] by SB3, NatureCNN
# encoder, 3 stacked frames, action repeat 2; time limits bootstrapped (SB3's replay default).
# n_timesteps counts agent steps (500k agent steps = 1M control steps at action repeat 2).
# Replay: FrameStackReplayBuffer stores each 3x84x84 frame once (about 21.9 KB per transition;
# SB3's buffer stores obs and next_obs, 127 KB), so SAC, TD3 and DDPG keep 800k transitions in
# about 17.5 GB, as DrQ-v2 does (drqv2.yml), instead of the 50k (6.4 GB) SB3's buffer allowed.
# Same samples as SB3's buffer (tests/drqv2/test_frame_buffer.py), one-step returns.
default:
  n_timesteps: 500000
  policy: CnnPolicy
  buffer_size: 800000
  replay_buffer_class: FrameStackReplayBuffer
  replay_buffer_kwargs: {frame_stack: 3}  # must equal env_kwargs frame_stack (checked on every add)
  learning_starts: 2000
  batch_size: 256
  learning_rate: 1.0e-4
  tau: 0.01
  gamma: 0.99
  train_freq: 2
  gradient_steps: 1
  ent_coef: auto
  policy_kwargs:
    net_arch: [256, 256]
  env_kwargs: {frame_stack: 3, action_repeat: 2}

# State vectors (the _features tasks): MLP policies.
default_features: &features
  n_timesteps: 300000
  policy: MlpPolicy
  buffer_size: 1000000
  learning_starts: 5000
  batch_size: 256
  learning_rate: 3.0e-4
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  policy_kwargs:
    net_arch: [256, 256]
  env_kwargs: {action_repeat: 2}
