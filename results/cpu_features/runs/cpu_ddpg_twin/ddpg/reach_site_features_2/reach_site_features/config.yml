batch_size: 256
buffer_size: 1000000
env_kwargs:
  action_repeat: 2
gamma: 0.99
gradient_steps: 1
learning_rate: 0.001
learning_starts: 5000
n_timesteps: 100000
noise_std: 0.2
noise_type: normal
policy: MlpPolicy
policy_kwargs:
  net_arch:
  - 256
  - 256
  n_critics: 2
tau: 0.005
train_freq: 1
