"""Where a sweep's runs execute: a local process pool, or Slurm job arrays through submitit.

Both start each run as its own process (``python -m harness.sweep worker ...``), so a run that
crashes, even with a segfault, takes nothing else down, and both stop runs with SIGTERM, which
the worker turns into "stop at the next safe point, keep the last checkpoint".
"""

from __future__ import annotations

import concurrent.futures
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import Any

from harness.cli.errors import check_int
from harness.sweeps.spec import RunSpec, SweepError
from harness.sweeps.state import CONSOLE

#: Seconds a stopping run gets to reach a safe point before it is killed.
STOP_GRACE_S = 120.0


def thread_env(threads: int, extra: dict[str, str] | None = None) -> dict[str, str]:
    """The environment of a worker process: every thread pool sized to ``threads``.

    OpenMP threads spinning on a core another run uses made runs several times slower here
    (README), so torch, OpenMP, MKL, OpenBLAS and llvmpipe all get the same count.
    """
    env = dict(os.environ)
    for name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS", "LP_NUM_THREADS"):
        env[name] = str(threads)
    env.update(extra or {})
    return env


def carry_niceness(pid: int) -> bool:
    """Give worker ``pid``'s new session the niceness of this process; return whether it was set.

    Linux's autogroup scheduling gives every session an equal share of the CPU whatever its
    processes' nice values, and each worker starts its own session (so a terminal's Ctrl-C
    reaches only the parent): ``nice python -m harness.sweep run ...`` would then not lower the
    runs against foreground work at all. Writing the inherited nice value into the session's
    ``/proc/<pid>/autogroup`` makes it count again. Nothing to do at nice 0, or where the kernel
    has no autogroup (no such file) or the worker sits in a cgroup of its own, as in containers (an
    empty file; the write is refused or ignored): nice values already count there.
    """
    nice = os.getpriority(os.PRIO_PROCESS, 0)
    if nice <= 0:
        return False
    try:
        Path(f"/proc/{pid}/autogroup").write_text(f"{nice}\n")
    except PermissionError as exc:
        print(f"sweep: could not lower worker {pid}'s session to nice {nice}: {exc}", file=sys.stderr)
        return False
    except OSError:
        # No such file: no autogroup in this kernel, or the worker has exited already. EINVAL: the
        # worker is in no autogroup (the root group's weight cannot be set); nice counts there.
        return False
    return True


def worker_command(sweep_file: Path, run: RunSpec, sweep_root: Path, threads: int, track: bool = False) -> list[str]:
    """The command line of one run's worker process (``track``: ``sweep run --track``)."""
    return [
        sys.executable,
        "-m",
        "harness.sweep",
        "worker",
        str(sweep_file),
        "--run",
        run.run_id,
        "--sweep-root",
        str(sweep_root),
        "--threads",
        str(threads),
        *(["--track"] if track else []),
    ]


def egl_environment() -> dict[str, str]:
    """Render on the job's GPU: EGL on the first device Slurm (``CUDA_VISIBLE_DEVICES``) gave it.

    ``MUJOCO_EGL_DEVICE_ID`` picks the EGL device; without it every run would render on GPU 0,
    whichever card the job was given.
    """
    visible = os.environ.get("CUDA_VISIBLE_DEVICES", "0").split(",")[0] or "0"
    return {"MUJOCO_GL": "egl", "MUJOCO_EGL_DEVICE_ID": visible}


@dataclass
class Launcher:
    """Starts worker processes and stops them on request (shared by both backends).

    :param sweep_file: the sweep file.
    :param sweep_root: the sweep folder.
    :param threads: threads per run.
    :param extra_env: variables added to every worker's environment.
    :param track: track every run with W&B (``sweep run --track``).
    """

    sweep_file: Path
    sweep_root: Path
    threads: int
    extra_env: dict[str, str] = field(default_factory=dict)
    track: bool = False
    stopping: bool = False
    _procs: dict[str, subprocess.Popen[bytes]] = field(default_factory=dict)
    _lock: threading.Lock = field(default_factory=threading.Lock)

    def run(self, run: RunSpec) -> int:
        """Train one run in a child process; return its exit code (-1: not started, stopping)."""
        folder = run.folder(self.sweep_root)
        folder.mkdir(parents=True, exist_ok=True)
        with self._lock:
            if self.stopping:
                return -1
            with (folder / CONSOLE).open("ab") as console:
                proc = subprocess.Popen(
                    worker_command(self.sweep_file, run, self.sweep_root, self.threads, self.track),
                    stdout=console,
                    stderr=subprocess.STDOUT,
                    stdin=subprocess.DEVNULL,
                    env=thread_env(self.threads, self.extra_env),
                    # Own session: a terminal's Ctrl-C reaches only the parent, which then
                    # stops every run the same way (SIGTERM).
                    start_new_session=True,
                )
            self._procs[run.run_id] = proc
        carry_niceness(proc.pid)
        code = proc.wait()
        with self._lock:
            self._procs.pop(run.run_id, None)
        return code

    def stop(self, sig: int = signal.SIGTERM) -> None:
        """Stop starting runs and send ``sig`` to every running one."""
        with self._lock:
            self.stopping = True
            procs = list(self._procs.values())
        for proc in procs:
            if proc.poll() is None:
                proc.send_signal(sig)

    def wait_stopped(self, timeout: float = STOP_GRACE_S) -> None:
        """Wait for stopped runs to exit; kill those still running after ``timeout``."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            with self._lock:
                if not any(p.poll() is None for p in self._procs.values()):
                    return
            time.sleep(0.2)
        self.stop(signal.SIGKILL)


def run_local(
    sweep_file: Path, sweep_root: Path, runs: Sequence[RunSpec], workers: int, threads: int, track: bool = False
) -> tuple[dict[str, int], int | None]:
    """Train ``runs`` with ``workers`` processes at a time.

    Ctrl-C (SIGINT) or SIGTERM stops every run at its next safe point (each checkpoints there
    and keeps it) and starts no more; a second one kills them at once.

    :return: each run's exit code, and the signal that stopped the sweep (``None``: none did).
    """
    launcher = Launcher(sweep_file, sweep_root, threads, track=track)
    signals: dict[str, int] = {"count": 0}

    def on_signal(signum: int, frame: FrameType | None) -> None:
        signals["count"] += 1
        signals.setdefault("first", signum)
        if signals["count"] == 1:
            print("stopping: every run stops at its next safe point (Ctrl-C again to kill them)", file=sys.stderr)
            launcher.stop()
        else:
            launcher.stop(signal.SIGKILL)

    # SIGHUP (a closed terminal or ssh connection) stops the sweep as SIGTERM does.
    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    codes: dict[str, int] = {}
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(launcher.run, run): run for run in runs}
            pending = set(futures)
            while pending:
                # A timeout, so the main thread returns to Python often enough to run signal handlers.
                done, pending = concurrent.futures.wait(pending, timeout=0.5)
                for future in done:
                    run = futures[future]
                    codes[run.run_id] = future.result()
                    print(f"{run.run_id}: {describe_exit(codes[run.run_id])}", flush=True)
        if launcher.stopping:
            launcher.wait_stopped()
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return codes, signals.get("first")


def describe_exit(code: int) -> str:
    """A worker's exit code in words."""
    return {
        0: "done",
        1: "failed (see its error.txt)",
        3: "stopped, resumable",
        4: "skipped: another worker holds it",
        -1: "not started",
    }.get(code, f"killed or crashed (exit {code}); resumable from its last checkpoint")


# --------------------------------------------------------------------------- Slurm


@dataclass(frozen=True)
class SlurmOptions:
    """Resources of each Slurm job (``sbatch`` options through submitit).

    :param partition: ``--partition``.
    :param time_min: ``--time`` in minutes.
    :param account: ``--account``.
    :param qos: ``--qos``.
    :param constraint: ``--constraint``.
    :param cpus_per_task: ``--cpus-per-task`` (default: runs per job x threads per run).
    :param mem_gb: ``--mem`` in GB.
    :param gpus_per_node: ``--gpus-per-node``.
    :param runs_per_job: runs one job trains side by side (sharing its GPU).
    :param array_parallelism: at most this many array tasks at once.
    """

    partition: str | None = None
    time_min: int = 240
    account: str | None = None
    qos: str | None = None
    constraint: str | None = None
    cpus_per_task: int | None = None
    mem_gb: int | None = None
    gpus_per_node: int = 0
    runs_per_job: int = 1
    array_parallelism: int = 256

    def __post_init__(self) -> None:
        """Check every count, so a bad flag is refused before anything is looked at or submitted."""
        for flag, value, minimum in (
            ("--time", self.time_min, 1),
            ("--cpus-per-job", self.cpus_per_task, 1),
            ("--mem-gb", self.mem_gb, 1),
            ("--gpus-per-job", self.gpus_per_node, 0),
            ("--runs-per-job", self.runs_per_job, 1),
            ("--array-parallelism", self.array_parallelism, 1),
        ):
            if value is not None:
                check_int(flag, value, minimum, SweepError)


def require_sbatch() -> None:
    """Refuse the Slurm backend where Slurm's commands are missing.

    :raises SweepError: when ``sbatch`` is not on PATH.
    """
    if shutil.which("sbatch") is None:
        raise SweepError("--backend slurm needs Slurm's sbatch on PATH, and it is not there; use --backend local")


def max_array_size() -> int:
    """The cluster's ``MaxArraySize`` (array indices run from 0 to it minus one); 1001 by default."""
    try:
        out = subprocess.run(
            ["scontrol", "show", "config"], capture_output=True, text=True, check=True, timeout=30
        ).stdout
    except (OSError, subprocess.SubprocessError):
        return 1001
    for line in out.splitlines():
        key, _, value = line.partition("=")
        if key.strip() == "MaxArraySize" and value.strip().isdigit():
            return int(value.strip())
    return 1001


class SweepJob:
    """One Slurm job's work: a few runs side by side, requeued on time limit or preemption.

    submitit calls :meth:`checkpoint` when the job receives its time-limit or preemption
    signal; the runs then stop at their next safe point (each keeps its last checkpoint) and
    the same job is requeued, where each run resumes.

    :param sweep_file: the sweep file.
    :param sweep_root: the sweep folder.
    :param threads: threads per run.
    :param gpu: whether the job has a GPU (then runs render with EGL on it).
    :param track: track every run with W&B (``sweep run --track``).
    """

    def __init__(self, sweep_file: str, sweep_root: str, threads: int, gpu: bool, track: bool = False) -> None:
        self.sweep_file = sweep_file
        self.sweep_root = sweep_root
        self.threads = threads
        self.gpu = gpu
        self.track = track
        self._launcher: Launcher | None = None

    def __getstate__(self) -> dict[str, Any]:
        # The launcher holds processes and a lock: a requeued job starts its own.
        return {k: v for k, v in self.__dict__.items() if k != "_launcher"}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._launcher = None

    def __call__(self, run_ids: list[str]) -> dict[str, int]:
        """Train ``run_ids`` side by side; return their exit codes."""
        from harness.sweeps.spec import load_sweep
        from harness.sweeps.worker import find_run

        sweep = load_sweep(self.sweep_file)
        runs = [find_run(sweep.runs, run_id) for run_id in run_ids]
        extra = egl_environment() if self.gpu else {}
        self._launcher = Launcher(Path(self.sweep_file), Path(self.sweep_root), self.threads, extra, self.track)
        with concurrent.futures.ThreadPoolExecutor(max_workers=len(runs)) as pool:
            codes = list(pool.map(self._launcher.run, runs))
        return dict(zip(run_ids, codes, strict=True))

    def checkpoint(self, run_ids: list[str]) -> Any:
        """Stop the runs at a safe point, then requeue this job (submitit's protocol)."""
        import submitit

        if self._launcher is not None:
            self._launcher.stop()
            self._launcher.wait_stopped(timeout=60.0)
        return submitit.helpers.DelayedSubmission(
            SweepJob(self.sweep_file, self.sweep_root, self.threads, self.gpu, self.track), run_ids
        )


def submit_slurm(
    sweep_file: Path,
    sweep_root: Path,
    runs: Sequence[RunSpec],
    threads: int,
    options: SlurmOptions,
    track: bool = False,
) -> list[Any]:
    """Submit ``runs`` as job arrays (``runs_per_job`` runs per task, arrays cut to MaxArraySize).

    Job scripts, stdout and stderr go to ``<sweep folder>/slurm/``.

    :return: the submitit jobs.
    """
    import submitit

    require_sbatch()
    k = options.runs_per_job
    chunks = [[r.run_id for r in runs[i : i + k]] for i in range(0, len(runs), k)]
    # "%j" is the job id, "<array id>_<index>" for array tasks (a one-task array is a plain job).
    executor = submitit.AutoExecutor(folder=str(sweep_root / "slurm" / "%j"), cluster="slurm")
    parameters: dict[str, Any] = {
        "name": f"sweep-{runs[0].sweep}" if runs else "sweep",
        "timeout_min": options.time_min,
        "cpus_per_task": options.cpus_per_task or k * threads,
        "slurm_array_parallelism": options.array_parallelism,
        "tasks_per_node": 1,
        "nodes": 1,
    }
    if options.gpus_per_node:
        parameters["gpus_per_node"] = options.gpus_per_node
    if options.mem_gb:
        parameters["mem_gb"] = options.mem_gb
    for key, value in (
        ("slurm_partition", options.partition),
        ("slurm_account", options.account),
        ("slurm_qos", options.qos),
        ("slurm_constraint", options.constraint),
    ):
        if value:
            parameters[key] = value
    executor.update_parameters(**parameters)
    job = SweepJob(str(sweep_file), str(sweep_root), threads, gpu=options.gpus_per_node > 0, track=track)
    limit = max(max_array_size() - 1, 1)
    jobs: list[Any] = []
    for start in range(0, len(chunks), limit):
        try:
            jobs += executor.map_array(job, chunks[start : start + limit])
        except (submitit.core.utils.FailedJobError, submitit.core.utils.FailedSubmissionError) as exc:
            lines = [line for line in str(exc).splitlines() if line.strip()] or ["no output"]
            raise SweepError(f"sbatch refused the sweep's jobs: {lines[-1].strip()}") from None
    # Which job trains which run (for scancel, and for reading a job's log).
    from harness.records.run_record import read_mapping, write_yaml

    index = sweep_root / "slurm" / "jobs.yml"
    known = read_mapping(index, missing_ok=True).get("runs", {})
    for chunk, submitted in zip(chunks, jobs, strict=True):
        for run_id in chunk:
            known[run_id] = str(submitted.job_id)
    write_yaml(index, {"runs": known})
    return jobs
