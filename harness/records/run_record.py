"""What every run folder records about itself: seed, protocol, budget, versions, commit, machine.

Also the one place YAML files are read and records written: :func:`write_yaml` writes plain YAML,
:func:`read_yaml` reads it back (and every other YAML file: ``done.yml``, ``latest.yml``, a run's
``config.yml``, and, with ``harness.config.entries``'s loader, hyperparameter and sweep files),
:func:`read_zoo_yaml` reads rl-zoo's Python-tagged ``config.yml``.
"""

from __future__ import annotations

import datetime as dt
import importlib.metadata
import os
import platform
import socket
import subprocess
import sys
from pathlib import Path
from typing import Any

import yaml

from harness.cli.errors import ConfigError

#: Distributions whose versions decide a result.
VERSIONED = (
    "rmbench-sb3",
    "torch",
    "stable-baselines3",
    "sb3-contrib",
    "rl-zoo3",
    "gymnasium",
    "dm-control",
    "mujoco",
    "numpy",
    "optuna",
)

#: The checkout's root (``harness/records/`` is two folders below it); ``site-packages`` in a wheel.
REPO_ROOT = Path(__file__).resolve().parents[2]


def package_versions() -> dict[str, str]:
    """Installed versions of :data:`VERSIONED` (``"not installed"`` for missing ones)."""
    out = {}
    for name in VERSIONED:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def git_state() -> dict[str, Any]:
    """The checkout's commit and whether it had uncommitted changes (``None`` outside git)."""

    def run(*args: str) -> str | None:
        try:
            result = subprocess.run(["git", *args], cwd=REPO_ROOT, capture_output=True, text=True, check=True)
        except (OSError, subprocess.CalledProcessError):
            return None
        return result.stdout.strip()

    if not (REPO_ROOT / "pyproject.toml").is_file():
        # Installed from a wheel: REPO_ROOT is site-packages, and a git repository around it
        # (a project's .venv) is not the code that runs.
        return {"commit": None, "dirty": None}
    commit = run("rev-parse", "HEAD")
    status = run("status", "--porcelain", "--untracked-files=no")
    return {"commit": commit, "dirty": None if status is None else bool(status)}


def _cpuinfo(path: Path) -> dict[str, str]:
    """The first processor's ``key: value`` lines of a Linux ``/proc/cpuinfo`` (empty elsewhere)."""
    fields: dict[str, str] = {}
    try:
        with path.open(encoding="utf-8") as f:
            for line in f:
                if not line.strip():
                    if fields:
                        break  # the first processor's block is enough: a VM's are alike
                    continue
                key, _, value = line.partition(":")
                fields.setdefault(key.strip(), value.strip())
    except OSError:
        pass  # not Linux: the callers fall back or record nothing
    return fields


def cpu_model(cpuinfo: Path = Path("/proc/cpuinfo")) -> str | None:
    """The CPU's model name (``/proc/cpuinfo`` on Linux, else what ``platform`` knows).

    Recorded because the same model replays an evaluation bitwise only on the same kind of CPU:
    torch's kernels round differently on other vector units, and contact dynamics amplify it.
    """
    return _cpuinfo(cpuinfo).get("model name") or platform.processor() or None


def cpu_identity(cpuinfo: Path = Path("/proc/cpuinfo")) -> str | None:
    """The CPU's generation as x86 numbers it: ``"family 23 model 1 stepping 2"``, or None.

    A cloud VM's model name is often only the vendor's line ("AMD EPYC"), shared by generations
    whose vector units differ 2x in speed (family 23 model 1 is Zen 1, with half-width AVX2;
    model 49 is Zen 2): the speeds and costs recorded beside a run need this to compare.
    """
    fields = _cpuinfo(cpuinfo)
    parts = [f"{key.split()[-1]} {fields[key]}" for key in ("cpu family", "model", "stepping") if key in fields]
    return " ".join(parts) or None


def machine() -> dict[str, Any]:
    """Host, CPU (model, count, torch's vector code path), Python and the accelerator torch sees."""
    import torch

    info: dict[str, Any] = {
        "hostname": socket.gethostname(),
        "platform": platform.platform(),
        "cpu": cpu_model(),
        "cpu_identity": cpu_identity(),
        "cpu_capability": torch.backends.cpu.get_cpu_capability(),
        "cpus": os.cpu_count(),
        "python": sys.version.split()[0],
        "torch_threads": torch.get_num_threads(),
        "cuda": torch.cuda.get_device_name(0) if torch.cuda.is_available() else None,
        "mujoco_gl": os.environ.get("MUJOCO_GL"),
    }
    return info


def project_path(path: str | Path) -> str:
    """How a record names ``path``: never as an absolute local path (records get published).

    A bundled hyperparameter file is ``hyperparams/<protocol>/<algo>.yml`` whether the project
    runs from its checkout or from a wheel, and a plug-in's is ``<its package>/<protocol>/...``
    wherever it is installed; another file in the project is relative to it; any other file (a
    user's ``-conf``) is relative to the working directory.
    """
    from harness.algorithms import registry

    resolved = Path(path).resolve()
    packages = {spec.hyperparams for spec in registry.algorithms().values()}
    roots = [(registry.package_dir(p).resolve(), Path(*p.split("."))) for p in sorted(packages)]
    for root, prefix in (*roots, (REPO_ROOT, Path())):
        if resolved.is_relative_to(root):
            return (prefix / resolved.relative_to(root)).as_posix()
    try:
        return Path(os.path.relpath(resolved)).as_posix()
    except ValueError:
        # Windows: no relative path leads to another drive; the file name still says which file.
        return resolved.name


def now() -> str:
    """The current UTC time, ISO 8601."""
    return dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds")


def fsync_dir(path: Path) -> None:
    """Flush a directory entry (a rename or a new file) to disk."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` durably and atomically: after a crash, the old file or the new one."""
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    with tmp.open("wb") as handle:
        handle.write(data)
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(tmp, path)
    fsync_dir(path.parent)


def write_yaml(path: Path, data: Any) -> None:
    """Write plain YAML (no Python tags), durably and atomically (see :func:`atomic_write_bytes`)."""
    atomic_write_bytes(path, yaml.safe_dump(data, sort_keys=False, default_flow_style=False).encode())


def read_text(path: Path, named: str = "") -> str:
    """The text of a file a user names (a config, a record, a CSV), as UTF-8.

    :param named: how the message names the file (e.g. the flag that gave it); ``path`` by default.
    :raises ConfigError: one line when it is unreadable or not UTF-8 text (a binary file where
        text belongs).
    """
    named = named or str(path)
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"cannot read {named}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"cannot read {named}: not a UTF-8 text file ({exc.reason} at byte {exc.start})") from None


def read_yaml(path: Path, loader: type[yaml.SafeLoader] = yaml.SafeLoader) -> Any:
    """Read a YAML file with the safe loader, or with ``loader``, a subclass of it.

    :param loader: a :class:`yaml.SafeLoader` subclass that reads more (rl-zoo's tags, YAML 1.2
        floats) and still builds no arbitrary Python objects.
    :raises ConfigError: one line naming ``path`` when it is missing, unreadable or not valid YAML.
    """
    text = read_text(path)
    try:
        return yaml.load(text, Loader=loader)  # a SafeLoader (sub)class: no arbitrary Python objects
    except yaml.YAMLError as exc:
        raise ConfigError(f"cannot read {path}: {' '.join(str(exc).split())}") from None


def read_mapping(path: Path, *, missing_ok: bool = False) -> dict[str, Any]:
    """Read a YAML record that must hold a mapping (an empty file is ``{}``).

    :param missing_ok: return ``{}`` for a missing file instead of raising.
    :raises ConfigError: naming ``path`` when it is unreadable, invalid or not a mapping.
    """
    if missing_ok and not path.is_file():
        return {}
    data = read_yaml(path)
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path} does not hold a mapping")
    return data


class _ZooLoader(yaml.SafeLoader):
    """The safe loader plus rl-zoo's one tag: ``config.yml`` mappings written as tagged ``OrderedDict``."""


def _ordered_dict(loader: yaml.SafeLoader, node: yaml.Node) -> dict[str, Any]:
    # !!python/object/apply:collections.OrderedDict [[[key, value], ...]]: one argument, the pairs.
    if not isinstance(node, yaml.SequenceNode) or not node.value or not isinstance(node.value[0], yaml.SequenceNode):
        raise yaml.constructor.ConstructorError(None, None, "unexpected OrderedDict layout", node.start_mark)
    pairs = loader.construct_sequence(node.value[0], deep=True)
    return {str(k): v for k, v in pairs}


_ZooLoader.add_constructor("tag:yaml.org,2002:python/object/apply:collections.OrderedDict", _ordered_dict)


def read_zoo_yaml(path: Path) -> Any:
    """Read a file rl-zoo wrote (``config.yml``, ``env_kwargs.yml``): :func:`read_yaml` plus ``OrderedDict`` tags.

    rl-zoo dumps its hyperparameters with ``yaml.dump``, which tags ordered mappings; only that
    tag is accepted, every other Python tag is still refused.

    :raises ConfigError: as :func:`read_yaml`.
    """
    return read_yaml(path, _ZooLoader)


def read_zoo_config(path: Path) -> Any:
    """:func:`read_zoo_yaml`, with a ``config.yml`` written as a list of ``[key, value]`` pairs made a mapping."""
    data = read_zoo_yaml(path)
    if isinstance(data, list):  # rl-zoo writes config.yml as a list of [key, value] pairs
        data = {str(k): v for k, v in data}
    return data
