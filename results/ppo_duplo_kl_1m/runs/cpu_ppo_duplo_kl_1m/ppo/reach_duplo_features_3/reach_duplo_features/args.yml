algo: ppo
conf_file: null
device: auto
env: reach_duplo_features
env_kwargs:
  action_repeat: 2
eval_env_kwargs:
  action_repeat: 2
eval_episodes: 10
eval_freq: 50000
export_best: null
hyperparams:
- n_steps:2048
- batch_size:64
- n_epochs:10
- learning_rate:0.0003
- clip_range:0.2
- gamma:0.99
- gae_lambda:0.95
- ent_coef:0.0
- 'policy_kwargs:{"net_arch": {"pi": [256, 256], "vf": [256, 256]}, "log_std_init":
  -0.5}'
- target_kl:0.015
- n_timesteps:1000000
log_folder: results/ppo_duplo_kl_1m/runs/cpu_ppo_duplo_kl_1m
log_interval: -1
max_total_trials: null
n_eval_envs: 1
n_evaluations: null
n_jobs: 1
n_seeds: 1
n_startup_trials: 10
n_timesteps: 1000000
n_trials: 500
num_threads: 1
optimize_hyperparameters: false
progress: false
protocol: default
pruner: median
sampler: tpe
save_freq: -1
save_replay_buffer: false
seed: 2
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
