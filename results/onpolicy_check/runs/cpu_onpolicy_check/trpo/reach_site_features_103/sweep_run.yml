sweep: cpu_onpolicy_check
run: trpo/reach_site_features/102
fingerprint:
  algo: trpo
  task: reach_site_features
  seed: 102
  protocol: default
  n_timesteps: 300000
  hyperparams:
    batch_size: 64
    cg_max_steps: 15
    env_kwargs:
      action_repeat: 2
    gae_lambda: 0.998105
    gamma: 0.979324
    learning_rate: 0.000200019
    n_critic_updates: 5
    n_envs: 4
    n_steps: 2048
    n_timesteps: 300000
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
    target_kl: 0.00255434
  eval:
    freq: 50000
    episodes: 20
    n_envs: 1
  device: auto
train_command: 'python -m harness.train --algo trpo --env reach_site_features -n 300000
  --eval-freq 50000 --eval-episodes 20 -f results/onpolicy_check/runs --seed 102 -params
  n_envs:4 n_steps:2048 batch_size:64 n_critic_updates:5 learning_rate:0.000200019
  target_kl:0.00255434 cg_max_steps:15 gamma:0.979324 gae_lambda:0.998105 normalize:{"norm_obs":
  true, "norm_reward": false} policy_kwargs:{"net_arch": {"pi": [64, 64], "vf": [64,
  64]}, "log_std_init": -1.91612, "activation_fn": "Tanh"} n_timesteps:300000'
