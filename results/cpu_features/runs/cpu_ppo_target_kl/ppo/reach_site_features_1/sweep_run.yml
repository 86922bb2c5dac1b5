sweep: cpu_ppo_target_kl
run: ppo/reach_site_features/0
fingerprint:
  algo: ppo
  task: reach_site_features
  seed: 0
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
train_command: python -m harness.train --algo ppo --env reach_site_features --protocol
  default --seed 0 -n 1000000 --eval-freq 50000 --eval-episodes 10 --n-eval-envs 1
  --device auto -params target_kl:0.015 n_timesteps:1000000 -f results/cpu_features/runs
