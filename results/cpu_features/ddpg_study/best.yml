# Best trial (4) of Optuna study 'ddpg-reach_site_features', exported by harness.tuning.
# Objective: mean over seeds [4] of the final evaluation return (10 deterministic episodes each): 8.323, std over seeds 0.000.
# Tuned at n_timesteps 60000 agent steps per seed (kept below; override with -n).
# Train: python -m harness.train --algo ddpg --env reach_site_features -conf results/cpu_features/ddpg_study/best.yml
reach_site_features:
  n_timesteps: 60000
  policy: MlpPolicy
  buffer_size: 1000000
  learning_starts: 5000
  batch_size: 64
  learning_rate: 0.0003396442676744608
  tau: 0.01
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  noise_type: ornstein-uhlenbeck
  noise_std: 0.19451293928019425
  policy_kwargs:
    net_arch: [256, 256]
  env_kwargs: {action_repeat: 2}
