# RMBench "paper" protocol, DrQ-v2: the reference configuration (facebookresearch/drqv2 @ c0c650b,
# docs/protocol.md, "DrQ-v2 reference"), frame stack 3, action repeat 2, and the paper's per-task
# settings: lr 8e-5 on place_brick, place_cradle, stack_2_bricks_moveable_base; exploration std
# linear(1.0,0.1,100000) on lift_brick, lift_large_box, reach_site, stack_2_bricks and
# linear(1.0,0.1,500000) elsewhere. Schedules count agent steps (100000 agent steps = 200k frames).
#
# Budget: n_timesteps counts agent steps. 200000 agent steps x action repeat 2 = 400k control
# steps (frames), the 400k env steps the other five algorithms get. Fix: the original's DrQ-v2
# MER covered only its first 62.5k env steps, so the budgets were not matched.
#
# Pixels only: DrQ-v2 has no entry for the _features tasks.
default: &drqv2
  n_timesteps: 200000
  policy: CnnPolicy
  # The reference keeps 1e6 transitions; 200k agent steps never fill more than 200k, so this is
  # the same replay, and it allocates 4.3 GB (one 3x84x84 frame per transition) instead of 21 GB.
  buffer_size: 200000
  replay_buffer_class: FrameStackReplayBuffer
  replay_buffer_kwargs: {frame_stack: 3}  # must equal env_kwargs frame_stack (checked on every add)
  learning_starts: 2000  # num_seed_frames 4000 at action repeat 2: uniform random actions
  batch_size: 256
  learning_rate: 1.0e-4
  tau: 0.01
  gamma: 0.99
  n_steps: 3
  train_freq: 2  # update_every_steps 2: one update per 2 agent steps
  gradient_steps: 1
  stddev_schedule: linear(1.0,0.1,500000)
  stddev_clip: 0.3
  augmentation_pad: 4
  augmentation_mode: grid_sample  # the reference's bilinear sampling
  compute_dtype: float32  # the reference's precision (bfloat16: see the default protocol)
  channels_last: false
  policy_kwargs:
    feature_dim: 50
    net_arch: [1024, 1024]
  env_kwargs: {frame_stack: 3, action_repeat: 2}

place_brick: &slow_lr
  <<: *drqv2
  learning_rate: 8.0e-5
place_cradle:
  <<: *slow_lr
stack_2_bricks_moveable_base:
  <<: *slow_lr
reach_duplo:
  <<: *drqv2
reassemble_5_bricks_random_order:
  <<: *drqv2
lift_brick: &fast_std
  <<: *drqv2
  stddev_schedule: linear(1.0,0.1,100000)
lift_large_box:
  <<: *fast_std
reach_site:
  <<: *fast_std
stack_2_bricks:
  <<: *fast_std
