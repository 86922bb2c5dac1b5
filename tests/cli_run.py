"""Run one of the project's commands as a user runs it: ``python -m MODULE ARGS`` in a fresh process.

The tests that need a whole process (exit codes, stderr without a traceback, a site folder on
``PYTHONPATH``, W&B's or the hub's offline variables) share these two helpers, so a failure always
shows the command's exit code and the tails of both streams.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Mapping
from pathlib import Path

from tests.sweep_helpers import ROOT


def run_module(
    module: str, *args: str, env: Mapping[str, str] | None = None, cwd: Path = ROOT, timeout: float = 600
) -> subprocess.CompletedProcess[str]:
    """Run ``python -m module args`` with this interpreter and return the finished process.

    :param env: the whole environment (default: this process's, with one OpenMP thread).
    :param cwd: the working folder (default: the project root).
    :param timeout: seconds before the process is killed and the test fails.
    """
    return subprocess.run(
        [sys.executable, "-m", module, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout,
        env=dict(env) if env is not None else {**os.environ, "OMP_NUM_THREADS": "1"},
    )  # fmt: skip


def module_output(
    module: str, *args: str, env: Mapping[str, str] | None = None, cwd: Path = ROOT, timeout: float = 600
) -> str:
    """Run ``python -m module args`` (as :func:`run_module`) and return its stdout; fail unless it exits 0."""
    proc = run_module(module, *args, env=env, cwd=cwd, timeout=timeout)
    if proc.returncode != 0:
        raise AssertionError(
            f"python -m {module} {' '.join(args)}: exit {proc.returncode}\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
        )
    return proc.stdout
