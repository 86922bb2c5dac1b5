# Agent steps per second of one run, by device, protocol, observation kind and algorithm, used by
# `python -m harness.sweep plan`. Every row comes from real runs, described under `sources`.
machine: not measured yet
speeds:
  cpu:
    default: {features: {}, pixels: {}}
    paper: {features: {}, pixels: {}}
  cuda:
    default: {features: {}, pixels: {}}
    paper: {features: {}, pixels: {}}
sources: []
