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

# Tuned on reach_site_features (issue 21): the PPO study's best point, which is also the TRPO
# study's best by its last three evaluations (results/onpolicy_tuning/, trial 5 of each), with
# TRPO's own learning rate, KL limit and conjugate-gradient steps. It beat the previous entry
# (256x256 nets, unnormalised) on 3 fresh seeds at 300k agent steps, intervals apart: mean of the
# last 3 evaluations 9.9 [6.4, 13.5] against 2.1 [-1.3, 5.6] (results/onpolicy_check/).
reach_site_features:
  n_timesteps: 1000000
  policy: MlpPolicy
  n_envs: 4
  n_steps: 2048
  batch_size: 64
  n_critic_updates: 5
  learning_rate: 2.00019e-04
  target_kl: 0.00255434
  cg_max_steps: 15
  gamma: 0.979324
  gae_lambda: 0.998105
  normalize: {norm_obs: true, norm_reward: false}
  policy_kwargs:
    net_arch: {pi: [64, 64], vf: [64, 64]}
    log_std_init: -1.91612
    activation_fn: Tanh
  env_kwargs: {action_repeat: 2}

# Every other _features task: the untuned entry. The reach_site point above lost on
# reach_duplo_features at the CPU table's 100k agent steps (results/cpu_features/README.md):
# seeds 0-1 ended at 0.0 and 0.3, where this entry's 3 seeds averaged 35.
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
