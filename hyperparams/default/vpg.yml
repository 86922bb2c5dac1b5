# "default" protocol, VPG (vpg/: the paper's vanilla policy gradient): per rollout one policy
# step (Adam) and 80 value steps at lr 1e-3 on the discounted reward-to-go; GAE 0.95
# advantages, normalised; no entropy bonus, no gradient clipping.
default:
  n_timesteps: 500000
  policy: CnnPolicy
  n_envs: 2
  n_steps: 1000
  learning_rate: 3.0e-4
  vf_learning_rate: 1.0e-3
  n_vf_steps: 80
  vf_batch_size: 256       # NatureCNN: 80 full-batch steps of 2000 frames would dominate the update
  gamma: 0.99
  gae_lambda: 0.95
  normalize_advantage: true
  ent_coef: 0.0
  policy_kwargs:
    log_std_init: -0.5
  env_kwargs: {frame_stack: 3, action_repeat: 2}

default_features:
  n_timesteps: 1000000
  policy: MlpPolicy
  n_steps: 2000
  learning_rate: 3.0e-4
  vf_learning_rate: 1.0e-3
  n_vf_steps: 80
  gamma: 0.99
  gae_lambda: 0.95
  normalize_advantage: true
  ent_coef: 0.0
  policy_kwargs:
    net_arch: {pi: [256, 256], vf: [256, 256]}
    log_std_init: -0.5
  env_kwargs: {action_repeat: 2}
