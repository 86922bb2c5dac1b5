"""DrQ-v2's own settings checks, in one table that the algorithm and the harness both use.

:data:`HYPERPARAM_CHECKS` maps each DrQ-v2-specific constructor argument to its check; a check
takes the value as written (in a YAML file or to the constructor) and returns it, or raises
:class:`~drqv2.errors.DrQV2ConfigError`. :class:`~drqv2.drqv2.DrQV2` runs them on construction and on
load; ``harness.config.entries`` runs them when it reads a hyperparameter file, before any env is built.
The arguments DrQ-v2 shares with SB3's off-policy algorithms (``gamma``, ``buffer_size``, ...)
are SB3's and checked by the harness like theirs.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from drqv2.augmentation import check_mode, check_pad
from drqv2.errors import DrQV2ConfigError
from drqv2.policies import check_compute_dtype
from drqv2.schedules import parse_schedule


def check_schedule(spec: object) -> object:
    """Validate a ``stddev_schedule`` and return it as written (a YAML file keeps the string).

    :raises DrQV2ConfigError: naming the value and the accepted forms.
    """
    parse_schedule(spec)
    return spec


def check_stddev_clip(value: object) -> float:
    """Validate a ``stddev_clip`` (a finite number >= 0).

    :raises DrQV2ConfigError: naming the value.
    """
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) or value < 0:
        raise DrQV2ConfigError(f"stddev_clip must be a finite number >= 0, got {value!r}")
    return float(value)


def check_flag(name: str) -> Callable[[object], bool]:
    """The check of the true/false setting ``name`` (``channels_last``, ``prefetch``).

    :raises DrQV2ConfigError: (from the check) naming the setting and the value.
    """

    def check(value: object) -> bool:
        if not isinstance(value, bool):
            raise DrQV2ConfigError(f"{name} must be true or false, got {value!r}")
        return value

    return check


#: DrQ-v2's own constructor arguments and their checks.
HYPERPARAM_CHECKS: dict[str, Callable[[object], object]] = {
    "stddev_schedule": check_schedule,
    "stddev_clip": check_stddev_clip,
    "augmentation_pad": check_pad,
    "augmentation_mode": check_mode,
    "compute_dtype": check_compute_dtype,
    "channels_last": check_flag("channels_last"),
    "prefetch": check_flag("prefetch"),
}
