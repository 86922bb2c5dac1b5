"""What a sweep costs before it is launched: the table of measured speeds and how a row is chosen.

``python -m harness.sweep plan`` prices each (algorithm, task) of a sweep at the speed measured
for that task, else for its observation kind (``harness/data/speeds.yml``, written by
``benchmarks/sweep_speeds.py``), and says how far that measurement is from the sweep's runs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from harness.config.values import load_yaml
from harness.sweeps.spec import SweepError

#: The bundled table of measured speeds.
SPEEDS_FILE = Path(__file__).resolve().parent.parent / "data" / "speeds.yml"


def load_speeds(path: Path) -> dict[str, Any]:
    """The measured-speeds table (see ``benchmarks/sweep_speeds.py``)."""
    data = load_yaml(path)
    if not isinstance(data, dict) or "speeds" not in data:
        raise SweepError(f"{path} is not a speeds table (no 'speeds' key)")
    return data


#: The task each observation kind's speed row is measured on (``benchmarks/sweep_speeds.py``).
KIND_TASKS = {"features": "reach_site_features", "pixels": "reach_site"}


def speed_row(rows: dict[str, Any], protocol: str, task: str, kind: str, algo: str) -> tuple[float | None, str]:
    """The speed measured for ``task`` itself, else for its observation kind, and that row's middle key."""
    by_protocol = rows.get(protocol) or {}
    for where in (task, kind):
        speed = (by_protocol.get(where) or {}).get(algo)
        if speed:
            return float(speed), where
    return None, ""


def row_sources(table: dict[str, Any], device: str) -> dict[str, dict[str, Any]]:
    """The measurement (a ``sources`` item) behind each row of ``device``, by row key.

    The last measurement of a row wins, as in the table's ``speeds``.
    """
    found: dict[str, dict[str, Any]] = {}
    for source in table.get("sources", []):
        if source.get("device") == device:
            for key in source.get("rows", []):
                found[key] = source
    return found


def measured_on(row: dict[str, Any], where: str, task: str, digests: set[str], bundled: str) -> tuple[str, bool]:
    """How far a measured row is from these runs, and whether measuring the bundled entry would help.

    :param row: the row's recorded ``task`` and ``digest`` (empty for rows measured before they were).
    :param where: the row's middle key: an observation kind or a task.
    :param digests: the runs' ``speed_digest``.
    :param bundled: the ``speed_digest`` of the protocol's bundled entry for ``task`` (what
        ``sweep_speeds.py`` trains): a row that matches it is as close as a measurement gets.
    """
    measured_task = row.get("task") or KIND_TASKS.get(where, where)
    if "digest" not in row:
        return f"{measured_task}, entry not recorded", True
    if measured_task == task and digests == {row["digest"]}:
        return "this task and entry", False
    if measured_task == task and row["digest"] == bundled:
        return "this task, bundled entry (this sweep's params differ)", False
    return f"{measured_task}, {'same' if digests == {row['digest']} else 'other'} entry", True
