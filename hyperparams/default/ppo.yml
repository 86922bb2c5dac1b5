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

# Tuned on reach_site_features (issue 21): the PPO study's best point (results/onpolicy_tuning/ppo,
# trial 5), which beat the previous entry (256x256 nets, 10 epochs, unnormalised) on 3 fresh seeds
# at 300k agent steps: mean of the last 3 evaluations 5.0 against 2.0 (results/onpolicy_check/).
# rl-zoo's MuJoCo style: normalised observations (not rewards), 4 envs x 2048-step rollouts,
# small tanh nets, a low initial log-std and a small learning rate.
reach_site_features:
  n_timesteps: 1000000
  policy: MlpPolicy
  n_envs: 4
  n_steps: 2048
  batch_size: 64
  n_epochs: 5
  learning_rate: 2.94445e-05
  clip_range: 0.3
  gamma: 0.979324
  gae_lambda: 0.998105
  ent_coef: 0.000169515
  max_grad_norm: 0.707526
  normalize: {norm_obs: true, norm_reward: false}
  policy_kwargs:
    net_arch: {pi: [64, 64], vf: [64, 64]}
    log_std_init: -1.91612
    activation_fn: Tanh
  env_kwargs: {action_repeat: 2}

# Every other _features task: the untuned entry. The reach_site point above lost on
# reach_duplo_features at the CPU table's 100k agent steps (results/cpu_features/README.md):
# seed 0 ended at 6.2, where this entry's 3 seeds averaged 28.5.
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
