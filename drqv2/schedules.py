"""Exploration-noise schedules, counted in agent steps, as in the DrQ-v2 reference.

The reference (``utils.schedule`` in facebookresearch/drqv2) parses ``"0.2"`` or
``"linear(init,final,duration)"`` from its config. Here the same strings are parsed by a small
regular-expression parser (no ``eval``) into picklable objects, so a schedule can be written in
YAML (``stddev_schedule: linear(1.0,0.1,100000)``) and saved with the model.

"Step" means agent step: SB3's ``num_timesteps`` when action repeat lives inside the env.
``linear(1.0,0.1,500000)`` therefore decays over 500k agent steps = 1M frames at action repeat 2.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import Any

from drqv2.errors import DrQV2ConfigError

_NUMBER = r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*"
_LINEAR = re.compile(rf"linear\({_NUMBER},{_NUMBER},{_NUMBER}\)")


def _check_std(value: float, spec: object) -> float:
    if not math.isfinite(value) or value < 0.0:
        raise DrQV2ConfigError(f"stddev_schedule values must be finite and >= 0, got {value} in {spec!r}")
    return value


class ConstantSchedule:
    """A constant standard deviation.

    :param value: the standard deviation, >= 0.
    :raises DrQV2ConfigError: for a negative or non-finite value.
    """

    def __init__(self, value: float) -> None:
        self.value = _check_std(float(value), value)

    def __call__(self, step: int) -> float:
        """Return the value; ``step`` (agent steps) is ignored."""
        return self.value

    def __repr__(self) -> str:
        return repr(self.value)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, ConstantSchedule) and other.value == self.value

    def __hash__(self) -> int:
        return hash(self.value)


class LinearSchedule:
    """From ``initial`` to ``final`` linearly over ``duration`` agent steps, then constant.

    The formula is the reference's: ``mix = clip(step / duration, 0, 1)``, value
    ``(1 - mix) * initial + mix * final``.

    :param initial: the value at step 0, >= 0.
    :param final: the value from step ``duration`` on, >= 0.
    :param duration: the number of agent steps of the decay, > 0.
    :raises DrQV2ConfigError: for negative values or a non-positive duration.
    """

    def __init__(self, initial: float, final: float, duration: float) -> None:
        spec = f"linear({initial},{final},{duration})"
        self.initial = _check_std(float(initial), spec)
        self.final = _check_std(float(final), spec)
        if not math.isfinite(duration) or duration <= 0:
            raise DrQV2ConfigError(f"stddev_schedule duration must be > 0 agent steps, got {duration} in {spec!r}")
        self.duration = float(duration)

    def __call__(self, step: int) -> float:
        """Return the value at agent step ``step``."""
        mix = min(max(step / self.duration, 0.0), 1.0)
        return (1.0 - mix) * self.initial + mix * self.final

    def __repr__(self) -> str:
        duration = int(self.duration) if self.duration.is_integer() else self.duration
        return f"linear({self.initial},{self.final},{duration})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, LinearSchedule) and (other.initial, other.final, other.duration) == (
            self.initial,
            self.final,
            self.duration,
        )

    def __hash__(self) -> int:
        return hash((self.initial, self.final, self.duration))


#: What ``stddev_schedule`` may be: a number, a schedule string, or a callable of the agent step.
ScheduleSpec = float | int | str | Callable[[int], float]


def parse_schedule(spec: Any) -> Callable[[int], float]:
    """Turn a schedule spec into a callable of the agent step.

    Accepted: a number (constant), a numeric string (``"0.2"``), ``"linear(init,final,duration)"``,
    or a callable (returned unchanged, e.g. a schedule parsed before).

    :param spec: the value from the constructor or a YAML file.
    :return: a picklable schedule (or the callable that was given).
    :raises DrQV2ConfigError: naming the value and the accepted forms.
    """
    if isinstance(spec, bool):
        raise DrQV2ConfigError(f"stddev_schedule must be a number or 'linear(init,final,duration)', got {spec!r}")
    if isinstance(spec, int | float):
        return ConstantSchedule(spec)
    if isinstance(spec, str):
        text = spec.strip()
        match = _LINEAR.fullmatch(text)
        if match is not None:
            initial, final, duration = (float(g) for g in match.groups())
            return LinearSchedule(initial, final, duration)
        try:
            return ConstantSchedule(float(text))
        except ValueError:
            pass  # not a number either: fall through to the error naming both forms
        raise DrQV2ConfigError(f"stddev_schedule must be a number or 'linear(init,final,duration)', got {spec!r}")
    if callable(spec):
        return spec  # type: ignore[no-any-return]
    raise DrQV2ConfigError(f"stddev_schedule must be a number or 'linear(init,final,duration)', got {spec!r}")
