status: finished
algo: trpo
task: reach_site_features
gym_id: rmbench/reach_site_features-v0
protocol: default
hyperparams_file: hyperparams/default/trpo.yml
hyperparams_entry: default_features
seed: 101
eval_seed: 1000101
n_timesteps: 300000
continued_from: results/onpolicy_check/runs/cpu_onpolicy_check_current/trpo/reach_site_features_102/resume/ckpt-000000251904/model.zip
env:
  task: reach_site_features
  observation: features
  frame_stack: 1
  action_repeat: 2
  render_quality: default
  render_size:
  - 256
  - 256
render_quality: default
device: auto
git:
  commit: c558c9137b6d4f6dd1f83e47fad909cc884f92d6
  dirty: false
machine:
  hostname: vm
  platform: Linux-6.18.44-fc-v4990-x86_64-with-glibc2.36
  cpu: AMD EPYC
  cpu_capability: AVX2
  cpus: 2
  python: 3.11.7
  torch_threads: 1
  cuda: null
  mujoco_gl: egl
versions:
  rmbench-sb3: 0.1.0
  torch: 2.13.0+cpu
  stable-baselines3: 2.9.2
  sb3-contrib: 2.9.2
  rl-zoo3: 2.9.2
  gymnasium: 1.4.0
  dm-control: 1.0.52
  mujoco: 4.0.1
  numpy: 2.4.6
  optuna: 5.1.0
started_at: '2026-12-22T03:17:17+00:00'
sweep:
  name: cpu_onpolicy_check_current
  file: benchmarks/sweeps/cpu_onpolicy_check_current.yml
  run: trpo/reach_site_features/101
resumed_from_step: 251904
segments: 2
num_timesteps: 301056
finished_at: '2026-12-22T03:22:00+00:00'
wall_time_s: 1541.3
