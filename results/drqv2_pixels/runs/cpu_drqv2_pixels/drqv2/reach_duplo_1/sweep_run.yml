sweep: cpu_drqv2_pixels
run: drqv2/reach_duplo/0
fingerprint:
  algo: drqv2
  task: reach_duplo
  seed: 0
  protocol: default
  n_timesteps: 150000
  hyperparams:
    augmentation_mode: crop
    augmentation_pad: 4
    batch_size: 256
    buffer_size: 800000
    channels_last: true
    compute_dtype: float32
    env_kwargs:
      action_repeat: 2
      frame_stack: 3
    gamma: 0.99
    gradient_steps: 1
    learning_rate: 0.0001
    learning_starts: 2000
    n_steps: 3
    n_timesteps: 150000
    policy: CnnPolicy
    policy_kwargs:
      feature_dim: 50
      net_arch:
      - 1024
      - 1024
    prefetch: false
    replay_buffer_class: FrameStackReplayBuffer
    replay_buffer_kwargs:
      frame_stack: 3
    stddev_clip: 0.3
    stddev_schedule: linear(1.0,0.1,500000)
    tau: 0.01
    train_freq: 2
  eval:
    freq: 10000
    episodes: 10
    n_envs: 1
  device: auto
train_command: python -m harness.train --algo drqv2 --env reach_duplo -n 150000 --eval-freq
  10000 --eval-episodes 10 -f ../runs_pixels --seed 0 -params compute_dtype:"float32"
  n_timesteps:150000
