"""``sweep collect``: a sweep's small files (records, config, monitor, evaluations) copied elsewhere.

What gets committed of a sweep: every finished run's files but its models, replay buffers,
checkpoints and live files, into a folder that holds nothing else or a copy of the same run.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

from harness.records import run_record
from harness.sweeps.spec import Sweep, SweepError
from harness.sweeps.state import DONE, FINGERPRINT, run_state

#: What ``collect`` leaves behind: models, replay buffers, checkpoints, locks, heartbeats, logs.
#: Not copied: models and buffers (large), live files, and W&B's local files (logs naming local
#: paths; `wandb sync` uploads them from the run folder).
LARGE_OR_LIVE = ("*.zip", "*.pkl", "resume", "lock", "progress.yml", "console.log", "wandb")


def run_identity(folder: Path) -> dict[str, Any]:
    """What names a sweep's run: the sweep, the run and its fingerprint (``sweep_run.yml``), or ``{}``.

    Not the whole file: its ``train_command`` names the log folder, which a moved sweep changes.
    """
    record = run_record.read_mapping(folder / FINGERPRINT, missing_ok=True)
    return {key: record[key] for key in ("sweep", "run", "fingerprint") if key in record}


def require_same_run(source: Path, destination: Path, to: str) -> None:
    """Refuse to collect ``source`` into a ``destination`` folder that holds another run.

    Copying over it would replace that run's records and keep its models (``collect`` copies
    none without ``--keep-models``): a folder whose files disagree. Missing, empty, or a copy of
    this same run (same ``sweep_run.yml`` identity; same ``done.yml`` once it has one) is fine.

    :raises SweepError: naming ``destination`` and what differs.
    """
    if not destination.exists():
        return
    if not destination.is_dir():
        raise SweepError(f"--to {to}: {destination} exists and is not a folder")
    if not any(destination.iterdir()):
        return
    theirs = run_identity(destination)
    if not theirs:
        why = f"no {FINGERPRINT}: not a run collected from a sweep"
    elif theirs != run_identity(source):
        why = f"its {FINGERPRINT} names another run or other settings than {source / FINGERPRINT}"
    elif (destination / DONE).is_file() and (destination / DONE).read_bytes() != (source / DONE).read_bytes():
        why = f"its {DONE} differs from {source / DONE}: another training of this run"
    else:
        return
    raise SweepError(f"--to {to}: {destination} holds another run ({why}); move it away or collect to another folder")


def collected(source: Path, destination: Path, keep_models: bool) -> bool:
    """Whether ``destination`` already holds this finished run (and, with ``keep_models``, its models)."""
    done = destination / "done.yml"
    if not done.is_file() or done.read_bytes() != (source / "done.yml").read_bytes():
        return False
    if run_identity(destination) != run_identity(source):
        return False  # the same done.yml under another run's sweep_run.yml: require_same_run says so
    # Models asked for after the records were collected: copy again.
    return not keep_models or all((destination / model.name).is_file() for model in source.glob("*.zip"))


def collect(
    sweep: Sweep, root: Path, target: Path, to: str, keep_models: bool, include_unfinished: bool
) -> tuple[int, int]:
    """Copy the small files of ``sweep``'s finished runs (and unfinished ones if asked) from ``root`` to ``target``.

    :param to: ``--to`` as given, for messages.
    :return: runs copied, and the unfinished runs among those included (copied now or before).
    :raises SweepError: before anything is copied, when ``target`` is inside ``root`` or a
        destination holds another run.
    """
    if target.resolve().is_relative_to(root.resolve()):
        # A copy inside the sweep folder would be read as more runs of it (a seed counted twice).
        raise SweepError(f"--to {to}: {target} is inside the sweep folder {root}; collect to a folder outside it")
    ignore = [p for p in LARGE_OR_LIVE if not (keep_models and p == "*.zip")]
    pending: list[tuple[Path, Path]] = []
    unfinished = 0
    for state in (run_state(r, root) for r in sweep.runs):
        if state.status != "done":
            # A run still training (or stopped) has records, monitor rows and evaluations so
            # far; its run.yml says so, and the report skips it until it is done.
            if not (include_unfinished and state.status in ("running", "interrupted")):
                continue
            unfinished += 1
        destination = state.spec.folder(target)
        if collected(state.folder, destination, keep_models):
            continue
        # Every destination is checked before anything is copied: a refusal changes nothing.
        require_same_run(state.folder, destination, to)
        pending.append((state.folder, destination))
    for source, destination in pending:
        shutil.copytree(source, destination, ignore=shutil.ignore_patterns(*ignore), dirs_exist_ok=True)
        for command in destination.glob("*/command.txt"):
            # Runs started before commands were recorded as "python ..." name the interpreter's path.
            words = command.read_text().split(" ")
            if words and Path(words[0]).is_absolute():
                command.write_text(" ".join(["python", *words[1:]]))
    return len(pending), unfinished
