sweep: cpu_features
run: ppo/lift_brick_features/2
fingerprint:
  algo: ppo
  task: lift_brick_features
  seed: 2
  protocol: default
  n_timesteps: 100000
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
    n_timesteps: 100000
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
    freq: 10000
    episodes: 10
    n_envs: 1
  device: auto
train_command: python -m harness.train --algo ppo --env lift_brick_features --protocol
  default --seed 2 -n 100000 --eval-freq 10000 --eval-episodes 10 --n-eval-envs 1
  --device auto -params n_timesteps:100000 -f results/cpu_features/runs
