sweep: cpu_vpg_check
run: vpg/reach_site_features/102
fingerprint:
  algo: vpg
  task: reach_site_features
  seed: 102
  protocol: default
  n_timesteps: 300000
  hyperparams:
    ent_coef: 0.001
    env_kwargs:
      action_repeat: 2
    gae_lambda: 0.975154
    gamma: 0.992517
    learning_rate: 7.96078e-05
    n_envs: 8
    n_steps: 256
    n_timesteps: 300000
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
    episodes: 20
    n_envs: 1
  device: auto
train_command: 'python -m harness.train --algo vpg --env reach_site_features -n 300000
  --eval-freq 50000 --eval-episodes 20 -f results/onpolicy_check/runs --seed 102 -params
  n_envs:8 n_steps:256 learning_rate:7.96078e-05 vf_learning_rate:0.000695424 n_vf_steps:40
  gamma:0.992517 gae_lambda:0.975154 normalize_advantage:true ent_coef:0.001 normalize:true
  policy_kwargs:{"net_arch": {"pi": [400, 300], "vf": [400, 300]}, "log_std_init":
  -1.21143, "activation_fn": "Tanh"} n_timesteps:300000'
