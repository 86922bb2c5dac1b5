"""The Slurm backend against a live single-node Slurm cluster (tests/slurm_cluster.py).

Skipped where the cluster cannot start (not root, no slurm-wlm); with ``RMBENCH_REQUIRE_SLURM=1``
(set by ``.ci/run``) that is a failure instead.
"""

from __future__ import annotations

import os
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import yaml

from tests.slurm_cluster import SlurmUnavailableError, slurm_cluster
from tests.sweep_helpers import ROOT, assert_same_run, run_sweep, sweep_cmd

SMOKE = ROOT / "benchmarks" / "sweeps" / "smoke.yml"
# One cluster at a time: its daemons listen on Slurm's fixed ports, so under pytest-xdist every
# test of this module runs in one worker (make test passes --dist loadgroup).
pytestmark = pytest.mark.xdist_group("slurm")


@pytest.fixture(scope="module")
def cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """A running cluster for this module's tests."""
    try:
        with slurm_cluster(tmp_path_factory.mktemp("slurm")) as conf:
            yield conf
    except SlurmUnavailableError as exc:
        if os.environ.get("RMBENCH_REQUIRE_SLURM") == "1":
            pytest.fail(f"RMBENCH_REQUIRE_SLURM=1 but the test cluster cannot start: {exc}")
        pytest.skip(str(exc))


def _queue_empty() -> bool:
    return not subprocess.run(["squeue", "-h"], capture_output=True, text=True).stdout.strip()


def _pending_reason(job: str) -> str:
    out = subprocess.run(["squeue", "-h", "-j", job, "-t", "PENDING", "-o", "%r"], capture_output=True, text=True)
    return out.stdout.strip()


@pytest.mark.slow
def test_smoke_sweep_on_slurm_survives_scancel_and_matches_local_runs(cluster: Path, tmp_path: Path) -> None:
    logs, local = tmp_path / "slurm-logs", tmp_path / "local-logs"
    run_sweep("run", str(SMOKE), "-f", str(local), "--workers", "2")
    root = logs / "smoke"

    # Submit every run (one run per array task), then cancel the job of the first run seen
    # between its first checkpoint and its end.
    submit = run_sweep("run", str(SMOKE), "-f", str(logs), "--backend", "slurm", "--partition", "debug", "--time", "10")
    assert "submitted 4 Slurm array tasks" in submit.stdout
    jobs = yaml.safe_load((root / "slurm" / "jobs.yml").read_text())["runs"]
    cancelled = None
    deadline = time.time() + 300
    while cancelled is None:
        assert time.time() < deadline, "no run reached a checkpoint"
        for run_id, job in jobs.items():
            algo, task, seed = run_id.split("/")
            folder = root / algo / f"{task}_{int(seed) + 1}"
            if (folder / "resume" / "latest.yml").is_file() and not (folder / "done.yml").is_file():
                subprocess.run(["scancel", job], check=True)
                cancelled = (run_id, folder)
                break
        time.sleep(0.05)
    while not _queue_empty():
        assert time.time() < deadline + 300
        time.sleep(1)
    run_id, folder = cancelled
    status = run_sweep("status", str(SMOKE), "-f", str(logs)).stdout
    row = next(line for line in status.splitlines() if line.startswith(run_id))
    assert "interrupted" in row and "resumes at step" in row, status

    # Run the sweep again: only the cancelled run is submitted; it resumes from its checkpoint.
    again = run_sweep(
        "run", str(SMOKE), "-f", str(logs), "--backend", "slurm", "--partition", "debug", "--time", "10", "--wait"
    )
    assert "1 to train" in again.stdout and "submitted 1 Slurm array tasks" in again.stdout
    assert "4 done" in again.stdout, again.stdout
    segments = yaml.safe_load((folder / "segments.yml").read_text())["segments"]
    assert len(segments) == 2 and segments[1]["from_step"] > 0
    for other in root.glob("*/*_*"):
        if other.is_dir() and (other / "done.yml").is_file():
            task = other.name.rsplit("_", 1)[0]
            assert_same_run(local / "smoke" / other.parent.name / other.name, other, task)
    # Every job's stdout and stderr are in the sweep folder.
    assert list((root / "slurm").glob("*/*_log.out")) and list((root / "slurm").glob("*/*_log.err"))


def test_the_cluster_runs_only_its_own_daemons(cluster: Path) -> None:
    from tests.slurm_cluster import live_pids

    assert len(live_pids({"slurmctld"})) == 1 and len(live_pids({"slurmd"})) == 1


def test_slurm_dry_run_lists_runs_without_submitting(cluster: Path, tmp_path: Path) -> None:
    result = subprocess.run(
        sweep_cmd("run", str(SMOKE), "-f", str(tmp_path), "--backend", "slurm", "--dry-run"),
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert result.returncode == 0 and "would train" in result.stdout
    assert _queue_empty()


@pytest.mark.slow
def test_preempted_job_checkpoints_requeues_itself_and_resumes(cluster: Path, tmp_path: Path) -> None:
    # USR2 is what Slurm sends (through submitit's --signal) before a time limit or preemption.
    from tests.sweep_helpers import write_sweep

    sweep = write_sweep(
        tmp_path, algos=["sac"], seeds=[0], n_timesteps=1500, checkpoint_freq=200,
        eval={"freq": 500, "episodes": 1, "n_envs": 1},
    )  # fmt: skip
    logs, local = tmp_path / "slurm-logs", tmp_path / "local"
    run_sweep("run", str(sweep), "-f", str(local))
    run_sweep("run", str(sweep), "-f", str(logs), "--backend", "slurm", "--partition", "debug", "--time", "10")
    root = logs / "tiny"
    folder = root / "sac" / "reach_site_features_1"
    job = yaml.safe_load((root / "slurm" / "jobs.yml").read_text())["runs"]["sac/reach_site_features/0"]
    deadline = time.time() + 300
    while not (folder / "resume" / "latest.yml").is_file():
        assert time.time() < deadline and not (folder / "done.yml").is_file()
        time.sleep(0.05)
    subprocess.run(["scancel", "--signal=USR2", job], check=True)
    requeued = False
    while not (folder / "done.yml").is_file():
        assert time.time() < deadline + 300, "the requeued job did not finish the run"
        # Slurm holds a requeued job (pending, reason BeginTime) for the credential lifetime,
        # 10 s on the test cluster, then starts it again on its own.
        requeued = requeued or _pending_reason(job) == "BeginTime"
        time.sleep(0.2)
    assert requeued, "the job was never seen pending after its USR2"
    segments = yaml.safe_load((folder / "segments.yml").read_text())["segments"]
    assert len(segments) == 2 and segments[1]["from_step"] > 0
    logs_text = "".join(p.read_text() for p in (root / "slurm").glob("*/*_log.*"))
    assert "Caught signal SIGUSR2" in logs_text and "Calling checkpoint method" in logs_text
    assert_same_run(local / "tiny" / "sac" / "reach_site_features_1", folder, "reach_site_features")
    while not _queue_empty():  # the job ends just after the run's completion record
        assert time.time() < deadline + 400
        time.sleep(0.5)
