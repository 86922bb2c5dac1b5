# RMBench "paper" protocol, TRPO (sb3-contrib). See vpg.yml for the shared settings and fixes.
# KL limit 0.01, damping 0.1, 10 CG iterations, line search 10 x 0.8; the value net gets
# 80 full-batch Adam steps at lr 1e-3 per 2000-step rollout (learning_rate is the critic's).
default: &pixels
  n_timesteps: 400000
  policy: MlpPolicy
  n_steps: 2000
  batch_size: 2000
  n_critic_updates: 80
  learning_rate: 1.0e-3
  gamma: 0.99
  gae_lambda: 0.95
  target_kl: 0.01
  cg_damping: 0.1
  cg_max_steps: 10
  line_search_shrinking_factor: 0.8
  line_search_max_iter: 10
  normalize_advantage: true
  policy_kwargs:
    net_arch: {pi: [512, 256, 128], vf: [512, 256, 128]}
    activation_fn: Tanh
    log_std_init: -0.5
    ortho_init: false
  env_kwargs: {frame_stack: 1, action_repeat: 1}

default_features:
  <<: *pixels
