# Issue 39: the project's first learning from pixels. DrQ-v2 on reach_duplo from 84x84 camera
# frames, the default protocol's entry (the reference's settings: facebookresearch/drqv2 @ c0c650b,
# frame stack 3, action repeat 2), seeds 0-2, 150k agent steps = 300k frames, evaluated every
# 10k agent steps (20k frames: the points of the reference's published curve) with 10 episodes,
# as the reference evaluates. The yardstick is the reference's own ten seeds on reach_duplo
# (harness/data/reference/drqv2_reach_duplo.csv): at 300k frames mean 87.5, range 40.4-134.7.
#
# One pin over the entry: compute_dtype float32. The entry's `auto` is float32 on an AVX2-only
# CPU (where seed 0 started) but bfloat16 on an AMX or AVX-512 BF16 one; a run resumed on another
# machine kind would change its arithmetic mid-run, and the three seeds would not share settings.
#
# The rule that judges it, declared before training (2026-12-24, before any step of seed 0):
#   statistic: each seed's evaluation at 300k frames (150k agent steps), the mean of its 10
#     deterministic episodes: the statistic the reference's curve reports at each point, applied
#     to the reference's ten seeds the same way. Not the mean of the last three evaluations.
#   (a) the three seeds' mean lies inside the reference's ten-seed range at 300k frames
#       ([40.4, 134.7]), and its 95% Student-t interval over seeds overlaps the reference's
#       (87.5 [64.6, 110.5]);
#   (b) every seed beats both baselines: the 95% Student-t interval of that seed's 10 episode
#       returns lies wholly above the upper end of the random and of the zero-action policy's
#       95% interval on reach_duplo (harness.report's baselines).
#   Both (a) and (b): the pixel pipeline reproduces the reference at 300k frames. Either one
#   failing: it does not, and the report says which part failed.
# Early check (issue 39): at each evaluation seed 0 is compared with the reference's ten seeds;
# below their range (at 200k frames 6.8-62.9) the run stops and the cause is found first.
#
# checkpoint_freq 5000 agent steps (about 75 minutes at this CPU's speed): a session here lasts at
# most 3 hours, so a longer interval would lose every session's work to its end; a checkpoint holds
# the replay buffer (about 3.3 GB at 150k transitions), the newest intact one kept.
#   python -m harness.sweep plan benchmarks/sweeps/cpu_drqv2_pixels.yml
#   python -m harness.sweep run benchmarks/sweeps/cpu_drqv2_pixels.yml -f ../runs_pixels --only seed=0 --threads-per-run 2
#   python -m harness.sweep run benchmarks/sweeps/cpu_drqv2_pixels.yml -f ../runs_pixels --workers 2 --threads-per-run 1
#   (seeds 1 and 2 side by side: 1.23x the throughput of one at a time, results/benchmarks/drqv2_side_by_side.md)
#   python -m harness.sweep collect benchmarks/sweeps/cpu_drqv2_pixels.yml -f ../runs_pixels --to results/drqv2_pixels/runs --include-unfinished
#   python -m harness.report -f results/drqv2_pixels/runs/cpu_drqv2_pixels -o results/drqv2_pixels
# (harness.report applies the rule above: final.md's "Against the published reference curve".)
name: cpu_drqv2_pixels
description: DrQ-v2 x reach_duplo (pixels) x seeds 0-2, 150k agent steps (300k frames), default protocol, float32
protocol: default
algos: [drqv2]
tasks: [reach_duplo]
seeds: [0, 1, 2]
n_timesteps: 150000
eval: {freq: 10000, episodes: 10, n_envs: 1}
checkpoint_freq: 5000
algo_params:
  drqv2: {compute_dtype: float32}
