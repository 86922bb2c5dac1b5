augmentation_mode: crop
augmentation_pad: 4
batch_size: 256
buffer_size: 10000
channels_last: true
compute_dtype: bfloat16
env_kwargs:
  frame_stack: 3
  action_repeat: 2
  render_quality: fast
gamma: 0.99
gradient_steps: 1
learning_rate: 0.0001
learning_starts: 2000
n_steps: 3
n_timesteps: 500000
policy: CnnPolicy
policy_kwargs:
  feature_dim: 16
  net_arch:
  - 64
  - 64
  features_extractor_kwargs:
    n_filters: 4
    n_layers: 4
replay_buffer_class: FrameStackReplayBuffer
replay_buffer_kwargs:
  frame_stack: 3
stddev_clip: 0.3
stddev_schedule: linear(1.0,0.1,500000)
tau: 0.01
train_freq: 2
