sweep: cpu_onpolicy_1m
run: vpg/reach_site_features/2
fingerprint:
  algo: vpg
  task: reach_site_features
  seed: 2
  protocol: default
  n_timesteps: 1000000
  hyperparams:
    ent_coef: 0.001
    env_kwargs:
      action_repeat: 2
    gae_lambda: 0.975154
    gamma: 0.992517
    learning_rate: 7.96078e-05
    n_envs: 8
    n_steps: 256
    n_timesteps: 1000000
    n_vf_steps: 40
    normalize: true
    normalize_advantage: true
    policy: MlpPolicy
    policy_kwargs:
      activation_fn: Tanh
      log_std_init: -1.21143
      net_arch:
        pi:
        - 400
        - 300
        vf:
        - 400
        - 300
    vf_learning_rate: 0.000695424
  eval:
    freq: 50000
    episodes: 10
    n_envs: 1
  device: auto
train_command: python -m harness.train --algo vpg --env reach_site_features -n 1000000
  --eval-freq 50000 --eval-episodes 10 -f results/onpolicy_1m/runs --seed 2 -params
  n_timesteps:1000000
