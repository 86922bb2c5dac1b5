algo: vpg
conf_file: null
device: auto
env: reach_site_features
env_kwargs:
  action_repeat: 2
eval_env_kwargs:
  action_repeat: 2
eval_episodes: 20
eval_freq: 50000
export_best: null
hyperparams:
- n_envs:8
- n_steps:256
- learning_rate:7.96078e-05
- vf_learning_rate:0.000695424
- n_vf_steps:40
- gamma:0.992517
- gae_lambda:0.975154
- normalize_advantage:true
- ent_coef:0.001
- normalize:true
- 'policy_kwargs:{"net_arch": {"pi": [400, 300], "vf": [400, 300]}, "log_std_init":
  -1.21143, "activation_fn": "Tanh"}'
- n_timesteps:300000
log_folder: results/onpolicy_check/runs/cpu_vpg_check
log_interval: -1
max_total_trials: null
n_eval_envs: 1
n_evaluations: null
n_jobs: 1
n_seeds: 1
n_startup_trials: 10
n_timesteps: 300000
n_trials: 500
num_threads: 1
optimize_hyperparameters: false
progress: false
protocol: default
pruner: median
sampler: tpe
save_freq: -1
save_replay_buffer: false
seed: 102
storage: null
study_name: null
tensorboard_log: ''
track: false
trained_agent: ''
trial_id: null
uuid: false
vec_env: dummy
verbose: 1
wandb_entity: null
wandb_group: null
wandb_project_name: rmbench
wandb_tags: []
