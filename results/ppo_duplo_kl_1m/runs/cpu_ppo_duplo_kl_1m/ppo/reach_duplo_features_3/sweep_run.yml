sweep: cpu_ppo_duplo_kl_1m
run: ppo/reach_duplo_features/2
fingerprint:
  algo: ppo
  task: reach_duplo_features
  seed: 2
  protocol: default
  n_timesteps: 1000000
  hyperparams:
    batch_size: 64
    clip_range: 0.2
    ent_coef: 0.0
    env_kwargs:
      action_repeat: 2
    gae_lambda: 0.95
    gamma: 0.99
    learning_rate: 0.0003
    n_epochs: 10
    n_steps: 2048
    n_timesteps: 1000000
    policy: MlpPolicy
    policy_kwargs:
      log_std_init: -0.5
      net_arch:
        pi:
        - 256
        - 256
        vf:
        - 256
        - 256
    target_kl: 0.015
  eval:
    freq: 50000
    episodes: 10
    n_envs: 1
  device: auto
train_command: 'python -m harness.train --algo ppo --env reach_duplo_features -n 1000000
  --eval-freq 50000 --eval-episodes 10 -f results/ppo_duplo_kl_1m/runs --seed 2 -params
  n_steps:2048 batch_size:64 n_epochs:10 learning_rate:0.0003 clip_range:0.2 gamma:0.99
  gae_lambda:0.95 ent_coef:0.0 policy_kwargs:{"net_arch": {"pi": [256, 256], "vf":
  [256, 256]}, "log_std_init": -0.5} target_kl:0.015 n_timesteps:1000000'
