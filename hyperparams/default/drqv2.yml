# "default" protocol, DrQ-v2: the reference configuration (facebookresearch/drqv2 @ c0c650b;
# docs/protocol.md, "DrQ-v2 reference") on this project's pixel tasks, frame stack 3, action repeat 2.
# n_timesteps counts agent steps (500k agent steps = 1M control steps), like the other defaults.
#
# Replay: FrameStackReplayBuffer stores each 3x84x84 frame once (about 21.9 KB per transition
# with its bookkeeping; SB3's buffer stores obs and next_obs, 127 KB), so 800k transitions take
# about 17.5 GB: what fits a 24 GB machine beside the learner and the renderer. The reference
# keeps 1e6 (21.9 GB here).
#
# Speed (benchmarks/drqv2_speed.py), each changing numerics only, not the maths:
# - compute_dtype auto: bfloat16 autocast for the convolutions (nearly all the FLOPs) where the
#   hardware has native bfloat16 (AMX or AVX-512 BF16 CPUs, Ampere+ GPUs), float32 elsewhere:
#   on an AVX2-only CPU (AMD EPYC, 2026-12-18) torch's bfloat16 convolution is a reference
#   kernel, 9x slower than float32 (drqv2/policies.py native_bfloat16); run.yml records
#   compute_dtype_in_use. channels_last for the convolutions;
# - augmentation_mode crop: the random shift as an exact integer crop on uint8 instead of
#   bilinear grid_sample (equal up to grid_sample's rounding, < 0.004 on the 0-255 scale).
# Together an update at batch 256 ran 2.6x faster than fp32 (2.2 s -> 0.86 s, 1 torch thread,
# 2-core CPU with AMX). On a shared 2-core machine run with --num-threads 1: two threads were
# about 2x slower there.
# compute_dtype: float32, channels_last: false and augmentation_mode: grid_sample give the
# reference's arithmetic (the paper protocol uses them).
#
# Pixels only: DrQ-v2 has no entry for the _features tasks.
default:
  n_timesteps: 500000
  policy: CnnPolicy
  buffer_size: 800000
  replay_buffer_class: FrameStackReplayBuffer
  # frame_stack must equal env_kwargs frame_stack (checked on every add). With --device cuda,
  # pin_memory: true gathers batches into page-locked memory and copies them non_blocking (same
  # batches); off until benchmarks/gpu_check.sh has measured it on a GPU (speed.txt, profile.txt).
  replay_buffer_kwargs: {frame_stack: 3}
  learning_starts: 2000
  batch_size: 256
  learning_rate: 1.0e-4
  tau: 0.01
  gamma: 0.99
  n_steps: 3
  train_freq: 2
  gradient_steps: 1
  stddev_schedule: linear(1.0,0.1,500000)
  stddev_clip: 0.3
  augmentation_pad: 4
  augmentation_mode: crop  # the same shifts as grid_sample, exact, on uint8, 7-10x faster
  compute_dtype: auto  # bfloat16 where native (AMX, AVX-512 BF16, Ampere+), else float32
  channels_last: true
  # true: draw the next batch on a background thread while the update runs (drqv2/prefetch.py;
  # a train call's first batch then predates the rollout's 2 newest transitions). No gain shows
  # on this CPU (an 8 ms draw beside a 1.2 s update); on a GPU, where the update takes a few ms,
  # benchmarks/gpu_check.sh measures it (speed.txt).
  prefetch: false
  policy_kwargs:
    feature_dim: 50
    net_arch: [1024, 1024]
  env_kwargs: {frame_stack: 3, action_repeat: 2}
