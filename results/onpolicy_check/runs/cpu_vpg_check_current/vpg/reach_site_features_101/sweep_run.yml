sweep: cpu_vpg_check_current
run: vpg/reach_site_features/100
fingerprint:
  algo: vpg
  task: reach_site_features
  seed: 100
  protocol: default
  n_timesteps: 300000
  hyperparams:
    ent_coef: 0.0
    env_kwargs:
      action_repeat: 2
    gae_lambda: 0.95
    gamma: 0.99
    learning_rate: 0.0003
    n_envs: 1
    n_steps: 2000
    n_timesteps: 300000
    n_vf_steps: 80
    normalize: false
    normalize_advantage: true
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
    vf_learning_rate: 0.001
  eval:
    freq: 50000
    episodes: 20
    n_envs: 1
  device: auto
train_command: 'python -m harness.train --algo vpg --env reach_site_features -n 300000
  --eval-freq 50000 --eval-episodes 20 -f results/onpolicy_check/runs --seed 100 -params
  n_envs:1 n_steps:2000 learning_rate:0.0003 vf_learning_rate:0.001 n_vf_steps:80
  gamma:0.99 gae_lambda:0.95 normalize_advantage:true ent_coef:0.0 normalize:false
  policy_kwargs:{"net_arch": {"pi": [256, 256], "vf": [256, 256]}, "log_std_init":
  -0.5} n_timesteps:300000'
