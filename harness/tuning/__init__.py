"""Hyperparameter tuning: the Optuna study that ``harness.train -optimize`` drives.

:mod:`harness.tuning.tuner` trains the trials of a study built on resolved runs;
:mod:`harness.tuning.study` holds what does not train: samplers, pruners, trial states, the
table of trials and the export of the best. ``harness.tuning`` was one module before the
folders by job: its names are still found here.
"""

from harness._moved import forward

__getattr__ = forward(__name__, "harness.tuning.tuner", "harness.tuning.study")
