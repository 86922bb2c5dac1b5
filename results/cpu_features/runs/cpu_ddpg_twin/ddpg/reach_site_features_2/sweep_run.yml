sweep: cpu_ddpg_twin
run: ddpg/reach_site_features/1
fingerprint:
  algo: ddpg
  task: reach_site_features
  seed: 1
  protocol: default
  n_timesteps: 100000
  hyperparams:
    batch_size: 256
    buffer_size: 1000000
    env_kwargs:
      action_repeat: 2
    gamma: 0.99
    gradient_steps: 1
    learning_rate: 0.001
    learning_starts: 5000
    n_timesteps: 100000
    noise_std: 0.2
    noise_type: normal
    policy: MlpPolicy
    policy_kwargs:
      n_critics: 2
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
train_command: 'python -m harness.train --algo ddpg --env reach_site_features --protocol
  default --seed 1 -n 100000 --eval-freq 10000 --eval-episodes 10 --n-eval-envs 1
  --device auto -params policy_kwargs:{"net_arch": [256, 256], "n_critics": 2} n_timesteps:100000
  -f results/cpu_features/runs'
