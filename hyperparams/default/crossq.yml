# "default" protocol for CrossQ (sb3-contrib; Bhatt et al. 2024, "CrossQ: Batch Normalization in
# Deep Reinforcement Learning for Greater Sample Efficiency and Simplicity"). Not one of the
# paper's seven: a registered baseline beyond the paper. No target networks: batch
# renormalisation in the critic instead, Adam with beta1 0.5, the actor updated every third
# step. State vectors only: sb3-contrib's CrossQ has no CNN policy. n_timesteps counts agent steps.
# The critic here is 256 x 256, the width sb3-contrib says CrossQ already works with: its default
# [1024, 1024] (the paper's 2048) costs about 0.1-0.3 s per update on one CPU core, days per run;
# on a GPU pass -params "policy_kwargs:{net_arch: {pi: [256, 256], qf: [256, 256]}}".
default_features:
  n_timesteps: 300000
  policy: MlpPolicy
  buffer_size: 1000000
  learning_starts: 5000
  batch_size: 256
  learning_rate: 1.0e-3
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  policy_delay: 3
  policy_kwargs:
    net_arch: {pi: [256, 256], qf: [256, 256]}
  env_kwargs: {action_repeat: 2}
