"""What a sweep's run folders say about each run: done, running, interrupted, failed or pending.

The files, all inside the run folder, all written atomically:

- ``sweep_run.yml``: the run's fingerprint (settings that must match to reuse the folder) and
  the ``harness.train`` command that trains the same run outside the sweep;
- ``lock``: held (``flock``) by the worker training the run; the kernel drops it when the
  worker dies, even by kill -9;
- ``progress.yml``: step count, speed and time of the last heartbeat;
- ``resume/``: the last checkpoint (see ``harness.run.resume``);
- ``error.txt``: the traceback of a failed attempt;
- ``done.yml``: the completion record, written last: a run with one is never trained again.

Status never asks Slurm: without accounting its job states are unknown, and the folders are
the truth anyway.
"""

from __future__ import annotations

import fcntl
import os
import socket
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from harness.records import run_record
from harness.run.resume import LATEST, RESUME_DIR
from harness.sweeps.spec import RunSpec, SweepError

DONE = "done.yml"
ERROR = "error.txt"
FINGERPRINT = "sweep_run.yml"
LOCK = "lock"
PROGRESS = "progress.yml"
CONSOLE = "console.log"
#: A heartbeat younger than this counts as running when the lock cannot tell (another node).
HEARTBEAT_STALE_S = 180.0


class RunLock:
    """An exclusive, non-blocking ``flock`` on ``<run>/lock``, held while a worker trains the run.

    :param folder: the run folder.
    """

    def __init__(self, folder: Path) -> None:
        self.path = folder / LOCK
        self._fd: int | None = None

    def acquire(self) -> bool:
        """Take the lock; ``False`` if another process holds it."""
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            return False
        self._fd = fd
        return True

    def release(self) -> None:
        """Drop the lock."""
        if self._fd is not None:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None


def is_locked(folder: Path) -> bool:
    """Whether a live process holds ``folder``'s run lock."""
    if not (folder / LOCK).exists():
        return False
    lock = RunLock(folder)
    if lock.acquire():
        lock.release()
        return False
    return True


@dataclass
class RunState:
    """One run's state as its folder tells it.

    :param spec: the run.
    :param folder: its folder.
    :param status: ``done``, ``running``, ``interrupted`` (has a checkpoint or progress),
        ``failed``, ``pending``, or ``foreign`` (a run folder this sweep did not make).
    :param steps: agent steps reached (last heartbeat or completion).
    :param steps_per_s: speed at the last heartbeat (running runs).
    :param eta_s: seconds left at that speed.
    :param detail: the error's last line (failed) or the checkpoint's step (interrupted).
    """

    spec: RunSpec
    folder: Path
    status: str
    steps: int = 0
    steps_per_s: float | None = None
    eta_s: float | None = None
    detail: str = ""

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready fields."""
        return {
            "run": self.spec.run_id,
            "algo": self.spec.algo,
            "task": self.spec.task,
            "seed": self.spec.seed,
            "status": self.status,
            "steps": self.steps,
            "budget": self.spec.n_timesteps,
            "steps_per_s": self.steps_per_s,
            "eta_s": self.eta_s,
            "detail": self.detail,
            "folder": str(self.folder),
        }


def last_error_line(folder: Path) -> str:
    """The last non-empty line of ``error.txt``."""
    lines = [line for line in (folder / ERROR).read_text().splitlines() if line.strip()]
    return lines[-1].strip() if lines else "failed"


def run_state(spec: RunSpec, sweep_root: Path) -> RunState:
    """Read one run's state from its folder."""
    folder = spec.folder(sweep_root)
    if (folder / DONE).is_file():
        done = run_record.read_mapping(folder / DONE, missing_ok=True)
        return RunState(spec, folder, "done", steps=int(done.get("num_timesteps", spec.n_timesteps)))
    progress = run_record.read_mapping(folder / PROGRESS, missing_ok=True)
    steps = int(progress.get("num_timesteps", 0))
    # On this host the lock tells; a run on another node (a Slurm job) only by its heartbeat.
    elsewhere = progress.get("host") not in (None, socket.gethostname())
    fresh = elsewhere and time.time() - float(progress.get("updated_at", 0.0)) < HEARTBEAT_STALE_S
    if folder.is_dir() and (is_locked(folder) or fresh):
        speed = progress.get("steps_per_s")
        eta = (spec.n_timesteps - steps) / speed if speed else None
        return RunState(spec, folder, "running", steps=steps, steps_per_s=speed, eta_s=eta)
    if (folder / ERROR).is_file():
        return RunState(spec, folder, "failed", steps=steps, detail=last_error_line(folder))
    pointer = run_record.read_mapping(folder / RESUME_DIR / LATEST, missing_ok=True)
    if pointer:
        return RunState(spec, folder, "interrupted", steps=steps, detail=f"resumes at step {pointer['num_timesteps']}")
    if steps:
        return RunState(spec, folder, "interrupted", steps=steps, detail="no checkpoint yet: restarts from step 0")
    if foreign := foreign_files(folder):
        # A run this sweep did not make (an rl-zoo folder of the same name, say): never pending,
        # which would read as "will be trained"; run refuses it (check_fingerprints).
        detail = f"not made by this sweep (no {FINGERPRINT}; holds {foreign[0]})"
        return RunState(spec, folder, "foreign", detail=detail)
    return RunState(spec, folder, "pending")


#: What the sweep writes into a run folder before its fingerprint: the supervisor's console log
#: (opened before the worker starts) and the worker's lock (taken before it checks the folder).
BEFORE_FINGERPRINT = (CONSOLE, LOCK)


def foreign_files(folder: Path) -> list[str]:
    """The entries of a run folder without ``sweep_run.yml`` that no sweep wrote, sorted.

    A sweep writes its fingerprint before anything of a run, so any other file in a folder
    without one (a finished ``harness.train`` or rl-zoo run of the same name, say) is someone
    else's: training there would replace its model and records and delete its checkpoints.
    """
    if not folder.is_dir() or (folder / FINGERPRINT).is_file():
        return []
    return sorted(p.name for p in folder.iterdir() if p.name not in BEFORE_FINGERPRINT)


def check_fingerprints(runs: list[RunSpec], sweep_root: Path) -> None:
    """Refuse a sweep folder whose existing runs were made with other settings, or not by a sweep.

    :raises SweepError: naming the first run and the keys that differ, or the first run folder
        that holds files but no ``sweep_run.yml`` (and some of those files).
    """
    for spec in runs:
        path = spec.folder(sweep_root) / FINGERPRINT
        if foreign := foreign_files(path.parent):
            shown = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
            raise SweepError(
                f"{path.parent} holds a run this sweep did not make (no {FINGERPRINT}; it holds {shown}); "
                "use another -f or --force-new for a new sweep folder, or move that run folder away"
            )
        if not path.is_file():
            continue
        made = run_record.read_mapping(path, missing_ok=True).get("fingerprint", {})
        wanted = spec.fingerprint()
        old, new = _without_defaults(spec.algo, made), _without_defaults(spec.algo, wanted)
        differ = sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))
        if differ:
            detail = _first_difference(old, new, differ[0], (made, wanted))
            raise SweepError(
                f"{path.parent} was made with other settings ({', '.join(differ)} differ{detail}); "
                "use --force-new for a new sweep folder, or remove that run folder to redo it"
            )


#: The harness's own keys (``harness.config.entries.HARNESS_KEYS``) and the values that mean "not set".
_HARNESS_UNSET: dict[str, tuple[Any, ...]] = {"n_envs": (1,), "normalize": (None, False), "normalize_kwargs": (None,)}


def _without_defaults(algo: str, fingerprint: dict[str, Any]) -> dict[str, Any]:
    """``fingerprint`` with the top-level hyperparameters that are at their defaults left out.

    A key set to its default is the same setting as the key left out, so a sweep file that pins
    the values an entry had (after the entry changed) still matches the runs made with it.
    """
    hyperparams = fingerprint.get("hyperparams")
    if not isinstance(hyperparams, dict):
        return fingerprint
    from harness.algorithms.classes import get_algo
    from harness.config.entries import constructor_defaults

    defaults = constructor_defaults(get_algo(algo))
    kept = {
        key: value
        for key, value in hyperparams.items()
        if not (key in defaults and value == defaults[key]) and value not in _HARNESS_UNSET.get(key, ())
    }
    return {**fingerprint, "hyperparams": kept}


def _first_difference(
    old: dict[str, Any], new: dict[str, Any], key: str, shown: tuple[dict[str, Any], dict[str, Any]]
) -> str:
    """Where ``key`` differs between ``old`` and ``new``, as ``": key.inner was a, now b"``.

    The values come from ``shown``, the fingerprints as written, so a default that ``old`` or
    ``new`` leaves out shows as its value.
    """
    a, b = old.get(key), new.get(key)
    shown_a, shown_b = shown[0].get(key), shown[1].get(key)
    if isinstance(a, dict) and isinstance(b, dict):
        inner = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
        if inner:
            first = inner[0]
            was = shown_a.get(first) if isinstance(shown_a, dict) else a.get(first)
            now = shown_b.get(first) if isinstance(shown_b, dict) else b.get(first)
            return f": {key}.{first} was {was!r}, now {now!r}"
    return f": was {shown_a!r}, now {shown_b!r}"


def new_sweep_root(log_folder: Path, name: str) -> Path:
    """The first free ``<name>-<k>`` folder (``--force-new``)."""
    k = 2
    while (log_folder / f"{name}-{k}").exists():
        k += 1
    return log_folder / f"{name}-{k}"


def require_folder_free(root: Path) -> None:
    """Refuse a sweep root that is a file."""
    if root.exists() and not root.is_dir():
        raise SweepError(f"{root} exists and is not a folder")
