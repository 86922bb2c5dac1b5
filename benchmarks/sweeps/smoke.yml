# A few hundred steps per run: the README's first sweep and the tests' fixture. Minutes on a CPU.
#   python -m harness.sweep run benchmarks/sweeps/smoke.yml --workers 2
name: smoke
description: two algorithms x one features task x two seeds, tiny networks, 600 agent steps
protocol: default
algos: [ppo, sac]
tasks: [reach_site_features]
seeds: [0, 1]
n_timesteps: 600
params:
  policy_kwargs: {net_arch: [16, 16]}
algo_params:
  ppo: {n_envs: 1, n_steps: 100, batch_size: 50, n_epochs: 2}
  sac: {learning_starts: 100, batch_size: 32, buffer_size: 10000}
eval: {freq: 300, episodes: 2, n_envs: 1}
checkpoint_freq: 100
