"""Run a benchmark grid as resumable runs: ``python -m harness.sweep run benchmarks/sweeps/smoke.yml``.

Subcommands:

- ``run SWEEP.yml``: train every run not yet done, on ``--workers`` local processes or as Slurm
  job arrays (``--backend slurm``); a stopped or killed run resumes from its last checkpoint,
  a finished one is never trained again, a failed one only with ``--retry-failed``;
- ``status SWEEP.yml``: one row per run (done / running with steps, speed and ETA /
  interrupted / failed with its error / pending) and totals; ``--json`` for machines;
- ``plan SWEEP.yml``: runs, agent and control steps, and the run-hours they cost at the
  speeds measured in ``harness/data/speeds.yml``;
- ``collect SWEEP.yml --to DIR``: copy the finished runs' small files (records, config, monitor,
  evaluations; no models or checkpoints) into ``DIR/<sweep name>/``, e.g. to commit them.

Run folders: ``<log folder>/<sweep name>/<algo>/<task>_<seed + 1>/`` (rl-zoo's layout), so
``harness.report -f <log folder>/<sweep name>`` and ``harness.evaluate`` read them directly.
Bad input is one line on stderr and exit code 2, before anything starts.
"""

from __future__ import annotations

import sys

if __name__ == "__main__" and sys.argv[1:2] == ["worker"]:
    # A worker records stop signals from its first instant: the imports below take seconds,
    # and a SIGTERM or Ctrl-C then must stop it cleanly, not kill it (harness.sweeps.early_stop).
    from harness.sweeps import early_stop

    early_stop.install()

import argparse
import json
import os
import time
import warnings
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from harness.cli.errors import check_int, check_output_folder, choice_error, run_cli
from harness.cli.flags import HelpFormatter, add_flags, flag, from_namespace
from harness.sweeps.collect import collect
from harness.sweeps.plan import KIND_TASKS, SPEEDS_FILE, load_speeds, measured_on, row_sources, speed_row
from harness.sweeps.spec import Sweep, SweepError, load_sweep, parse_only, select, speed_digest
from harness.sweeps.state import (
    RunState,
    check_fingerprints,
    new_sweep_root,
    require_folder_free,
    run_state,
)

#: The devices ``plan`` has speed rows for (``harness/data/speeds.yml``).
PLAN_DEVICES = ("cpu", "cuda")
_SLURM = "slurm backend"


@dataclass(frozen=True, kw_only=True)
class RunArgs:
    """``run``'s flags: each field is one flag.

    ``None``: the flag was not given (Slurm's default applies; ``cpus_per_job``: runs per job x threads).
    """

    sweep: str = flag(help="sweep file (benchmarks/sweeps/*.yml)")
    log_folder: str = flag("-f", "--log-folder", default="logs", help="root of sweep folders")
    backend: str = flag("--backend", default="local", choices=["local", "slurm"], help="where runs execute")
    workers: int = flag("--workers", default=1, help="local: runs at a time")
    threads_per_run: int = flag("--threads-per-run", default=1, help="torch/OpenMP threads of each run")
    track: bool = flag("--track", default=False, help="track every run with W&B (as the file's track: true)")
    only: list[str] | None = flag(
        "--only", default=None, action="append", help="run a subset: algo=td3,task=reach_site,seed=0"
    )
    retry_failed: bool = flag("--retry-failed", default=False, help="train failed runs again (from their checkpoint)")
    dry_run: bool = flag("--dry-run", default=False, help="print what would run, start nothing")
    force_new: bool = flag("--force-new", default=False, help="settings changed: start a new sweep folder <name>-<k>")
    partition: str | None = flag("--partition", default=None, group=_SLURM)
    time: int = flag("--time", default=240, group=_SLURM, help="job time limit, minutes (jobs requeue at the limit)")
    account: str | None = flag("--account", default=None, group=_SLURM)
    qos: str | None = flag("--qos", default=None, group=_SLURM)
    constraint: str | None = flag("--constraint", default=None, group=_SLURM)
    cpus_per_job: int | None = flag(
        "--cpus-per-job", default=None, group=_SLURM, help="default: runs per job x threads per run"
    )
    mem_gb: int | None = flag("--mem-gb", default=None, group=_SLURM)
    gpus_per_job: int = flag("--gpus-per-job", default=0, group=_SLURM)
    runs_per_job: int = flag("--runs-per-job", default=1, group=_SLURM, help="runs sharing one job (and its GPU)")
    array_parallelism: int = flag("--array-parallelism", default=256, group=_SLURM, help="array tasks running at once")
    wait: bool = flag("--wait", default=False, group=_SLURM, help="wait until every submitted run has ended")

    def __post_init__(self) -> None:
        """Check the counts before the sweep file is read."""
        for name, value in (
            ("--workers", self.workers),
            ("--threads-per-run", self.threads_per_run),
            ("--runs-per-job", self.runs_per_job),
        ):
            check_int(name, value, 1, SweepError)


@dataclass(frozen=True, kw_only=True)
class StatusArgs:
    """``status``'s flags: the sweep file, the log folder, and ``--json``."""

    sweep: str = flag()
    log_folder: str = flag("-f", "--log-folder", default="logs")
    json: bool = flag("--json", default=False, help="JSON on stdout")


@dataclass(frozen=True, kw_only=True)
class PlanArgs:
    """``plan``'s flags: the sweep file, the device whose speeds to use, and the speeds table."""

    sweep: str = flag()
    device: str = flag("--device", default="cpu", help=f"speed rows to use: {' or '.join(PLAN_DEVICES)}")
    speeds: str = flag("--speeds", default=str(SPEEDS_FILE), help="table of measured speeds")

    def __post_init__(self) -> None:
        """Check ``--device`` before the sweep file or the speeds table is read."""
        if self.device not in PLAN_DEVICES:
            raise choice_error("--device", self.device, PLAN_DEVICES, SweepError)


@dataclass(frozen=True, kw_only=True)
class CollectArgs:
    """``collect``'s flags: the sweep file, the log folder, the destination and what to copy."""

    sweep: str = flag()
    log_folder: str = flag("-f", "--log-folder", default="logs")
    to: str = flag("--to", help="destination log folder (the sweep folder is made inside it)")
    keep_models: bool = flag("--keep-models", default=False, help="also copy the final model zips")
    include_unfinished: bool = flag(
        "--include-unfinished",
        default=False,
        help="also copy the small files of runs still training or interrupted (their evaluations so far; "
        "the report skips them until they finish)",
    )

    def __post_init__(self) -> None:
        """Refuse a log folder that does not exist: a typo would copy nothing and say so quietly."""
        if not Path(self.log_folder).is_dir():
            raise SweepError(f"-f {self.log_folder!r} does not exist")


@dataclass(frozen=True, kw_only=True)
class WorkerArgs:
    """``worker``'s flags (internal): the sweep file, the run ``algo/task/seed``, the sweep folder, threads."""

    sweep: str = flag()
    run: str = flag("--run", help="algo/task/seed")
    sweep_root: str = flag("--sweep-root")
    threads: int = flag("--threads", default=1)
    track: bool = flag("--track", default=False)


def build_parser() -> argparse.ArgumentParser:
    """The CLI with its subcommands, each generated from its arguments dataclass."""
    p = argparse.ArgumentParser(
        prog="python -m harness.sweep",
        description=__doc__.splitlines()[0],
        formatter_class=HelpFormatter,
    )
    sub = p.add_subparsers(dest="command", required=True)
    for name, (cls, text, _) in SUBCOMMANDS.items():
        add_flags(sub.add_parser(name, help=text, formatter_class=HelpFormatter), cls)
    return p


def _format_duration(seconds: float | None) -> str:
    if seconds is None:
        return "-"
    seconds = int(seconds)
    return (
        f"{seconds // 3600}h{seconds % 3600 // 60:02d}m" if seconds >= 3600 else f"{seconds // 60}m{seconds % 60:02d}s"
    )


def _root(log_folder: str, sweep: Sweep) -> Path:
    root = Path(log_folder) / sweep.name
    require_folder_free(root)
    return root


def _check_before_workers(args: RunArgs, runs: list[Any]) -> None:
    """What the workers would each fail on, checked once here: W&B, and the device where they run."""
    if args.track or any(run.track is not None for run in runs):
        from harness.run import tracking

        tracking.require_wandb()  # one line now, not one failed run per worker
        tracking.check_mode()
    if args.backend == "local":
        # Here, where the workers will run; a Slurm job's node is checked by its worker.
        from harness.cli.devices import check_device

        for device in sorted({run.device for run in runs}):
            check_device(f"{args.sweep}: device", device)


def command_run(args: RunArgs) -> int:
    """``run``: validate everything, then train the runs that are not done."""
    from harness.sweeps import backends

    sweep = load_sweep(args.sweep)
    runs = select(sweep.runs, parse_only(args.only))
    _check_before_workers(args, runs)
    root = _root(args.log_folder, sweep)
    try:
        check_fingerprints(runs, root)
    except SweepError:
        if not args.force_new:
            raise
        root = new_sweep_root(Path(args.log_folder), sweep.name)
        print(f"settings differ from {Path(args.log_folder) / sweep.name}: new sweep folder {root}")
    options = None
    if args.backend == "slurm":
        # Every flag is checked now, even when nothing is left to submit.
        options = backends.SlurmOptions(
            partition=args.partition,
            time_min=args.time,
            account=args.account,
            qos=args.qos,
            constraint=args.constraint,
            cpus_per_task=args.cpus_per_job,
            mem_gb=args.mem_gb,
            gpus_per_node=args.gpus_per_job,
            runs_per_job=args.runs_per_job,
            array_parallelism=args.array_parallelism,
        )
        backends.require_sbatch()
    cores = os.cpu_count() or 1
    per_machine = args.workers if args.backend == "local" else args.runs_per_job
    if per_machine * args.threads_per_run > cores:
        warnings.warn(
            f"{per_machine} runs x {args.threads_per_run} threads > {cores} cores: runs will slow each other down",
            stacklevel=1,
        )
    # --dry-run too: "would train" into a folder no run can be written to promises what run refuses.
    check_output_folder("-f/--log-folder", root, SweepError)
    states = [run_state(r, root) for r in runs]
    todo = [
        s.spec for s in states if s.status in ("pending", "interrupted") or (args.retry_failed and s.status == "failed")
    ]
    counts = Counter(s.status for s in states)
    print(f"sweep {sweep.name}: {len(runs)} runs in {root} ({_counts_text(counts)}); {len(todo)} to train")
    if args.dry_run:
        for spec in todo:
            print(f"  would train {spec.run_id} ({spec.n_timesteps} steps) in {spec.folder(root)}")
        return 0
    if not todo:
        return 0
    sweep_file = Path(args.sweep)
    if args.backend == "local":
        codes, stop_signal = backends.run_local(sweep_file, root, todo, args.workers, args.threads_per_run, args.track)
        return _summary(codes, stop_signal)
    if options is None:
        raise SweepError("internal: the Slurm options were not built")
    jobs = backends.submit_slurm(sweep_file, root, todo, args.threads_per_run, options, args.track)
    print(
        f"submitted {len(jobs)} Slurm array tasks ({', '.join(sorted({str(j.job_id).split('_')[0] for j in jobs}))}); "
        f"job logs in {root / 'slurm'}; follow with: python -m harness.sweep status {args.sweep} -f {args.log_folder}"
    )
    if args.wait:
        return _wait_slurm(jobs, runs, root)
    return 0


def _wait_slurm(jobs: list[Any], runs: list[Any], root: Path) -> int:
    # Job states are unreliable without Slurm accounting (slurm-single-node.md); a job is over
    # when submitit finds its result file or Slurm no longer lists it.
    import subprocess

    ids = sorted({str(j.job_id).split("_")[0] for j in jobs})
    while True:
        listed = subprocess.run(
            ["squeue", "-h", "-o", "%i", "-j", ",".join(ids)], capture_output=True, text=True
        ).stdout
        if not listed.strip():
            break
        time.sleep(2)
    states = [run_state(r, root) for r in runs]
    print(f"slurm jobs ended: {_counts_text(Counter(s.status for s in states))}")
    return 0 if all(s.status == "done" for s in states) else 1


def _counts_text(counts: Counter[str]) -> str:
    order = ("done", "running", "interrupted", "failed", "pending", "foreign")
    return ", ".join(f"{counts[k]} {k}" for k in order if counts.get(k))


def _summary(codes: dict[str, int], stop_signal: int | None = None) -> int:
    """Print what this call did; return the exit code of ``sweep run``.

    0: every run done (or held by another worker); 1: a run failed or crashed; ``128 + N`` when
    signal N stopped the sweep cleanly (130 for Ctrl-C, 143 for SIGTERM), as shells report it.
    """
    from harness.sweeps.backends import describe_exit
    from harness.sweeps.worker import EXIT_BUSY, EXIT_DONE, EXIT_STOPPED

    words = Counter(describe_exit(c).split(" (")[0].split(":")[0] for c in codes.values())
    print("finished this call: " + ", ".join(f"{n} {w}" for w, n in sorted(words.items())))
    clean = (EXIT_DONE, EXIT_BUSY, EXIT_STOPPED, -1)
    if stop_signal is not None and all(c in clean for c in codes.values()):
        return 128 + stop_signal
    if any(c not in (EXIT_DONE, EXIT_BUSY) for c in codes.values()):
        return 1
    return 0


def command_status(args: StatusArgs) -> int:
    """``status``: a table (or JSON) of every run's state."""
    sweep = load_sweep(args.sweep)
    root = _root(args.log_folder, sweep)
    states = [run_state(r, root) for r in sweep.runs]
    counts = Counter(s.status for s in states)
    if args.json:
        out = {"sweep": sweep.name, "folder": str(root), "totals": dict(counts), "runs": [s.as_dict() for s in states]}
        print(json.dumps(out, indent=2))
        return 0
    # A mistyped -f would otherwise read as a sweep that has not started.
    started = "" if root.is_dir() else " (not started there: no such folder)"
    print(f"sweep {sweep.name} in {root}{started}")
    print(f"{'run':<44} {'status':<12} {'steps':>17} {'steps/s':>8} {'ETA':>8}  detail")
    for s in states:
        print(_status_row(s))
    done_steps = sum(min(s.steps, s.spec.n_timesteps) for s in states)
    total_steps = sum(s.spec.n_timesteps for s in states)
    share = 100 * done_steps / total_steps
    print(f"totals: {_counts_text(counts)}; {done_steps}/{total_steps} agent steps ({share:.1f}%)")
    print(f"logs: {root}/<algo>/<task>_<seed+1>/ (console.log, error.txt, run.yml)")
    # report's -f is one sweep's folder (sweep's -f is the root of sweep folders): spelled out.
    print(f"report: python -m harness.report -f {root} -o {root / 'report'}")
    return 0


def _status_row(s: RunState) -> str:
    # Three significant figures: a pixel run makes about one agent step a second, a state run hundreds.
    speed = f"{s.steps_per_s:.3g}" if s.steps_per_s else "-"
    steps = f"{s.steps}/{s.spec.n_timesteps}"
    return f"{s.spec.run_id:<44} {s.status:<12} {steps:>17} {speed:>8} {_format_duration(s.eta_s):>8}  {s.detail}"


def command_plan(args: PlanArgs) -> int:
    """``plan``: the sweep's size and its cost at measured speeds.

    Each (algorithm, task) uses the speed measured for that task, else the one measured for its
    observation kind (on reach_site); the last column says whether that measurement trained the
    same task and the same entry (``speed_digest``), since either can change the speed several-fold.
    """
    from harness.config.entries import resolve_hyperparams

    sweep = load_sweep(args.sweep)
    table = load_speeds(Path(args.speeds))
    rows = table["speeds"].get(args.device, {})
    sources = row_sources(table, args.device)
    print(f"sweep {sweep.name}: {len(sweep.runs)} runs; speeds: {Path(args.speeds).name}, {table.get('machine', '?')}")
    header = ("algo", "task", "runs", "agent steps", "control steps", "steps/s", "machine-hours", "measured on")
    width = max([len(header[1])] + [len(r.task) for r in sweep.runs])
    print(
        f"{header[0]:<7} {header[1]:<{width}} {header[2]:>5} {header[3]:>13} {header[4]:>14} {header[5]:>9} "
        f"{header[6]:>14}  {header[7]}"
    )
    groups: dict[tuple[str, str, str], list[Any]] = {}
    for run in sweep.runs:
        groups.setdefault((run.protocol, run.algo, run.task), []).append(run)
    total_hours, unmeasured, to_measure = 0.0, [], []
    for (protocol, algo, task), runs in groups.items():
        kind = "features" if runs[0].observation == "features" else "pixels"
        # A task that is its kind's measuring task is measured as the kind row, which serves every task.
        key = f"{protocol}/{kind if KIND_TASKS[kind] == task else task}/{algo}"
        agent = sum(r.n_timesteps for r in runs)
        control = sum(r.n_timesteps * r.action_repeat for r in runs)
        speed, where = speed_row(rows, protocol, task, kind, algo)
        if speed:
            hours = agent / speed / 3600
            total_hours += hours
            cost = f"{hours:.1f}"
            bundled = speed_digest(resolve_hyperparams(algo, runs[0].resolved.task, protocol).hyperparams)
            digests = {speed_digest(r.hyperparams) for r in runs}
            row_key = f"{protocol}/{where}/{algo}"
            # What the row trained (task, digest); rows measured before that was recorded have none.
            row = (sources.get(row_key, {}).get("entries") or {}).get(row_key) or {}
            measured, measure_again = measured_on(row, where, task, digests, bundled)
            if measure_again:
                to_measure.append(key)
        else:
            cost, measured = "not measured", "-"
            unmeasured.append(f"{algo}/{kind}")
            to_measure.append(key)
        shown = f"{speed:g}" if speed else "-"
        print(f"{algo:<7} {task:<{width}} {len(runs):>5} {agent:>13} {control:>14} {shown:>9} {cost:>14}  {measured}")
    if len(unmeasured) == len(groups):
        print(f"total: not measured: no {args.device} speed for these runs in {Path(args.speeds).name} yet")
    else:
        slots = max(int(table.get("slots", 1)), 1)
        line = f"total: {total_hours:.1f} run-hours at these speeds"
        line += f" = {total_hours / slots:.1f} hours on {slots} slots like the measured ones"
        if unmeasured:
            line += f" (plus {', '.join(sorted(set(unmeasured)))}: not measured on {args.device})"
        print(line)
    if to_measure:
        # sweep_speeds.py trains the bundled entry; a sweep's own params are not measured.
        device = "" if args.device == "cpu" else f" --device {args.device}"
        print(
            "measured for another task or entry, or not at all: the estimate can be off several-fold; "
            f"measure the bundled entries with: python benchmarks/sweep_speeds.py{device} --only "
            + " ".join(dict.fromkeys(to_measure))
        )
    return 0


def command_collect(args: CollectArgs) -> int:
    """``collect``: copy every finished run's records, config, monitor and evaluations."""
    sweep = load_sweep(args.sweep)
    target = Path(args.to) / sweep.name
    copied, unfinished = collect(
        sweep, _root(args.log_folder, sweep), target, args.to, args.keep_models, args.include_unfinished
    )
    print(
        f"copied {copied - unfinished} finished runs"
        + (f" and {unfinished} unfinished" if unfinished else "")
        + f" to {target}"
    )
    return 0


def command_worker(args: WorkerArgs) -> int:
    """``worker`` (internal): train one run of a sweep, as the runner's backends start it."""
    from harness.sweeps.worker import worker_main

    return worker_main(args.sweep, args.run, args.sweep_root, args.threads, args.track)


#: The subcommands: their arguments dataclass, one-line help and the function that runs them.
SUBCOMMANDS: dict[str, tuple[type[Any], str, Callable[[Any], int]]] = {
    "run": (RunArgs, "train every run that is not done", command_run),
    "status": (StatusArgs, "what each run of a sweep is doing", command_status),
    "plan": (PlanArgs, "what a sweep costs before launching it", command_plan),
    "collect": (CollectArgs, "copy finished runs' small files (no models or checkpoints) elsewhere", command_collect),
    "worker": (WorkerArgs, "(internal) train one run of a sweep", command_worker),
}


def main(argv: list[str] | None = None) -> int:
    """Entry point; exit code 2 with one line on bad input."""
    namespace = build_parser().parse_args(argv)
    # One typed arguments object per subcommand (its checks run as it is built); "command"
    # names the subcommand, it is no flag.
    cls, _, handler = SUBCOMMANDS[namespace.command]
    if namespace.command == "worker":
        # The worker reports its run's failure in the run's own files, not as a CLI error line.
        return handler(from_namespace(cls, namespace, exclude=["command"]))
    result: dict[str, int] = {}

    def body() -> None:
        result["code"] = handler(from_namespace(cls, namespace, exclude=["command"]))

    code = run_cli(body)
    return code if code else result.get("code", 0)


if __name__ == "__main__":
    sys.exit(main())
