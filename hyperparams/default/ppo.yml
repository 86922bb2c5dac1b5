# "default" protocol: pixels scaled to [0, 1], NatureCNN, 3 frames, action repeat 2, time
# limits bootstrapped (SB3 bootstraps truncated rollouts with the value net).
# Two envs: pixel envs gain 1.5x from a second process (SubprocVecEnv, --vec-env subproc).
default:
  n_timesteps: 500000
  policy: CnnPolicy
  n_envs: 2
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: 3.0e-4
  clip_range: 0.2
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  policy_kwargs:
    log_std_init: -0.5
  env_kwargs: {frame_stack: 3, action_repeat: 2}

default_features:
  n_timesteps: 1000000
  policy: MlpPolicy
  n_steps: 2048
  batch_size: 64
  n_epochs: 10
  learning_rate: 3.0e-4
  clip_range: 0.2
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [256, 256], vf: [256, 256]}
    log_std_init: -0.5
  env_kwargs: {action_repeat: 2}
