batch_size: 64
clip_range: 0.3
ent_coef: 0.000169515
env_kwargs:
  action_repeat: 2
gae_lambda: 0.998105
gamma: 0.979324
learning_rate: 2.94445e-05
max_grad_norm: 0.707526
n_envs: 4
n_epochs: 5
n_steps: 2048
n_timesteps: 1000000
normalize:
  norm_obs: true
  norm_reward: false
policy: MlpPolicy
policy_kwargs:
  net_arch:
    pi:
    - 64
    - 64
    vf:
    - 64
    - 64
  log_std_init: -1.91612
  activation_fn: Tanh
