"""Finished run folders: reading their logs and records, and grouping seeds into table cells."""

from __future__ import annotations

import csv
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from harness.algorithms import registry
from harness.cli.errors import ConfigError
from harness.records import run_record

#: The paper's seven algorithms in its column order (the columns of its table).
PAPER_ALGOS = tuple(spec.name for spec in registry.BUILTINS if spec.in_paper)


def algos_for(task: str) -> list[str]:
    """The registered algorithms that run on ``task`` (a canonical task name), in table order."""
    modality = "features" if task.endswith("_features") else "vision"
    return [name for name, spec in registry.algorithms().items() if spec.takes(modality)]


def display_name(algo: str) -> str:
    """How tables and figures name ``algo``.

    Its registry entry's display name, or the name upper-cased for runs of an algorithm that is
    not installed here.
    """
    spec = registry.known(algo)
    return spec.display if spec is not None else algo.upper()


@dataclass
class Run:
    """One finished run folder, reduced to what the report needs.

    :param folder: the run folder (``<log folder>/<algo>/<task>_<N>``).
    :param algo: algorithm.
    :param task: task name.
    :param seed: training seed.
    :param steps: agent steps trained (``num_timesteps``).
    :param returns: return of every training episode, in order of completion.
    :param episode_end: agent steps at the end of each training episode.
    :param eval_steps: agent steps of each evaluation.
    :param eval_returns: mean evaluation return at each evaluation.
    :param eval_episodes: each evaluation's episode returns (evaluations x episodes).
    :param record: the run's ``run.yml``.
    :param hyperparams: its resolved hyperparameters (``<task>/config.yml``) but the budget,
        which :data:`SETTING_KEYS` compares already; ``{}`` when the file is missing.
    """

    folder: Path
    algo: str
    task: str
    seed: int
    steps: int
    returns: np.ndarray
    episode_end: np.ndarray
    eval_steps: np.ndarray
    eval_returns: np.ndarray
    record: dict[str, Any] = field(default_factory=dict)
    eval_episodes: np.ndarray = field(default_factory=lambda: np.empty((0, 0)))
    hyperparams: dict[str, Any] = field(default_factory=dict)

    @property
    def action_repeat(self) -> int:
        """Control steps per agent step (from the run's env settings)."""
        return int((self.record.get("env") or {}).get("action_repeat") or 1)

    @property
    def control_end(self) -> np.ndarray:
        """Control steps (simulated time, 0.04 s each) at the end of each training episode."""
        return self.episode_end * self.action_repeat

    @property
    def mer(self) -> float:
        """Mean training-episode return over the whole run (the paper's per-seed MER)."""
        return float(np.mean(self.returns))

    def final_eval(self, budget: int | None = None, window: int = 1) -> float | None:
        """Mean evaluation return of the last ``window`` evaluations at or before ``budget`` steps.

        Each evaluation's return is already a mean over its episodes; a window of several averages
        those means, which smooths the episode-to-episode noise of one short evaluation.
        ``budget=None``: the run's own last evaluations. ``None`` when fewer than ``window``
        evaluations reached the budget.
        """
        done = self.eval_returns if budget is None else self.eval_returns[self.eval_steps <= budget]
        return float(done[-window:].mean()) if len(done) >= window else None


def read_monitor(folder: Path) -> tuple[np.ndarray, np.ndarray]:
    """Returns and end steps of the training episodes in ``folder``'s ``*.monitor.csv`` files.

    With several envs, episodes are ordered by wall time and their lengths summed, as
    Stable-Baselines3's ``results_plotter`` does.
    """
    rows: list[tuple[float, float, int]] = []
    for path in sorted(folder.glob("*.monitor.csv")):
        text = path.read_text(errors="replace")
        lines = text.splitlines()
        if lines and not text.endswith("\n"):
            lines = lines[:-1]  # a row still being written (a run in progress, or killed mid-write)
        for number, row in enumerate(csv.DictReader(lines[1:]), start=3):  # line 1: SB3's JSON header
            try:
                rows.append((float(row["t"]), float(row["r"]), int(row["l"])))
            except (KeyError, TypeError, ValueError):
                raise ConfigError(
                    f"{str(path)!r} line {number}: not a monitor row (r, l, t): {dict(row)!r}; "
                    "a damaged or foreign file"
                ) from None
    rows.sort(key=lambda r: r[0])
    returns = np.array([r[1] for r in rows], dtype=np.float64)
    ends = np.cumsum([r[2] for r in rows]).astype(np.int64)
    return returns, ends


def read_run(folder: Path, record: dict[str, Any] | None = None) -> Run | str:
    """The run in ``folder`` (rl-zoo layout), whatever its status, or why it cannot be read.

    :param record: its ``run.yml``, when the caller has read it already.
    """
    if record is None:
        record_path = next(folder.glob("*/run.yml"), None)
        if record_path is None or not any(folder.glob("*.monitor.csv")):
            return f"{folder}: not a run folder (no <task>/run.yml and monitor file)"
        record = run_record.read_mapping(record_path)
    returns, ends = read_monitor(folder)
    if len(returns) == 0:
        return f"{folder}: no finished training episode"
    eval_steps, eval_returns, eval_episodes = np.empty(0, np.int64), np.empty(0), np.empty((0, 0))
    if (folder / "evaluations.npz").is_file():
        data = np.load(folder / "evaluations.npz")
        eval_steps, eval_returns = data["timesteps"].astype(np.int64), data["results"].mean(axis=1)
        eval_episodes = np.asarray(data["results"])
    return Run(
        folder=folder,
        algo=str(record["algo"]),
        task=str(record["task"]),
        seed=int(record["seed"]),
        steps=int(record.get("num_timesteps", ends[-1])),
        returns=returns,
        episode_end=ends,
        eval_steps=eval_steps,
        eval_returns=eval_returns,
        record=record,
        eval_episodes=eval_episodes,
        hyperparams=_hyperparams(folder, str(record["task"])),
    )


def _hyperparams(folder: Path, task: str) -> dict[str, Any]:
    config = folder / task / "config.yml"
    data = run_record.read_zoo_config(config) if config.is_file() else {}
    return {str(k): v for k, v in data.items() if k != "n_timesteps"} if isinstance(data, dict) else {}


def hyperparams_differences(runs: Sequence[Run]) -> list[str]:
    """The hyperparameters whose values differ between ``runs``, as ``key (a | b)``; empty when alike."""
    keys = sorted({k for r in runs for k in r.hyperparams})
    out = []
    for key in keys:
        values = sorted({repr(r.hyperparams.get(key, "(unset)")) for r in runs})
        if len(values) > 1:
            out.append(f"{key} ({' | '.join(values)})")
    return out


def load_runs(root: Path) -> tuple[list[Run], list[str]]:
    """Every finished run under ``root`` (rl-zoo layout), and a note for every folder skipped."""
    runs: list[Run] = []
    skipped: list[str] = []
    for record_path in sorted(root.rglob("run.yml")):
        folder = record_path.parent.parent
        if not any(folder.glob("*.monitor.csv")):
            continue  # not a run folder (a hub export, say)
        record = run_record.read_mapping(record_path)
        if record.get("status") != "finished":
            skipped.append(f"{folder}: status {record.get('status')!r}")
            continue
        run = read_run(folder, record)
        if isinstance(run, str):
            skipped.append(run)
        else:
            runs.append(run)
    return runs, skipped


def algo_key(algo: str) -> tuple[int, str]:
    """Sort algorithms in the paper's order, others after them."""
    order = registry.names()
    return (order.index(algo) if algo in order else len(order), algo)


#: What must be equal for runs to be seeds of one cell (besides task and algorithm).
SETTING_KEYS = ("protocol", "observation", "frame_stack", "action_repeat", "render_quality", "budget")


def settings_of(run: Run) -> dict[str, Any]:
    """The settings that make two runs comparable: protocol, env wrappers, render quality, budget."""
    env = run.record.get("env") or {}
    return {
        "protocol": run.record.get("protocol"),
        "observation": env.get("observation"),
        "frame_stack": env.get("frame_stack"),
        "action_repeat": env.get("action_repeat"),
        "render_quality": env.get("render_quality", run.record.get("render_quality")),
        "budget": run.record.get("n_timesteps"),
    }


#: ``--duplicates`` policies: refuse two runs of one seed, or keep the newer and list the other.
DUPLICATE_POLICIES = ("error", "newest")


def _finished_at(run: Run) -> str:
    return str(run.record.get("finished_at") or run.record.get("started_at") or "")


def unique_runs(runs: Iterable[Run], policy: str = "error") -> tuple[list[Run], list[str]]:
    """The runs with no seed counted twice, and a note for every run left out.

    Two run folders with the same algorithm, task, seed and settings (:func:`settings_of`) are
    one seed, not two: a rerun (rl-zoo's ``task_1`` and ``task_2`` both seeded 0), a copy in a
    second folder, or the same folder reached through two ``-f``. Pooling both would narrow the
    interval with a seed that is not independent.

    :param policy: ``error`` (refuse, naming both folders) or ``newest`` (keep the run that
        finished last).
    :raises ConfigError: for duplicates under ``error``, or an unknown policy.
    """
    if policy not in DUPLICATE_POLICIES:
        from harness.cli.errors import choice_error

        raise choice_error("--duplicates", policy, DUPLICATE_POLICIES)
    by_key: dict[tuple[str, str, int, str], list[Run]] = defaultdict(list)
    seen: set[Path] = set()
    for run in runs:
        if run.folder.resolve() in seen:
            continue  # one folder reached through two -f: the same run, read once
        seen.add(run.folder.resolve())
        # Hyperparameters too: a rerun with others is another experiment, not a second copy.
        made = repr(sorted(settings_of(run).items())) + repr(sorted(run.hyperparams.items()))
        key = (run.algo, run.task, run.seed, made)
        by_key[key].append(run)
    kept: list[Run] = []
    notes: list[str] = []
    for (algo, task, seed, _), same in by_key.items():
        if len(same) > 1 and policy == "error":
            listed = " and ".join(str(r.folder) for r in same)
            raise ConfigError(
                f"{algo} on {task} seed {seed}: {len(same)} run folders with the same settings ({listed}) would count "
                "one seed twice; remove one, or pass --duplicates newest to keep the newer"
            )
        newest = max(same, key=_finished_at)
        kept.append(newest)
        notes += [
            f"duplicate of {newest.folder} ({algo} on {task} seed {seed}) left out: {r.folder}"
            for r in same
            if r is not newest
        ]
    return kept, notes


def row_task(row: str) -> str:
    """The task of a table row (a split row is ``task [key=value, ...]``)."""
    return row.split(" [", 1)[0]


def paper_task(task: str) -> str:
    """The paper task a task (or table row) of ours corresponds to (features variants share their base task)."""
    return row_task(task).removesuffix("_features")


def group(runs: Iterable[Run], refuse_mixed: bool = False) -> dict[str, dict[str, list[Run]]]:
    """Runs by table row, then algorithm, seeds sorted; unlike runs are never pooled.

    A row is a task. When the runs of one (task, algorithm) differ in any of
    :data:`SETTING_KEYS`, the task is split into one row per combination of the keys that
    differ, labelled ``task [key=value, ...]``, so a cell only pools runs made alike.

    :raises ConfigError: for a cell whose runs were trained with other hyperparameters (naming
        them); with ``refuse_mixed``, for the first cell whose runs differ in any setting.
    """
    by_task: dict[str, list[Run]] = defaultdict(list)
    for run in runs:
        by_task[run.task].append(run)
    table: dict[str, dict[str, list[Run]]] = defaultdict(lambda: defaultdict(list))
    for task, task_runs in by_task.items():
        cells: dict[str, list[Run]] = defaultdict(list)
        for run in task_runs:
            cells[run.algo].append(run)
        varying = [
            key
            for key in SETTING_KEYS
            if any(len({str(settings_of(r)[key]) for r in cell_runs}) > 1 for cell_runs in cells.values())
        ]
        for algo, cell_runs in cells.items():
            # Rows split by the env settings and the budget; seeds trained with other
            # hyperparameters are another experiment, which no row label could name shortly.
            differ = hyperparams_differences(cell_runs)
            if differ:
                raise ConfigError(
                    f"{task}/{algo}: its runs were trained with other hyperparameters, {'; '.join(differ[:3])}"
                    f"{' ...' if len(differ) > 3 else ''}; not pooled as seeds of one cell: report each "
                    "configuration from its own -f folder"
                )
        if varying and refuse_mixed:
            algo, cell_runs = next(
                (a, c) for a, c in cells.items() if len({str(settings_of(r)[varying[0]]) for r in c}) > 1
            )
            values = sorted({str(settings_of(r)[varying[0]]) for r in cell_runs})
            raise ConfigError(f"{task}/{algo}: runs differ in {varying[0]} ({', '.join(values)}); not pooled")
        for run in task_runs:
            settings = settings_of(run)
            row = task if not varying else f"{task} [" + ", ".join(f"{k}={settings[k]}" for k in varying) + "]"
            table[row][run.algo].append(run)
    for by_algo in table.values():
        for seeds in by_algo.values():
            seeds.sort(key=lambda r: r.seed)
    return {t: dict(sorted(a.items(), key=lambda kv: algo_key(kv[0]))) for t, a in sorted(table.items())}
