# DrQ-SAC (this plug-in) on the two reach tasks from pixels, 3 seeds, beside the committed
# baselines: after `pip install -e examples/rmbench_drq` (README, "Benchmark your own algorithm"):
#   python -m harness.sweep plan examples/rmbench_drq/sweep.yml
#   python -m harness.sweep run examples/rmbench_drq/sweep.yml -f logs/sweeps --workers 2
#   python -m harness.report -f logs/sweeps/drq_sac_pixels -f results/cpu_features/runs/cpu_features -o report
# Pixel updates with the IMPALA encoder need a GPU for this budget (README of the plug-in).
name: drq_sac_pixels
description: DrQ-SAC (random shifts, IMPALA CNN) x reach_site, reach_duplo (pixels) x seeds 0-2, 100k agent steps
protocol: default
algos: [drq_sac]
tasks: [reach_site, reach_duplo]
seeds: [0, 1, 2]
n_timesteps: 100000
eval: {freq: 10000, episodes: 10, n_envs: 1}
checkpoint_freq: 10000
