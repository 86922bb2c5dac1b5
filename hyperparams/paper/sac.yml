# RMBench "paper" protocol, SAC. As ddpg.yml (same fixes), fixed entropy coefficient 0.2,
# stochastic-policy exploration (no action noise). ReLU as the original code (the paper text says tanh).
# Fix: the original's lr was silently 1e-4 on lift_brick, lift_large_box, reach_site and
# reassemble_5_bricks_random_order (leftover DrQ-v2 keys); here it is 1e-3 on every task.
default: &pixels
  n_timesteps: 400000
  policy: MlpPolicy
  buffer_size: 400000
  learning_starts: 10000
  batch_size: 100
  learning_rate: 1.0e-3
  tau: 0.005
  gamma: 0.99
  train_freq: 50
  gradient_steps: 50
  ent_coef: 0.2
  policy_kwargs:
    net_arch: [512, 256, 128]
    activation_fn: ReLU
  env_kwargs: {frame_stack: 1, action_repeat: 1}

default_features:
  <<: *pixels
