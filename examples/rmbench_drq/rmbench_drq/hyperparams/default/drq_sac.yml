# drq_sac, "default" protocol: SAC on randomly shifted replay batches (DrQ with K = M = 1, RAD's
# random translation) with an IMPALA encoder, for the pixel tasks.
#   DrQ:    Kostrikov, Yarats, Fergus 2020, https://arxiv.org/abs/2004.13649
#   RAD:    Laskin et al. 2020, https://arxiv.org/abs/2004.14990
#   IMPALA: Espeholt et al. 2018, https://arxiv.org/abs/1802.01561 (the CNN of its Fig. 3)
# Everything but the augmentation and the encoder is the harness's SAC pixel entry
# (hyperparams/default/sac.yml): images scaled to [0, 1] by SB3, 3 stacked frames, action repeat
# 2, FrameStackReplayBuffer storing each frame once (800k transitions in about 17.5 GB).
# augmentation_pad 4 is DrQ's for 84x84 images (0 turns the augmentation off). The actor and the
# critic each have their own ImpalaCNN (SB3's SAC default), each trained by its own loss.
# Pixel tasks only: drq_sac refuses the _features tasks.
default:
  n_timesteps: 500000
  policy: CnnPolicy
  buffer_size: 800000
  replay_buffer_class: FrameStackReplayBuffer
  replay_buffer_kwargs: {frame_stack: 3}  # must equal env_kwargs frame_stack (checked on every add)
  learning_starts: 2000
  batch_size: 256
  learning_rate: 1.0e-4
  tau: 0.01
  gamma: 0.99
  train_freq: 2
  gradient_steps: 1
  ent_coef: auto
  augmentation_pad: 4
  policy_kwargs:
    net_arch: [256, 256]
    features_extractor_class: ImpalaCNN
    features_extractor_kwargs: {features_dim: 256}
  env_kwargs: {frame_stack: 3, action_repeat: 2}
