# Best trial (2) of Optuna study 'vpg-reach_site_features', exported by harness.tuning.
# Objective: mean over seeds [4, 5] of the final evaluation return (10 deterministic episodes each): 6.401, std over seeds 6.295.
# Tuned at n_timesteps 300000 agent steps per seed (kept below; override with -n).
# Train: python -m harness.train --algo vpg --env reach_site_features -conf studylogs/vpg/best.yml
reach_site_features:
  n_timesteps: 300000
  policy: MlpPolicy
  n_steps: 256
  learning_rate: 7.960781083787732e-05
  vf_learning_rate: 0.0006954241509602925
  n_vf_steps: 40
  gamma: 0.992517204
  gae_lambda: 0.9751536618
  normalize_advantage: true
  ent_coef: 0.001
  policy_kwargs:
    net_arch:
      pi: [400, 300]
      vf: [400, 300]
    log_std_init: -1.2114291226895404
    activation_fn: Tanh
  env_kwargs: {action_repeat: 2}
  normalize: true
  n_envs: 8
