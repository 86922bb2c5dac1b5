batch_size: 64
clip_range: 0.2
ent_coef: 0.0
env_kwargs:
  action_repeat: 2
gae_lambda: 0.95
gamma: 0.99
learning_rate: 0.0003
n_epochs: 10
n_steps: 2048
n_timesteps: 1000000
policy: MlpPolicy
policy_kwargs:
  net_arch:
    pi:
    - 256
    - 256
    vf:
    - 256
    - 256
  log_std_init: -0.5
target_kl: 0.015
