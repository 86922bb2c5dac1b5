status: finished
algo: ppo
task: reach_duplo_features
gym_id: rmbench/reach_duplo_features-v0
protocol: default
hyperparams_file: hyperparams/default/ppo.yml
hyperparams_entry: default_features
seed: 2
eval_seed: 1000002
n_timesteps: 1000000
continued_from: results/onpolicy_1m/runs/cpu_onpolicy_1m/ppo/reach_duplo_features_3/resume/ckpt-000000651264/model.zip
env:
  task: reach_duplo_features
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
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  dirty: false
machine:
  hostname: vm
  platform: Linux-6.18.44-fc-v5701-x86_64-with-glibc2.36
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
started_at: '2026-12-24T00:22:47+00:00'
sweep:
  name: cpu_onpolicy_1m
  file: benchmarks/sweeps/cpu_onpolicy_1m.yml
  run: ppo/reach_duplo_features/2
resumed_from_step: 651264
segments: 2
num_timesteps: 1001472
finished_at: '2026-12-24T00:52:33+00:00'
wall_time_s: 5502.0
