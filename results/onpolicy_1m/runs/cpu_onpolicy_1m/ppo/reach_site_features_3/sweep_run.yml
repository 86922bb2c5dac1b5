sweep: cpu_onpolicy_1m
run: ppo/reach_site_features/2
fingerprint:
  algo: ppo
  task: reach_site_features
  seed: 2
  protocol: default
  n_timesteps: 1000000
  hyperparams:
    batch_size: 64
    clip_range: 0.3
    ent_coef: 0.000169515
    env_kwargs:
      action_repeat: 2
    gae_lambda: 0.998105
    gamma: 0.979324
    learning_rate: 2.94445e-05
    max_grad_norm: 0.707526
    n_envs: 4
    n_epochs: 5
    n_steps: 2048
    n_timesteps: 1000000
    normalize:
      norm_obs: true
      norm_reward: false
    policy: MlpPolicy
    policy_kwargs:
      activation_fn: Tanh
      log_std_init: -1.91612
      net_arch:
        pi:
        - 64
        - 64
        vf:
        - 64
        - 64
  eval:
    freq: 50000
    episodes: 10
    n_envs: 1
  device: auto
train_command: python -m harness.train --algo ppo --env reach_site_features -n 1000000
  --eval-freq 50000 --eval-episodes 10 -f results/onpolicy_1m/runs --seed 2 -params
  n_timesteps:1000000
