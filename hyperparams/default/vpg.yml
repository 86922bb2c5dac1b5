# "default" protocol, VPG: A2C configured as vanilla policy gradient (harness/algos.py): one
# Adam step per 2000-step rollout, GAE 0.95, normalised advantages, no entropy bonus.
default:
  n_timesteps: 500000
  policy: CnnPolicy
  n_envs: 2
  n_steps: 1000
  learning_rate: 3.0e-4
  gamma: 0.99
  gae_lambda: 0.95
  normalize_advantage: true
  use_rms_prop: false
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 1.0e+10
  policy_kwargs:
    log_std_init: -0.5
  env_kwargs: {frame_stack: 3, action_repeat: 2}

default_features:
  n_timesteps: 1000000
  policy: MlpPolicy
  n_steps: 2000
  learning_rate: 3.0e-4
  gamma: 0.99
  gae_lambda: 0.95
  normalize_advantage: true
  use_rms_prop: false
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 1.0e+10
  policy_kwargs:
    net_arch: {pi: [256, 256], vf: [256, 256]}
    log_std_init: -0.5
  env_kwargs: {action_repeat: 2}
