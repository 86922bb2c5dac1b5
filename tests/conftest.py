"""Shared test configuration.

``wrappers`` is imported first on purpose: it chooses ``MUJOCO_GL`` and the torch/dm_control
import order before any test module touches dm_control.
"""

from __future__ import annotations

import wrappers  # noqa: F401
