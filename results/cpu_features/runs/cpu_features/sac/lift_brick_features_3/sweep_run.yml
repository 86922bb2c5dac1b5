sweep: cpu_features
run: sac/lift_brick_features/2
fingerprint:
  algo: sac
  task: lift_brick_features
  seed: 2
  protocol: default
  n_timesteps: 100000
  hyperparams:
    batch_size: 256
    buffer_size: 1000000
    ent_coef: auto
    env_kwargs:
      action_repeat: 2
    gamma: 0.99
    gradient_steps: 1
    learning_rate: 0.0003
    learning_starts: 5000
    n_timesteps: 100000
    policy: MlpPolicy
    policy_kwargs:
      net_arch:
      - 256
      - 256
    tau: 0.005
    train_freq: 1
  eval:
    freq: 10000
    episodes: 10
    n_envs: 1
  device: auto
train_command: python -m harness.train --algo sac --env lift_brick_features --protocol
  default --seed 2 -n 100000 --eval-freq 10000 --eval-episodes 10 --n-eval-envs 1
  --device auto -params n_timesteps:100000 -f results/cpu_features/runs
