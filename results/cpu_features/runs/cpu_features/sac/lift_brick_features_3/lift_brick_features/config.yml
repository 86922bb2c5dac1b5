batch_size: 256
buffer_size: 1000000
ent_coef: auto
env_kwargs:
  action_repeat: 2
gamma: 0.99
gradient_steps: 1
learning_rate: 0.0003
learning_starts: 5000
n_timesteps: 100000
policy: MlpPolicy
policy_kwargs:
  net_arch:
  - 256
  - 256
tau: 0.005
train_freq: 1
