"""Measure training speed (agent steps/s) per protocol, observation kind (or task) and algorithm for ``sweep plan``.

Each measurement trains the protocol's real entry (networks, batch sizes, update cadence, env
settings) on reach_site(_features), or on a named task, and times the steady state: off-policy algorithms after
their warm-up (``learning_starts`` shortened to 200 steps), on-policy ones over whole
collect-and-update cycles with the rollout shortened to about 256 steps (collection and
update both scale with the rollout, so the rate does not). Writes the rows into
``harness/data/speeds.yml``, each with the task it trained and its entry's ``speed_digest`` (so
``sweep plan`` can say when an estimate comes from another task or entry), and a text report;
prints the table.

    python benchmarks/sweep_speeds.py --jobs 2                       # all rows, 2 side by side
    python benchmarks/sweep_speeds.py --only default/features/td3    # one row, on reach_site_features
    python benchmarks/sweep_speeds.py --only default/reach_duplo_features/ppo   # a task's own row

Run it on an otherwise idle machine: with ``--jobs 2`` and one thread each it measures what a
two-worker sweep gets on a 2-core machine.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import yaml

from harness.algorithms import registry
from harness.sweeps.plan import KIND_TASKS, row_sources

ROOT = Path(__file__).resolve().parent.parent
SPEEDS = ROOT / "harness" / "data" / "speeds.yml"


def _task_of(where: str) -> str:
    """The task a row trains: reach_site(_features) for a kind row, else the named task."""
    import wrappers

    return KIND_TASKS[where] if where in KIND_TASKS else wrappers.resolve_task(where).name


def _parse_key(key: str) -> tuple[str, str, str]:
    """``protocol/kind-or-task/algo``, checked, with a task given by any of its names made canonical."""
    import wrappers
    from harness.cli.errors import ConfigError, choice_error

    parts = key.split("/")
    if len(parts) != 3:
        raise ConfigError(f"--only takes protocol/kind-or-task/algo keys, got {key!r}")
    protocol, where, algo = parts
    if protocol not in ("default", "paper"):
        raise choice_error(f"the protocol of --only {key}", protocol, ("default", "paper"))
    registry.get(algo)  # an unknown algorithm is a one-line error with a "did you mean"
    task = _task_of(where)
    from harness.config.entries import resolve_hyperparams

    resolve_hyperparams(algo, wrappers.resolve_task(task), protocol)  # e.g. drqv2 on features
    return protocol, where if where in KIND_TASKS else task, algo


def rows(only: list[str] | None) -> list[tuple[str, str, str]]:
    """(protocol, kind or task, algo) to measure: ``only``'s keys, else every kind row."""
    if only:
        return [_parse_key(key) for key in only]
    out = []
    for protocol in ("default", "paper"):
        for kind in ("features", "pixels"):
            if protocol == "paper" and kind == "features":
                continue  # the paper protocol has pixel entries only
            for spec in registry.algorithms().values():
                algo = spec.name
                if not spec.takes("features" if kind == "features" else "vision"):
                    continue
                if protocol == "paper" and not spec.in_paper:
                    continue
                out.append((protocol, kind, algo))
    return out


def measure(protocol: str, where: str, algo: str, window_s: float) -> dict[str, Any]:
    """Train one entry briefly in this process; return its steady-state speed, task and entry digest.

    :param where: ``features`` or ``pixels`` (measured on reach_site), or a task name.
    """
    from stable_baselines3.common.callbacks import BaseCallback

    import wrappers
    from harness.config.entries import resolve_hyperparams
    from harness.run.resolved import resolve
    from harness.sweeps.spec import speed_digest
    from harness.train import build_experiment, parse_args

    task = _task_of(where)
    entry = resolve_hyperparams(algo, wrappers.resolve_task(task), protocol).hyperparams

    params = ["learning_starts:200"] if registry.get(algo).off_policy else []
    argv = ["--algo", algo, "--env", task, "--protocol", protocol, "-n", "1000000", "--seed", "0"]
    argv += [
        "--eval-freq",
        "-1",
        "--verbose",
        "0",
        "--num-threads",
        "1",
        "-f",
        str(Path("/tmp") / f"speeds-{os.getpid()}"),
    ]
    if not registry.get(algo).off_policy:
        n_envs = int(entry.get("n_envs", 1))
        steps = max(256 // n_envs, 16)
        params.append(f"n_steps:{steps}")
        if "batch_size" in entry:
            params.append(f"batch_size:{min(int(entry['batch_size']), steps * n_envs)}")
    argv += ["-params", *params]
    model, experiment = build_experiment(resolve(parse_args(argv)))  # --num-threads 1, seed 0

    class Timer(BaseCallback):
        """Time whole cycles after the warm-up; stop after ``window_s``."""

        def __init__(self) -> None:
            super().__init__()
            self.start: tuple[float, int] | None = None
            self.end: tuple[float, int] | None = None

        def _on_rollout_start(self) -> None:
            warm = (not registry.get(algo).off_policy and self.model._n_updates > 0) or self.num_timesteps >= 300
            if not warm:
                return
            now = (time.perf_counter(), self.num_timesteps)
            if self.start is None:
                self.start = now
            elif now[0] - self.start[0] >= window_s:
                self.end = now

        def _on_step(self) -> bool:
            return self.end is None

    timer = Timer()
    experiment.callbacks.append(timer)
    experiment.learn(model)
    if timer.start is None or timer.end is None:
        raise RuntimeError(f"{protocol}/{where}/{algo}: training ended before a {window_s:g} s steady-state window")
    seconds = timer.end[0] - timer.start[0]
    steps = timer.end[1] - timer.start[1]
    return {
        "protocol": protocol,
        "where": where,
        "algo": algo,
        "task": task,
        "digest": speed_digest(entry),
        "steps": steps,
        "seconds": round(seconds, 1),
        "steps_per_s": round(steps / seconds, 2),
    }


def run_child(key: str, window_s: float) -> dict[str, Any]:
    """One measurement in its own process (one thread), so two can run side by side."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "LP_NUM_THREADS": "1"}
    cmd = [sys.executable, __file__, "--child", key, "--window", str(window_s)]
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"{key} failed:\n{out.stderr[-3000:]}")
    result: dict[str, Any] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


def main() -> None:
    """Measure, then merge the rows into the speeds table and write the report."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--jobs", type=int, default=2, help="measurements side by side (one thread each)")
    p.add_argument("--window", type=float, default=40.0, help="seconds of steady state per measurement")
    p.add_argument("--only", nargs="+", help="protocol/kind/algo or protocol/task/algo keys")
    p.add_argument("--device", default="cpu")
    p.add_argument("--child", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.child:
        protocol, where, algo = args.child.split("/")
        print(json.dumps(measure(protocol, where, algo, args.window)))
        return
    from harness.records import run_record

    keys = ["/".join(r) for r in rows(args.only)]
    started = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(lambda k: run_child(k, args.window), keys))
    table = yaml.safe_load(SPEEDS.read_text())
    machine = run_record.machine()
    commit = run_record.git_state()["commit"]
    label = f"{machine['hostname']}: {machine['cpus']} CPUs, {machine['platform']}"
    label += f", {args.jobs} runs side by side x 1 thread"
    for r in results:
        table["speeds"].setdefault(args.device, {}).setdefault(r["protocol"], {}).setdefault(r["where"], {})
        table["speeds"][args.device][r["protocol"]][r["where"]][r["algo"]] = r["steps_per_s"]
    table.setdefault("sources", []).append(
        {
            "command": f"python benchmarks/sweep_speeds.py --jobs {args.jobs} --window {args.window}",
            "commit": commit,
            "date": run_record.now(),
            "device": args.device,
            "machine": label,
            "wall_time_s": round(time.time() - started),
            "rows": keys,
            "entries": {
                f"{r['protocol']}/{r['where']}/{r['algo']}": {"task": r["task"], "digest": r["digest"]} for r in results
            },
        }
    )
    table["machine"] = machine_summary(table, args.device)
    SPEEDS.write_text(SPEEDS.read_text().split("machine:")[0] + yaml.safe_dump(table, sort_keys=False))
    report = ROOT / "results" / "benchmarks" / f"sweep_speeds_{args.device}.txt"
    text = speeds_report(table, args.device)
    report.write_text(text)
    print(text, end="")


def machine_summary(table: dict[str, Any], device: str) -> str:
    """The ``machine`` line of the speeds table: where its rows were measured, and how many per setting."""
    counts: dict[str, int] = {}
    for source in row_sources(table, device).values():
        label = str(source.get("machine", "?"))
        counts[label] = counts.get(label, 0) + 1
    return f"{device}: " + "; ".join(f"{label} ({n} rows)" for label, n in counts.items())


def speeds_report(table: dict[str, Any], device: str) -> str:
    """Every row of the speeds table that ``sweep plan`` uses for ``device``, with the run that measured it."""
    sources = row_sources(table, device)
    width = max([12] + [len(kind) for kinds in table["speeds"].get(device, {}).values() for kind in kinds])
    lines = [
        "# Agent steps/s per protocol, observation kind (or task) and algorithm: every row of harness/data/speeds.yml",
        "# that `python -m harness.sweep plan` uses, and the measurement behind it (benchmarks/sweep_speeds.py).",
        "",
        f"{'protocol':<8} {'kind or task':<{width}} {'algo':<6} {'steps/s':>8}  measured by",
    ]
    for protocol, kinds in table["speeds"].get(device, {}).items():
        for kind, algos in kinds.items():
            for algo, speed in algos.items():
                source = sources.get(f"{protocol}/{kind}/{algo}", {})
                where = (
                    f"{source.get('command', '?')} at {str(source.get('commit', '?'))[:10]}, {source.get('date', '?')}"
                )
                where += f", {source.get('machine', '?')}"
                lines.append(f"{protocol:<8} {kind:<{width}} {algo:<6} {speed:>8}  {where}")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    from harness.cli.errors import run_cli

    sys.exit(run_cli(main))
