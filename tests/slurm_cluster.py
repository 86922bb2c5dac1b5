"""A real single-node Slurm cluster for tests (munged, slurmctld, slurmd on this machine).

Debian's ``slurm-wlm`` and ``munge`` (``.ci/run`` installs them), the daemons as root, a
minimal ``slurm.conf`` in a temporary folder named by ``SLURM_CONF``, no accounting daemon.
Everything it starts, it stops.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import time
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from pathlib import Path

MUNGE_KEY = Path("/etc/munge/munge.key")


class SlurmUnavailableError(RuntimeError):
    """This machine cannot run the test cluster (not root, or the packages are missing)."""


def _munge_works() -> bool:
    try:
        cred = subprocess.run(["munge", "-n"], capture_output=True, timeout=10, check=True).stdout
        result = subprocess.run(["unmunge"], input=cred, capture_output=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return False
    return result.returncode == 0


def _start_munge() -> int | None:
    """Start munged unless one already answers; return the pid this started (or None)."""
    if _munge_works():
        return None
    if not MUNGE_KEY.is_file():
        subprocess.run(["mungekey", "-c"], check=True, capture_output=True)
    for folder in (Path("/run/munge"), Path("/var/lib/munge"), Path("/var/log/munge")):
        folder.mkdir(parents=True, exist_ok=True)
        shutil.chown(folder, "munge", "munge")
    shutil.chown(MUNGE_KEY, "munge", "munge")
    subprocess.run(["su", "-s", "/bin/sh", "munge", "-c", "/usr/sbin/munged"], check=True, capture_output=True)
    deadline = time.time() + 20
    while not _munge_works():
        if time.time() > deadline:
            raise SlurmUnavailableError("munged did not start")
        time.sleep(0.2)
    pid_file = Path("/run/munge/munged.pid")
    return int(pid_file.read_text()) if pid_file.is_file() else None


def _memory_mb() -> int:
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal:"):
            return int(line.split()[1]) // 1024 - 2048
    return 4000


def _write_conf(folder: Path) -> Path:
    host = socket.gethostname().split(".")[0]
    for sub in ("state", "slurmd"):
        (folder / sub).mkdir(parents=True, exist_ok=True)
    conf = folder / "slurm.conf"
    conf.write_text(
        "\n".join(
            [
                "ClusterName=rmbenchtest",
                f"SlurmctldHost={host}",
                "AuthType=auth/munge",
                # A requeued job waits out its old credential's lifetime before it may start
                # again (default 120 s): 10 s is enough for a one-node cluster and keeps the
                # preemption test short without bypassing the hold.
                "AuthInfo=cred_expire=10",
                "ProctrackType=proctrack/linuxproc",
                "TaskPlugin=task/none",
                "SelectType=select/cons_tres",
                "SelectTypeParameters=CR_Core_Memory",
                f"SlurmctldPidFile={folder}/slurmctld.pid",
                f"SlurmdPidFile={folder}/slurmd.pid",
                f"SlurmdSpoolDir={folder}/slurmd",
                f"StateSaveLocation={folder}/state",
                "SlurmUser=root",
                "SlurmdUser=root",
                "ReturnToService=2",
                "SchedulerType=sched/backfill",
                # The tests wait on scheduling passes: run the main loop and backfill every
                # second (defaults 60 s and 30 s).
                "SchedulerParameters=sched_interval=1,bf_interval=1",
                "JobAcctGatherType=jobacct_gather/none",
                "AccountingStorageType=accounting_storage/none",
                "KillWait=30",
                f"SlurmctldLogFile={folder}/slurmctld.log",
                f"SlurmdLogFile={folder}/slurmd.log",
                f"NodeName={host} CPUs={os.cpu_count() or 1} RealMemory={_memory_mb()} State=UNKNOWN",
                f"PartitionName=debug Nodes={host} Default=YES MaxTime=INFINITE State=UP",
                "",
            ]
        )
    )
    return conf


def live_pids(names: set[str]) -> list[int]:
    """Pids of running (not zombie) processes whose command name is in ``names``."""
    pids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            text = stat.read_text()
        except OSError:
            continue
        name = text[text.index("(") + 1 : text.rindex(")")]
        state = text[text.rindex(")") + 2 :].split()[0]
        if name in names and state != "Z":
            pids.append(int(stat.parent.name))
    return pids


def _signal(pids: list[int], sig: int) -> None:
    for pid in pids:
        with suppress(ProcessLookupError):
            os.kill(pid, sig)


def _wait_gone(names: set[str], timeout: float) -> list[int]:
    deadline = time.time() + timeout
    while (left := live_pids(names)) and time.time() < deadline:
        time.sleep(0.2)
    return left


#: Everything the cluster's jobs and daemons run as (srun and submitit are the jobs' own steps).
CLUSTER_PROCESSES = {"slurmd", "slurmctld", "slurmscriptd", "slurmstepd", "srun"}


def _stop_cluster(folder: Path) -> None:
    """Cancel every job, wait for the queue to drain, then stop the daemons and their job steps."""
    subprocess.run(["scancel", "--full", "--user", "root"], capture_output=True)
    deadline = time.time() + 60
    while time.time() < deadline:
        queue = subprocess.run(["squeue", "-h"], capture_output=True, text=True)
        if queue.returncode != 0 or not queue.stdout.strip():
            break
        time.sleep(0.5)
    for pid_file in (folder / "slurmd.pid", folder / "slurmctld.pid"):
        text = pid_file.read_text().strip() if pid_file.is_file() else ""
        if text.isdigit():
            _signal([int(text)], signal.SIGTERM)
    _signal(_wait_gone({"slurmd", "slurmctld"}, 15), signal.SIGKILL)
    # Job steps whose daemons are gone would linger; this cluster was the only one (checked at start).
    _signal(live_pids(CLUSTER_PROCESSES), signal.SIGKILL)
    _wait_gone(CLUSTER_PROCESSES, 15)


@contextmanager
def slurm_cluster(folder: Path) -> Iterator[Path]:
    """Start munged (if needed), slurmctld and slurmd; yield the ``slurm.conf``; stop them.

    ``SLURM_CONF`` is set in this process's environment meanwhile, so ``sbatch``, ``squeue``
    and ``scancel`` (and submitit) talk to this cluster.

    :raises SlurmUnavailableError: when not root or Slurm/munge are not installed.
    """
    if os.geteuid() != 0:
        raise SlurmUnavailableError("the test cluster's daemons run as root")
    missing = [cmd for cmd in ("slurmctld", "slurmd", "munged", "sbatch") if shutil.which(cmd) is None]
    if missing:
        raise SlurmUnavailableError(f"missing {', '.join(missing)} (apt-get install slurm-wlm munge)")
    running = live_pids({"slurmctld", "slurmd", "slurmstepd"})
    if running:
        raise SlurmUnavailableError(f"Slurm processes already run here (pids {running}); stop them first")
    munged = _start_munge()
    conf = _write_conf(folder)
    previous = os.environ.get("SLURM_CONF")
    os.environ["SLURM_CONF"] = str(conf)
    try:
        subprocess.run(["slurmctld"], check=True, capture_output=True)
        subprocess.run(["slurmd"], check=True, capture_output=True)
        deadline = time.time() + 60
        while True:
            state = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True).stdout.strip()
            if state == "idle":
                break
            if time.time() > deadline:
                log = (folder / "slurmctld.log").read_text()[-2000:] if (folder / "slurmctld.log").exists() else ""
                raise SlurmUnavailableError(f"the node did not become idle (sinfo: {state!r}); slurmctld.log: {log}")
            time.sleep(0.5)
        yield conf
    finally:
        _stop_cluster(folder)
        if munged is not None:
            with suppress(ProcessLookupError):
                os.kill(munged, signal.SIGTERM)
        if previous is None:
            os.environ.pop("SLURM_CONF", None)
        else:
            os.environ["SLURM_CONF"] = previous
