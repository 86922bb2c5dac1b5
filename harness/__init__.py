"""RMBench harness: experiment plumbing (CLI, configs, reports) on Stable-Baselines3.

Importing this package is cheap on purpose: it must not import torch or dm_control, so that
``wrappers`` can settle the import order those two need (see ``wrappers._bootstrap``).
"""

__version__ = "0.1.0"
