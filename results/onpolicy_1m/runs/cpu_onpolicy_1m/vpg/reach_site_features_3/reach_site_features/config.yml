ent_coef: 0.001
env_kwargs:
  action_repeat: 2
gae_lambda: 0.975154
gamma: 0.992517
learning_rate: 7.96078e-05
n_envs: 8
n_steps: 256
n_timesteps: 1000000
n_vf_steps: 40
normalize: true
normalize_advantage: true
policy: MlpPolicy
policy_kwargs:
  net_arch:
    pi:
    - 400
    - 300
    vf:
    - 400
    - 300
  log_std_init: -1.21143
  activation_fn: Tanh
vf_learning_rate: 0.000695424
