algo: drqv2
conf_file: null
device: auto
env: reach_site
env_kwargs:
- render_quality:fast
eval_env_kwargs: null
eval_episodes: 5
eval_freq: 2500
export_best: null
hyperparams:
- 'policy_kwargs:{feature_dim: 16, net_arch: [64, 64], features_extractor_kwargs:
  {n_filters: 4, n_layers: 4}}'
- buffer_size:10000
log_folder: logs/small_benchmark_publish
log_interval: -1
max_total_trials: null
n_eval_envs: 1
n_evaluations: null
n_jobs: 1
n_seeds: 1
n_startup_trials: 10
n_timesteps: 2500
n_trials: 500
num_threads: 1
optimize_hyperparameters: false
progress: false
protocol: default
pruner: median
sampler: tpe
save_freq: -1
save_replay_buffer: false
seed: 0
storage: null
study_name: null
tensorboard_log: ''
trained_agent: ''
trial_id: null
uuid: false
vec_env: dummy
verbose: 0
