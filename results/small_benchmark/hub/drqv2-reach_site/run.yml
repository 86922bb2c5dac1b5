status: finished
algo: drqv2
task: reach_site
gym_id: rmbench/reach_site-v0
protocol: default
hyperparams_file: hyperparams/default/drqv2.yml
hyperparams_entry: default
seed: 0
eval_seed: 1000000
n_timesteps: 2500
continued_from: null
env:
  task: reach_site
  observation: pixels
  frame_stack: 3
  action_repeat: 2
  render_quality: fast
  render_size:
  - 256
  - 256
render_quality: fast
device: auto
git:
  commit: b042200cb182d05ac2ad98b0034f688cf385d264
  dirty: false
machine:
  hostname: vm
  platform: Linux-6.18.44-fc-v1782-x86_64-with-glibc2.36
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
started_at: '2026-12-14T20:26:30+00:00'
num_timesteps: 2500
finished_at: '2026-12-14T20:29:42+00:00'
wall_time_s: 191.9
