"""Hyperparameter rules of ``drq_sac``: SAC's, plus the augmentation's pad."""

from __future__ import annotations

from harness.algorithms import rules

#: SAC's rules and ``augmentation_pad``, an integer >= 0 (0 turns the augmentation off).
DRQ_SAC: dict[str, rules.Rule] = {**rules.SAC, "augmentation_pad": rules.integer(0)}
