"""Hyperparameter entries: the bundled YAML files per algorithm and protocol, resolved and checked.

:mod:`harness.config.entries` resolves and validates an entry, :mod:`harness.config.values`
parses ``key:value`` values and YAML, :mod:`harness.config.normalization` holds observation and
reward normalisation. ``harness.config`` was one module before the folders by job: its names
(``resolve_hyperparams``, ``materialize``, ``validate_hyperparams``, ...) are still found here.
"""

from harness._moved import forward

__getattr__ = forward(__name__, "harness.config.entries")
