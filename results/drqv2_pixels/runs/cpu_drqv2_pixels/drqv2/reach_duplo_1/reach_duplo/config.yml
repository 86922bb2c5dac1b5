augmentation_mode: crop
augmentation_pad: 4
batch_size: 256
buffer_size: 800000
channels_last: true
compute_dtype: float32
env_kwargs:
  frame_stack: 3
  action_repeat: 2
gamma: 0.99
gradient_steps: 1
learning_rate: 0.0001
learning_starts: 2000
n_steps: 3
n_timesteps: 150000
policy: CnnPolicy
policy_kwargs:
  feature_dim: 50
  net_arch:
  - 1024
  - 1024
prefetch: false
replay_buffer_class: FrameStackReplayBuffer
replay_buffer_kwargs:
  frame_stack: 3
stddev_clip: 0.3
stddev_schedule: linear(1.0,0.1,500000)
tau: 0.01
train_freq: 2
