# Best trial (5) of Optuna study 'ppo-reach_site_features', exported by harness.tuning.
# Objective: mean over seeds [10, 11] of the final evaluation return (10 deterministic episodes each): 12.382, std over seeds 9.944.
# Tuned at n_timesteps 300000 agent steps per seed (kept below; override with -n).
# Train: python -m harness.train --algo ppo --env reach_site_features -conf logs/tune_onpolicy/ppo/best.yml
reach_site_features:
  n_timesteps: 300000
  policy: MlpPolicy
  n_steps: 2048
  batch_size: 64
  n_epochs: 5
  learning_rate: 2.9444509434055105e-05
  clip_range: 0.3
  gamma: 0.9793244645
  gae_lambda: 0.9981053734
  ent_coef: 0.00016951534474543122
  policy_kwargs:
    net_arch:
      pi: [64, 64]
      vf: [64, 64]
    log_std_init: -1.9161223848817417
    activation_fn: Tanh
  env_kwargs: {action_repeat: 2}
  normalize: {norm_obs: true, norm_reward: false}
  n_envs: 4
  max_grad_norm: 0.7075256416817268
