status: finished
algo: drqv2
task: reach_duplo
gym_id: rmbench/reach_duplo-v0
protocol: default
hyperparams_file: hyperparams/default/drqv2.yml
hyperparams_entry: default
seed: 1
eval_seed: 1000001
n_timesteps: 3000
continued_from: null
env:
  task: reach_duplo
  observation: pixels
  frame_stack: 3
  action_repeat: 2
  render_quality: default
  render_size:
  - 256
  - 256
render_quality: default
device: auto
git:
  commit: de6be3b34a256ec112bccfeee31a15311841fe1f
  dirty: false
machine:
  hostname: vm
  platform: Linux-7.3.0-fc-v793-x86_64-with-glibc2.36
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
started_at: '2026-12-25T12:21:32+00:00'
num_timesteps: 3000
compute_dtype_in_use: float32
finished_at: '2026-12-25T13:16:21+00:00'
wall_time_s: 3288.9
