"""dm_control manipulation tasks as gymnasium environments.

Import this package before anything that imports dm_control, mujoco rendering or shimmy:

1. With a CUDA build of torch (which ships triton), importing dm_control under EGL/OSMesa
   before triton makes the first torch optimizer segfault (Mesa's LLVM clashes with
   triton's; docs/protocol.md). Loading ``torch._dynamo`` first avoids it.
2. dm_control reads ``MUJOCO_GL`` once at import; :func:`select_gl_backend` sets it first.
"""

from __future__ import annotations

import importlib.util

if importlib.util.find_spec("triton") is not None:
    import torch._dynamo  # noqa: F401  (import order matters, see above)

from wrappers.rendering import RenderQuality, select_gl_backend

select_gl_backend()

from wrappers.factory import CAMERA, EnvSettings, ObservationMode, make_env, register_envs  # noqa: E402
from wrappers.registry import PAPER_TASKS, TASKS, Modality, TaskSpec, resolve_task, tasks  # noqa: E402

register_envs()

__all__ = [
    "CAMERA",
    "PAPER_TASKS",
    "TASKS",
    "EnvSettings",
    "Modality",
    "ObservationMode",
    "RenderQuality",
    "TaskSpec",
    "make_env",
    "register_envs",
    "resolve_task",
    "select_gl_backend",
    "tasks",
]
