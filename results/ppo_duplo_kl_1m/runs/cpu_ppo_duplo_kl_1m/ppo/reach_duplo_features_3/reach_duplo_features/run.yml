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
continued_from: ../runs3/results/ppo_duplo_kl_1m/runs/cpu_ppo_duplo_kl_1m/ppo/reach_duplo_features_3/resume/ckpt-000000901120/model.zip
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
  commit: ac0e55917bf20be88f7bc2a906eddafb9163dd69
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
started_at: '2026-12-24T05:08:11+00:00'
sweep:
  name: cpu_ppo_duplo_kl_1m
  file: benchmarks/sweeps/cpu_ppo_duplo_kl_1m.yml
  run: ppo/reach_duplo_features/2
resumed_from_step: 901120
segments: 3
num_timesteps: 1001472
finished_at: '2026-12-24T05:17:27+00:00'
wall_time_s: 5707.3
