"""Train one run of a sweep: lock its folder, resume it from its last checkpoint, record the end.

A run trained here is the same computation as ``harness.train`` with the arguments in its
``sweep_run.yml`` (same seed, same envs, same updates); the sweep only adds checkpoints, which
consume no random numbers. SIGTERM, SIGINT and SIGUSR2 (Slurm's time limit through submitit)
stop the run at the next safe point, leaving its last checkpoint; exit codes: 0 done, 1 failed,
3 stopped (resumable), 4 another worker holds the run.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import sys
import threading
import time
import traceback
from pathlib import Path
from types import FrameType
from typing import Any

from harness.records import run_record
from harness.records.run_record import atomic_write_bytes, write_yaml
from harness.run import tracking
from harness.run.resume import (
    LATEST,
    RESUME_DIR,
    ResumeCallback,
    clean_stale_checkpoints,
    restore,
    restore_run_files,
    usable_checkpoint,
)
from harness.sweeps import early_stop
from harness.sweeps.spec import RunSpec, SweepError, load_sweep
from harness.sweeps.state import CONSOLE, DONE, ERROR, FINGERPRINT, LOCK, RunLock, check_fingerprints

EXIT_DONE, EXIT_FAILED, EXIT_STOPPED, EXIT_BUSY = 0, 1, 3, 4
#: Files a fresh start keeps (everything else in the folder is a leftover of an attempt that
#: died before its first checkpoint).
_KEEP_ON_FRESH_START = {LOCK, FINGERPRINT, CONSOLE, "segments.yml"}


def find_run(runs: list[RunSpec], run_id: str) -> RunSpec:
    """The run called ``run_id`` (``algo/task/seed``).

    :raises SweepError: naming the known runs' format when there is none.
    """
    for spec in runs:
        if spec.run_id == run_id:
            return spec
    raise SweepError(f"no run {run_id!r} in this sweep (runs are named algo/task/seed, e.g. {runs[0].run_id!r})")


def _write_fingerprint(folder: Path, spec: RunSpec, sweep_root: Path) -> None:
    if (folder / FINGERPRINT).is_file():
        return
    # The same run outside the sweep: harness.train into <log folder>/<algo>/<task>_<N>.
    command = ["python", "-m", "harness.train", *spec.flags(sweep_root, log_folder=sweep_root.parent).to_argv()]
    write_yaml(
        folder / FINGERPRINT,
        {
            "sweep": spec.sweep,
            "run": spec.run_id,
            "fingerprint": spec.fingerprint(),
            "train_command": " ".join(command),
        },
    )


def _fresh_start(folder: Path) -> None:
    for child in folder.iterdir():
        if child.name in _KEEP_ON_FRESH_START:
            continue
        if child.is_dir():
            shutil.rmtree(child)
        else:
            child.unlink()


def _append_segment(folder: Path, from_step: int) -> int:
    path = folder / "segments.yml"
    segments = run_record.read_mapping(path, missing_ok=True).get("segments", [])
    segments.append(
        {
            "started_at": run_record.now(),
            "from_step": from_step,
            "commit": run_record.git_state()["commit"],
            "host": socket.gethostname(),
            "pid": os.getpid(),
        }
    )
    write_yaml(path, {"segments": segments})
    return len(segments)


def train_run(spec: RunSpec, sweep_file: Path, sweep_root: Path, threads: int, track: bool = False) -> int:
    """Train (or resume) one run in its folder; return the exit code (see the module docstring)."""
    folder = spec.folder(sweep_root)
    folder.mkdir(parents=True, exist_ok=True)
    lock = RunLock(folder)
    if not lock.acquire():
        print(f"{spec.run_id}: another worker is training it", file=sys.stderr)
        return EXIT_BUSY
    try:
        if (folder / DONE).is_file():
            return EXIT_DONE
        check_fingerprints([spec], sweep_root)
        _write_fingerprint(folder, spec, sweep_root)
        try:
            return _train(spec, sweep_file, folder, sweep_root, threads, track)
        except Exception:
            text = traceback.format_exc()
            print(text, file=sys.stderr)
            atomic_write_bytes(folder / ERROR, text.encode())
            return EXIT_FAILED
    finally:
        lock.release()


def _train(spec: RunSpec, sweep_file: Path, folder: Path, sweep_root: Path, threads: int, track: bool) -> int:
    import wrappers  # noqa: F401  (MUJOCO_GL and import order, before dm_control)
    from harness.run.experiment import build_experiment

    if early_stop.requested():
        # Stopped while starting: nothing trained, nothing written; the last checkpoint stays.
        print(f"{spec.run_id}: stopped before training (resumable)", flush=True)
        return EXIT_STOPPED

    clean_stale_checkpoints(folder)
    # The newest checkpoint that verifies (the previous one when it is damaged); an error, never
    # a silent fresh start, when checkpoints exist and none verifies.
    found = usable_checkpoint(folder)
    checkpoint: Path | None = None
    state: dict[str, Any] | None = None
    if found is None:
        _fresh_start(folder)
        from_step = 0
    else:
        checkpoint, state = found
        from_step = int(state["num_timesteps"])
        restore_run_files(folder, state)
    # The run its sweep file resolved, handed on as it is (no command line in between); a
    # resumed run continues its W&B run: the id is kept in the run folder (harness.run.tracking).
    run = spec.train_run(
        sweep_root, threads, track, checkpoint / "model.zip" if checkpoint else None, from_step=from_step
    )
    (folder / ERROR).unlink(missing_ok=True)
    segment = _append_segment(folder, from_step)
    print(f"{spec.run_id}: segment {segment}, from step {from_step}, in {folder}", flush=True)

    resume_callback = ResumeCallback(folder, spec.checkpoint_freq, [])
    _install_stop_handlers(resume_callback)
    watch_parent(resume_callback)
    extra = {
        "n_timesteps": spec.n_timesteps,
        "sweep": {"name": spec.sweep, "file": run_record.project_path(sweep_file), "run": spec.run_id},
        "resumed_from_step": from_step or None,
        "segments": segment,
    }
    model, experiment = build_experiment(
        run, run_folder=str(folder), resuming=checkpoint is not None, extra_record=extra
    )
    code = EXIT_FAILED
    try:
        code = _run_segment(spec, folder, segment, model, experiment, resume_callback, state)
    finally:
        if experiment.tracked is not None:
            if code == EXIT_STOPPED:
                experiment.tracked.mark_preempting()  # W&B: resumable, not crashed
            tracking.finish(experiment.tracked, 0 if code in (EXIT_DONE, EXIT_STOPPED) else 1)
    return code


def _run_segment(
    spec: RunSpec,
    folder: Path,
    segment: int,
    model: Any,
    experiment: Any,
    resume_callback: ResumeCallback,
    state: dict[str, Any] | None,
) -> int:
    """Train the built model to its budget or a stop; write the records; return the exit code."""
    resume_callback.tracked = list(experiment.callbacks)
    if state is not None:
        restore(model, experiment.callbacks, resume_callback, state)
    experiment.callbacks.append(resume_callback)
    experiment.learn(model)
    stopped = resume_callback.stop_requested or experiment.interrupted
    if stopped and model.num_timesteps < spec.n_timesteps:
        # A stop that came after the last step is no stop: the run finishes below.
        experiment.write_run_record(status="interrupted")
        pointer = folder / RESUME_DIR / LATEST
        at = run_record.read_mapping(pointer).get("num_timesteps", 0) if pointer.is_file() else 0
        print(f"{spec.run_id}: stopped; resumes at step {at} (its last checkpoint)", flush=True)
        return EXIT_STOPPED
    experiment.save_trained_model(model)
    record = experiment.run_record("finished", model)
    record["wall_time_s"] = round(resume_callback.elapsed(), 1)
    write_yaml(Path(experiment.params_path) / "run.yml", record)
    write_yaml(
        folder / DONE,
        {
            "run": spec.run_id,
            "num_timesteps": int(model.num_timesteps),
            "wall_time_s": round(resume_callback.elapsed(), 1),
            "segments": segment,
            "finished_at": run_record.now(),
            "commit": record["git"]["commit"],
            "host": socket.gethostname(),
        },
    )
    # The completion record is on disk: the checkpoint is no longer needed (and is large).
    shutil.rmtree(folder / RESUME_DIR, ignore_errors=True)
    print(f"{spec.run_id}: done, {model.num_timesteps} steps in {resume_callback.elapsed():.0f} s", flush=True)
    return EXIT_DONE


def _install_stop_handlers(callback: ResumeCallback) -> None:
    def handler(signum: int, frame: FrameType | None) -> None:
        print(f"received signal {signum}: stopping at the next safe point", file=sys.stderr, flush=True)
        callback.request_stop()

    for sig in early_stop.STOP_SIGNALS:
        signal.signal(sig, handler)
    if early_stop.requested():
        callback.request_stop()  # a signal between the start-up check and these handlers


#: Seconds between two looks at the parent process.
PARENT_POLL_S = 1.0


def watch_parent(callback: ResumeCallback, poll_s: float = PARENT_POLL_S) -> threading.Thread:
    """Stop the run at its next safe point when the process that started it is gone.

    Workers run in their own POSIX session (so a terminal's Ctrl-C reaches the supervisor
    only, which stops them in order), so a supervisor killed with SIGKILL, or a closed ssh
    connection, would leave them training unsupervised: a second ``sweep run`` would then find
    them "running" and wait for nothing. When the parent dies the worker is re-parented, its
    ``os.getppid()`` changes, and it stops as if signalled; a later ``sweep run`` resumes it.
    """
    parent = os.getppid()

    def watch() -> None:
        while not callback.stop_requested:
            if os.getppid() != parent:
                print(f"parent process {parent} is gone: stopping at the next safe point", file=sys.stderr, flush=True)
                callback.request_stop()
                return
            time.sleep(poll_s)

    thread = threading.Thread(target=watch, name="watch-parent", daemon=True)
    thread.start()
    return thread


def worker_main(sweep_file: str, run_id: str, sweep_root: str, threads: int, track: bool = False) -> int:
    """``python -m harness.sweep worker``: train one run; return its exit code.

    :param track: track the run with W&B whatever the sweep file says (``sweep run --track``).
    """
    early_stop.install()  # harmless when python -m harness.sweep installed it already
    sweep = load_sweep(sweep_file)
    spec = find_run(sweep.runs, run_id)
    root = Path(sweep_root)
    started = time.time()
    code = train_run(spec, Path(sweep_file), root, threads, track)
    print(f"{run_id}: exit {code} after {time.time() - started:.0f} s", flush=True)
    return code
