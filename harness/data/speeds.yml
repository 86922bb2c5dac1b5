# Agent steps per second of one run, per device, observation kind and algorithm, used by
# `python -m harness.sweep plan`. Rows come from real runs; where they came from is below.
machine: not measured yet
speeds:
  cpu:
    features: {}
    pixels: {}
  cuda:
    features: {}
    pixels: {}
