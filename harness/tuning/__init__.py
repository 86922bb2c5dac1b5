"""Hyperparameter tuning: the Optuna study that ``harness.train -optimize`` drives.

The study is built on resolved runs (:mod:`harness.tuning.tuner`). ``harness.tuning`` was one
module before the folders by job: its names are still found here.
"""

from harness._moved import forward

__getattr__ = forward(__name__, "harness.tuning.tuner")
