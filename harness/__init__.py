"""RMBench harness: experiment plumbing (CLI, configs, reports) on Stable-Baselines3.

The folders, from the bottom up, each one job: ``cli`` (what every command shares), ``records``
(files and storages), ``algorithms`` (the registry and its rules), ``config`` (hyperparameter
entries), ``run`` (one training run, resolved once), ``tuning``, ``agents`` (loading and playing
trained agents), ``sweeps`` and ``report``; the commands sit on top (``train``, ``evaluate``,
``push_to_hub``, ``sweep``, ``zoo``, ``demo``; ``python -m harness.report``).

Importing this package is cheap on purpose: it must not import torch or dm_control, so that
``wrappers`` can settle the import order those two need (see ``wrappers._bootstrap``).
"""

from harness._moved import install as _install_moved

__version__ = "0.1.0"

_install_moved()
