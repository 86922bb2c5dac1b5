# Best trial (0) of Optuna study 'trpo-reach_site_features', exported by harness.tuning.
# Objective: mean over seeds [0, 1] of the final evaluation return (10 deterministic episodes each): 5.588, std over seeds 0.839.
# Tuned at n_timesteps 300000 agent steps per seed (kept below; override with -n).
# Train: python -m harness.train --algo trpo --env reach_site_features -conf logs/tune_onpolicy/trpo/best.yml
reach_site_features:
  n_timesteps: 300000
  policy: MlpPolicy
  n_steps: 256
  batch_size: 32
  n_critic_updates: 10
  learning_rate: 0.00088153780513692
  target_kl: 0.009241707704121683
  gamma: 0.9863199047
  gae_lambda: 0.9290106374
  policy_kwargs:
    net_arch:
      pi: [256, 256]
      vf: [256, 256]
    log_std_init: 0.17503037061704774
    activation_fn: Tanh
  env_kwargs: {action_repeat: 2}
  normalize: {norm_obs: true, norm_reward: false}
  n_envs: 4
  cg_max_steps: 15
