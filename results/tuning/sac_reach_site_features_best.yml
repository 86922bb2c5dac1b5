# Best trial (19) of Optuna study 'sac-reach_site_features', exported by harness.tuning.
# Objective: mean over seeds [38, 39] of the final evaluation return (10 deterministic episodes each): 5.542, std over seeds 2.861.
# Tuned at n_timesteps 3000 agent steps per seed (kept below; override with -n).
# Train: python -m harness.train --algo sac --env reach_site_features -conf logs/tune_sac/best.yml
reach_site_features:
  n_timesteps: 3000
  policy: MlpPolicy
  buffer_size: 1000000
  learning_starts: 1000
  batch_size: 512
  learning_rate: 0.0006265957318486523
  tau: 0.005
  gamma: 0.9516127752
  train_freq: 8
  gradient_steps: 8
  ent_coef: auto
  policy_kwargs:
    net_arch: [400, 300]
  env_kwargs: {action_repeat: 2}
