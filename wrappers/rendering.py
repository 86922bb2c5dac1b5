"""Headless OpenGL backend selection and render-quality profiles.

dm_control reads ``MUJOCO_GL`` once, when it is first imported, so :func:`select_gl_backend`
must run before that import; ``wrappers/__init__.py`` calls it first thing.
"""

from __future__ import annotations

import ctypes
import enum
import os
from dataclasses import dataclass
from typing import Any

from wrappers.errors import EnvConfigError, RenderingUnavailableError, did_you_mean

#: Debian packages that provide each backend (checked on Debian 12 with Mesa llvmpipe).
APT_PACKAGES: dict[str, tuple[str, ...]] = {
    "egl": ("libegl1", "libegl-mesa0", "libgl1-mesa-dri", "libopengl0"),
    "osmesa": ("libosmesa6",),
}

_EGL_PLATFORM_DEVICE_EXT = 0x313F


@dataclass(frozen=True)
class BackendChoice:
    """The outcome of :func:`select_gl_backend`.

    :param backend: the ``MUJOCO_GL`` value in use, or ``None`` when no backend works.
    :param source: ``"user"`` when ``MUJOCO_GL`` was set before we looked, ``"probe"`` otherwise.
    :param failures: why each probed backend was rejected, by backend name.
    """

    backend: str | None
    source: str
    failures: tuple[tuple[str, str], ...] = ()


def _probe_egl() -> str | None:
    """Return ``None`` if a headless EGL display initialises, else the reason it did not.

    This mirrors dm_control's ``create_initialized_headless_egl_display`` with plain ctypes, so
    that probing loads no PyOpenGL platform (PyOpenGL fixes its platform on first import).
    """
    try:
        egl = ctypes.CDLL("libEGL.so.1")
        # PyOpenGL's EGL platform loads libOpenGL.so.0 for the GL entry points.
        ctypes.CDLL("libOpenGL.so.0")
    except OSError as exc:
        return f"cannot load the EGL libraries ({exc})"
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    query_ptr = egl.eglGetProcAddress(b"eglQueryDevicesEXT")
    display_ptr = egl.eglGetProcAddress(b"eglGetPlatformDisplayEXT")
    if not query_ptr or not display_ptr:
        return "libEGL lacks EGL_EXT_device_enumeration / EGL_EXT_platform_device"
    query_devices = ctypes.CFUNCTYPE(
        ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(ctypes.c_int)
    )(query_ptr)
    get_display = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_uint, ctypes.c_void_p, ctypes.c_void_p)(display_ptr)
    egl.eglInitialize.restype = ctypes.c_uint
    egl.eglInitialize.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    count = ctypes.c_int(0)
    if not query_devices(0, None, ctypes.byref(count)) or count.value == 0:
        return "no EGL device found"
    devices = (ctypes.c_void_p * count.value)()
    query_devices(count.value, devices, ctypes.byref(count))
    for device in devices[: count.value]:
        display = get_display(_EGL_PLATFORM_DEVICE_EXT, device, None)
        # No eglTerminate: a device's display is one shared handle, so terminating it would
        # break dm_control's context if it already holds one; initialising twice is a no-op.
        if display and egl.eglInitialize(display, None, None):
            return None
    return f"none of the {count.value} EGL devices could be initialised"


def _probe_osmesa() -> str | None:
    """Return ``None`` if libOSMesa loads, else the reason it did not."""
    errors = []
    for name in ("libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"):
        try:
            ctypes.CDLL(name)
        except OSError as exc:
            errors.append(str(exc))
        else:
            return None
    return "cannot load libOSMesa (" + "; ".join(errors) + ")"


_PROBES = {"egl": _probe_egl, "osmesa": _probe_osmesa}

_choice: BackendChoice | None = None


def select_gl_backend() -> BackendChoice:
    """Pick ``MUJOCO_GL`` (EGL, then OSMesa) unless the user already set it.

    The choice is written to ``os.environ`` so that worker processes (``SubprocVecEnv``) inherit
    it without probing again. When nothing works, ``MUJOCO_GL`` stays unset: state-only
    (``_features``) tasks still run, and building a pixel task raises
    :class:`RenderingUnavailableError` (see :func:`require_rendering`).

    :return: what was chosen and why.
    """
    global _choice
    if _choice is not None:
        return _choice
    user_value = os.environ.get("MUJOCO_GL")
    if user_value:
        _choice = BackendChoice(backend=user_value, source="user")
        return _choice
    failures: list[tuple[str, str]] = []
    for name, probe in _PROBES.items():
        reason = probe()
        if reason is None:
            os.environ["MUJOCO_GL"] = name
            _choice = BackendChoice(backend=name, source="probe", failures=tuple(failures))
            return _choice
        failures.append((name, reason))
    _choice = BackendChoice(backend=None, source="probe", failures=tuple(failures))
    return _choice


def require_rendering() -> str:
    """Return the active ``MUJOCO_GL`` backend, or raise if none works.

    :raises RenderingUnavailableError: with the packages to install, when no backend works.
    """
    choice = select_gl_backend()
    if choice.backend is not None:
        return choice.backend
    reasons = "; ".join(f"{name}: {why}" for name, why in choice.failures)
    raise RenderingUnavailableError(
        "no headless OpenGL backend works, so pixel tasks cannot render "
        f"({reasons}). Install EGL with `apt-get install -y {' '.join(APT_PACKAGES['egl'])}` "
        f"or OSMesa with `apt-get install -y {' '.join(APT_PACKAGES['osmesa'])}`, "
        "or set MUJOCO_GL yourself; `_features` tasks need no rendering"
    )


class RenderQuality(str, enum.Enum):
    """Render-quality profiles for the camera observations.

    ``DEFAULT`` leaves dm_control's pixels unchanged (4096 shadow map, 4x MSAA). ``FAST`` uses a
    512 shadow map and no MSAA: about 5x faster in software rendering, with visibly more
    aliased edges, so it is for smoke tests and never silently mixed with default results.
    """

    DEFAULT = "default"
    FAST = "fast"

    @classmethod
    def parse(cls, value: str | RenderQuality) -> RenderQuality:
        """Return the profile named ``value``.

        :raises EnvConfigError: naming the allowed profiles when ``value`` is not one.
        """
        if isinstance(value, RenderQuality):
            return value
        allowed = [q.value for q in cls]
        if value not in allowed:
            raise EnvConfigError(
                f"render_quality must be one of {allowed}, got {value!r}.{did_you_mean(str(value), allowed)}"
            )
        return cls(value)


#: MJCF ``<visual><quality>`` overrides per profile; ``None`` keeps the model's value.
_QUALITY_SETTINGS: dict[RenderQuality, dict[str, int]] = {
    RenderQuality.DEFAULT: {},
    RenderQuality.FAST: {"shadowsize": 512, "offsamples": 0},
}


def apply_render_quality(mjcf_model: Any, quality: RenderQuality) -> None:
    """Apply a quality profile to a task's root MJCF model.

    It must be the MJCF model (``env.task.root_entity.mjcf_model``), not ``physics.model``:
    composer recompiles the MJCF on every reset, which would drop changes made to the physics.

    :param mjcf_model: the ``mjcf.RootElement`` of the task.
    :param quality: the profile to apply.
    """
    for attribute, value in _QUALITY_SETTINGS[quality].items():
        setattr(mjcf_model.visual.quality, attribute, value)
