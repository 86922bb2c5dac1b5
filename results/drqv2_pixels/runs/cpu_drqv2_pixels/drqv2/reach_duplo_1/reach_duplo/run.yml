status: interrupted
algo: drqv2
task: reach_duplo
gym_id: rmbench/reach_duplo-v0
protocol: default
hyperparams_file: hyperparams/default/drqv2.yml
hyperparams_entry: default
seed: 0
eval_seed: 1000000
n_timesteps: 150000
continued_from: ../runs_pixels/cpu_drqv2_pixels/drqv2/reach_duplo_1/resume/ckpt-000000005040/model.zip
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
  commit: 95adb93735330063399a13aa5b72814f1edb88c0
  dirty: false
machine:
  hostname: vm
  platform: Linux-7.3.0-fc-v793-x86_64-with-glibc2.36
  cpu: AMD EPYC
  cpu_identity: family 23 model 1 stepping 2
  cpu_capability: AVX2
  cpus: 2
  python: 3.11.7
  torch_threads: 2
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
started_at: '2026-12-25T14:47:49+00:00'
sweep:
  name: cpu_drqv2_pixels
  file: benchmarks/sweeps/cpu_drqv2_pixels.yml
  run: drqv2/reach_duplo/0
resumed_from_step: 5040
segments: 2
