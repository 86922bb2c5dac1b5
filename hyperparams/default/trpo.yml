# "default" protocol (see ppo.yml for the pixel settings): TRPO, KL limit 0.01.
default:
  n_timesteps: 500000
  policy: CnnPolicy
  n_envs: 2
  n_steps: 1024
  batch_size: 256
  n_critic_updates: 10
  learning_rate: 1.0e-3
  target_kl: 0.01
  gamma: 0.99
  gae_lambda: 0.95
  policy_kwargs:
    log_std_init: -0.5
  env_kwargs: {frame_stack: 3, action_repeat: 2}

default_features:
  n_timesteps: 1000000
  policy: MlpPolicy
  n_steps: 2048
  batch_size: 128
  n_critic_updates: 20
  learning_rate: 1.0e-3
  target_kl: 0.01
  gamma: 0.99
  gae_lambda: 0.95
  policy_kwargs:
    net_arch: {pi: [256, 256], vf: [256, 256]}
    log_std_init: -0.5
  env_kwargs: {action_repeat: 2}
