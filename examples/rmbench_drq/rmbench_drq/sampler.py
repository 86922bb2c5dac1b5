"""The ``-optimize`` search space of ``drq_sac``."""

from __future__ import annotations

from harness.algorithms.samplers import Space, sample_sac

#: Pads searched: off, half, DrQ's 4 (of 84 pixels) and double.
AUGMENTATION_PADS = (0, 2, 4, 8)


def sample_drq_sac(s: Space) -> None:
    """DrQ-SAC: SAC's space (``harness.algorithms.samplers.sample_sac``) plus the shift pad in pixels."""
    sample_sac(s)
    s.categorical("augmentation_pad", list(AUGMENTATION_PADS))
