# "default" protocol for TQC (sb3-contrib; Kuznetsov et al. 2020, "Controlling Overestimation Bias
# with Truncated Mixture of Continuous Distributional Quantile Critics"). Not one of the paper's
# seven: a registered baseline beyond the paper. Its entries are SAC's (sac.yml) with TQC's own
# defaults: 2 critics of 25 quantiles each, the top 2 quantiles of each dropped from the target.
# n_timesteps counts agent steps.
default:
  n_timesteps: 500000
  policy: CnnPolicy
  buffer_size: 800000
  replay_buffer_class: FrameStackReplayBuffer
  replay_buffer_kwargs: {frame_stack: 3}  # must equal env_kwargs frame_stack (checked on every add)
  learning_starts: 2000
  batch_size: 256
  learning_rate: 1.0e-4
  tau: 0.01
  gamma: 0.99
  train_freq: 2
  gradient_steps: 1
  ent_coef: auto
  top_quantiles_to_drop_per_net: 2
  policy_kwargs:
    net_arch: [256, 256]
    n_critics: 2
    n_quantiles: 25
  env_kwargs: {frame_stack: 3, action_repeat: 2}

# State vectors (the _features tasks): MLP policies, SAC's features entry.
default_features:
  n_timesteps: 300000
  policy: MlpPolicy
  buffer_size: 1000000
  learning_starts: 5000
  batch_size: 256
  learning_rate: 3.0e-4
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  top_quantiles_to_drop_per_net: 2
  policy_kwargs:
    net_arch: [256, 256]
    n_critics: 2
    n_quantiles: 25
  env_kwargs: {action_repeat: 2}
