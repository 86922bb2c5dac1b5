sweep: cpu_ppo_duplo_500k
run: ppo/reach_duplo_features/5
fingerprint:
  algo: ppo
  task: reach_duplo_features
  seed: 5
  protocol: default
  n_timesteps: 500000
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
    n_timesteps: 500000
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
  eval:
    freq: 50000
    episodes: 10
    n_envs: 1
  device: auto
train_command: python -m harness.train --algo ppo --env reach_duplo_features -n 500000
  --eval-freq 50000 --eval-episodes 10 -f results/ppo_duplo_500k/runs --seed 5 -params
  n_timesteps:500000
