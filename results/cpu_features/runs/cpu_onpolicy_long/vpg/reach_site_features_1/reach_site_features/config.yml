ent_coef: 0.0
env_kwargs:
  action_repeat: 2
gae_lambda: 0.95
gamma: 0.99
learning_rate: 0.0003
max_grad_norm: 10000000000.0
n_steps: 2000
n_timesteps: 1000000
normalize_advantage: true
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
use_rms_prop: false
vf_coef: 0.5
