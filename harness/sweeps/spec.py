"""Sweep files: a grid of runs (algorithms x tasks x seeds) with one budget and one set of settings.

A sweep file is checked like a hyperparameter file: an unknown key gets a "did you mean", a
wrong type or range is one line naming it, and every run's hyperparameters are resolved and
validated (``harness.config.entries``) before anything starts. Format::

    name: cpu_features            # the sweep folder: <log folder>/<name>/
    protocol: default             # default | paper (the bundled hyperparameter set)
    algos: [td3, sac]
    tasks: [reach_site_features]
    seeds: [0, 1, 2]
    n_timesteps: 100000           # agent steps: an int, "protocol" (each entry's own), or {algo: ...}
    env_kwargs: {}                # merged over each entry's env_kwargs
    params: {}                    # hyperparameter overrides for every algorithm
    algo_params: {td3: {}}        # ... and per algorithm, on top
    eval: {freq: 10000, episodes: 10, n_envs: 1}
    checkpoint_freq: 10000        # agent steps between resumable checkpoints
    device: auto
    tensorboard: false            # TensorBoard events in each run folder (<run>/tensorboard/)
    track: false                  # W&B: true, or {project: P, entity: E, tags: [t]}; group = name

Run ``(algo, task, seed)`` lives in ``<log folder>/<name>/<algo>/<task>_<seed + 1>/``: rl-zoo's
layout, so ``--exp-id`` of seed ``s`` is ``s + 1``.
"""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import wrappers
from harness.algorithms import registry
from harness.cli.errors import ConfigError, check_int, choice_error
from harness.config.entries import PROTOCOLS, ResolvedHyperparams, resolve_hyperparams
from harness.config.values import load_yaml
from harness.run import tracking
from harness.run.resolved import MAX_SEED, ResolvedRun, TrainArgs, from_hyperparams

#: Keys of a sweep file and what they hold.
KEYS = {
    "name": "the sweep's folder name",
    "description": "free text",
    "protocol": "default or paper",
    "algos": "list of algorithms",
    "tasks": "list of tasks",
    "seeds": "list of integer seeds >= 0",
    "n_timesteps": "an int, 'protocol', or a mapping algo -> int/'protocol'",
    "env_kwargs": "env options merged over each entry's",
    "params": "hyperparameter overrides for all algorithms",
    "algo_params": "mapping algo -> hyperparameter overrides",
    "eval": "mapping with freq, episodes, n_envs",
    "checkpoint_freq": "agent steps between checkpoints",
    "device": "torch device (auto, cpu, cuda)",
    "tensorboard": "true: TensorBoard events in each run folder",
    "track": "W&B tracking: true or a mapping with project, entity, tags",
}
TRACK_KEYS = ("project", "entity", "tags")
EVAL_KEYS = ("freq", "episodes", "n_envs")
REQUIRED = ("name", "algos", "tasks", "seeds")
DEFAULT_EVAL = {"freq": 25000, "episodes": 5, "n_envs": 1}
DEFAULT_CHECKPOINT_FREQ = 10000
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


class SweepError(ConfigError):
    """A sweep file, sweep folder or sweep command-line value is invalid."""


def _where(path: Path, key: str) -> str:
    return f"{path.name}: {key}"


def _check_int(path: Path, key: str, value: Any, minimum: int) -> int:
    return check_int(_where(path, key), value, minimum, SweepError)


def _check_list(path: Path, key: str, value: Any) -> list[Any]:
    if not isinstance(value, list) or not value:
        raise SweepError(f"{_where(path, key)} must be a non-empty list, got {value!r}")
    return value


def _check_mapping(path: Path, key: str, value: Any) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise SweepError(f"{_where(path, key)} must be a mapping, got {value!r}")
    return value


def _no_duplicates(path: Path, key: str, values: list[Any]) -> None:
    seen: set[Any] = set()
    for value in values:
        if value in seen:
            raise SweepError(f"{_where(path, key)} lists {value!r} twice")
        seen.add(value)


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep, fully resolved.

    :param sweep: the sweep's name.
    :param algo: algorithm.
    :param task: canonical task name.
    :param seed: training seed.
    :param protocol: hyperparameter set.
    :param n_timesteps: budget in agent steps.
    :param action_repeat: control steps per agent step (for ``plan``).
    :param observation: ``pixels``, ``pixels_proprio`` or ``features``.
    :param resolved: the resolved, validated entry (budget included) and its env settings: the
        worker trains from it (:meth:`train_run`), without reading or checking it again.
    :param overrides: the sweep's ``params``/``algo_params`` for this run (``-params``).
    :param env_kwargs: the sweep's ``env_kwargs`` (``--env-kwargs``).
    :param eval: evaluation settings.
    :param checkpoint_freq: agent steps between checkpoints.
    :param device: torch device.
    :param tensorboard: whether the run writes TensorBoard events (``<run>/tensorboard/``).
    :param track: W&B settings (``project``, ``entity``, ``tags``), or None: not tracked.
        Neither changes what a run computes, so neither is in its fingerprint.
    """

    sweep: str
    algo: str
    task: str
    seed: int
    protocol: str
    n_timesteps: int
    action_repeat: int
    observation: str
    resolved: ResolvedHyperparams = field(hash=False, compare=False, repr=False)
    overrides: dict[str, Any] = field(hash=False, compare=False)
    env_kwargs: dict[str, Any] = field(hash=False, compare=False)
    eval: dict[str, int] = field(hash=False, compare=False)
    checkpoint_freq: int = DEFAULT_CHECKPOINT_FREQ
    device: str = "auto"
    tensorboard: bool = False
    track: dict[str, Any] | None = field(default=None, hash=False, compare=False)

    @property
    def hyperparams(self) -> dict[str, Any]:
        """The resolved entry (budget included)."""
        return self.resolved.hyperparams

    @property
    def run_id(self) -> str:
        """``algo/task/seed`` (how the CLI names a run)."""
        return f"{self.algo}/{self.task}/{self.seed}"

    def folder(self, sweep_root: Path) -> Path:
        """The run folder under a sweep folder: ``<algo>/<task>_<seed + 1>`` (rl-zoo's layout)."""
        return sweep_root / self.algo / f"{self.task}_{self.seed + 1}"

    def fingerprint(self) -> dict[str, Any]:
        """What must match for an existing run folder to count as this run (``sweep_run.yml``)."""
        return {
            "algo": self.algo,
            "task": self.task,
            "seed": self.seed,
            "protocol": self.protocol,
            "n_timesteps": self.n_timesteps,
            "hyperparams": _plain(self.hyperparams),
            "eval": dict(self.eval),
            "device": self.device,
        }

    def flags(
        self,
        sweep_root: Path,
        *,
        log_folder: Path | None = None,
        num_threads: int = 0,
        track_all: bool = False,
        continue_from: Path | None = None,
        from_step: int = 0,
    ) -> TrainArgs:
        """The ``harness.train`` flags of this run (the same numbers, inside the sweep or outside it).

        :param sweep_root: the sweep folder (TensorBoard events go to ``<run>/tensorboard``).
        :param log_folder: ``-f`` (default: the sweep folder).
        :param num_threads: ``--num-threads``.
        :param track_all: track it even when the sweep file does not (``sweep run --track``).
        :param continue_from: the checkpoint's model to continue (``-i``) ...
        :param from_step: ... at this step, for the steps left (``-n``).
        """
        track = self._track(track_all)
        tensorboard = self.tensorboard or track is not None
        return TrainArgs(
            algo=self.algo,
            env=self.task,
            protocol=self.protocol,
            seed=self.seed,
            n_timesteps=self.n_timesteps - from_step,
            eval_freq=self.eval["freq"],
            eval_episodes=self.eval["episodes"],
            n_eval_envs=self.eval["n_envs"],
            device=self.device,
            log_folder=str(log_folder or sweep_root),
            num_threads=num_threads,
            hyperparams=[f"{k}:{json.dumps(v)}" for k, v in self.overrides.items()] or None,
            env_kwargs=[f"{k}:{json.dumps(v)}" for k, v in self.env_kwargs.items()] or None,
            trained_agent=str(continue_from) if continue_from else "",
            tensorboard_log=str(self.folder(sweep_root) / "tensorboard") if tensorboard else "",
            track=track is not None,
            wandb_group=self.sweep if track is not None else None,
            wandb_project_name=str((track or {}).get("project", tracking.DEFAULT_PROJECT)),
            wandb_entity=(track or {}).get("entity") or None,
            wandb_tags=[str(t) for t in (track or {}).get("tags", [])],
        )

    def train_run(
        self,
        sweep_root: Path,
        num_threads: int,
        track_all: bool = False,
        continue_from: Path | None = None,
        from_step: int = 0,
    ) -> ResolvedRun:
        """This run resolved, from the entry its sweep file resolved (nothing read or checked again).

        The same run as ``harness.train`` with :meth:`flags` (``tests/harness/run/test_resolved.py``).
        """
        flags = self.flags(
            sweep_root, num_threads=num_threads, track_all=track_all, continue_from=continue_from, from_step=from_step
        )
        return from_hyperparams(flags, self.resolved)

    def _track(self, track_all: bool) -> dict[str, Any] | None:
        return self.track if self.track is not None or not track_all else {}


def _plain(value: Any) -> Any:
    # YAML round trip of the resolved entry: tuples become lists, so fingerprints compare equal.
    return json.loads(json.dumps(value, sort_keys=True, default=str))


def speed_digest(hyperparams: dict[str, Any]) -> str:
    """A short digest of every setting of a resolved entry except its budget.

    Conservative: any setting may change the training speed (nets, rollout, epochs, ``target_kl``),
    so all count, even those that do not (a learning rate); the budget (``n_timesteps``) does
    not, so a 100k and a 1M run of one entry share a digest. ``sweep plan`` compares a run's
    digest with the one recorded beside each measured speed (``benchmarks/sweep_speeds.py``), so
    an estimate made for another entry says so.
    """
    settings = {k: v for k, v in _plain(hyperparams).items() if k != "n_timesteps"}
    return hashlib.sha256(json.dumps(settings, sort_keys=True).encode()).hexdigest()[:12]


@dataclass(frozen=True)
class Sweep:
    """A parsed, validated sweep file.

    :param path: the file.
    :param name: the sweep folder name.
    :param runs: every run, in launch order (seed, then task, then algorithm: the first
        results cover every cell once).
    :param description: the file's description.
    """

    path: Path
    name: str
    runs: list[RunSpec]
    description: str = ""


def _run_settings(path: Path, data: dict[str, Any]) -> tuple[str, bool, dict[str, Any] | None]:
    # The keys that say where and how runs run, not what they compute: device, TensorBoard, W&B.
    device = data.get("device", "auto")
    if not isinstance(device, str) or not re.match(r"^(auto|cpu|cuda(:\d+)?)$", device):
        raise SweepError(f"{_where(path, 'device')} must be auto, cpu, cuda or cuda:N, got {device!r}")
    tensorboard = data.get("tensorboard", False)
    if not isinstance(tensorboard, bool):
        raise SweepError(f"{_where(path, 'tensorboard')} must be true or false, got {tensorboard!r}")
    return device, tensorboard, _check_track(path, data.get("track"))


def _check_track(path: Path, value: Any) -> dict[str, Any] | None:
    if value is None or value is False:
        return None
    if value is True:
        return {}
    given = _check_mapping(path, "track", value)
    for key in given:
        if key not in TRACK_KEYS:
            raise choice_error(f"a key of {_where(path, 'track')}", key, TRACK_KEYS, SweepError)
    for key in ("project", "entity"):
        if key in given and (not isinstance(given[key], str) or not given[key]):
            raise SweepError(f"{_where(path, f'track.{key}')} must be a non-empty string, got {given[key]!r}")
    if "project" in given:
        try:
            tracking.check_project(given["project"], _where(path, "track.project"))
        except ConfigError as exc:
            raise SweepError(str(exc)) from None
    tags = given.get("tags", [])
    if not isinstance(tags, list) or not all(isinstance(t, str) and t for t in tags):
        raise SweepError(f"{_where(path, 'track.tags')} must be a list of strings, got {tags!r}")
    return given


def _budget(path: Path, value: Any, algo: str) -> int | None:
    if isinstance(value, dict):
        if algo not in value:
            raise SweepError(f"{_where(path, 'n_timesteps')} has no budget for {algo!r}; it lists {sorted(value)}")
        value = value[algo]
    if value == "protocol":
        return None
    return _check_int(path, "n_timesteps", value, 1)


def _check_keys(path: Path, data: dict[str, Any]) -> None:
    for key in data:
        if key not in KEYS:
            raise choice_error(f"a key of {path.name}", key, KEYS, SweepError)
    for key in REQUIRED:
        if key not in data:
            raise SweepError(f"{path.name} lacks the required key {key!r} ({KEYS[key]})")


def _check_eval(path: Path, value: Any) -> dict[str, int]:
    given = _check_mapping(path, "eval", value)
    for key in given:
        if key not in EVAL_KEYS:
            raise choice_error(f"a key of {_where(path, 'eval')}", key, EVAL_KEYS, SweepError)
    out = {**DEFAULT_EVAL, **given}
    _check_int(path, "eval.freq", out["freq"], 0)
    _check_int(path, "eval.episodes", out["episodes"], 1)
    _check_int(path, "eval.n_envs", out["n_envs"], 1)
    return out


def _check_names(path: Path, what: str, values: list[Any], known: list[str]) -> None:
    for value in values:
        if not isinstance(value, str) or value not in known:
            raise choice_error(f"{path.name}: {what}", value, known, SweepError)


def _grid(path: Path, data: dict[str, Any]) -> tuple[list[str], list[str], list[int]]:
    algos = _check_list(path, "algos", data["algos"])
    _check_names(path, "each of algos", algos, registry.names())
    _no_duplicates(path, "algos", algos)
    tasks = []
    for task in _check_list(path, "tasks", data["tasks"]):
        if not isinstance(task, str):
            raise SweepError(f"{_where(path, 'tasks')}: task names are strings, got {task!r}")
        tasks.append(wrappers.resolve_task(task).name)
    _no_duplicates(path, "tasks", tasks)
    seeds = _check_list(path, "seeds", data["seeds"])
    for seed in seeds:
        _check_int(path, "seeds", seed, 0)
        if seed > MAX_SEED:
            raise SweepError(f"{_where(path, 'seeds')}: a seed is at most {MAX_SEED} (2^31 - 1), got {seed}")
    _no_duplicates(path, "seeds", seeds)
    return algos, tasks, seeds


def load_sweep(path: str | Path) -> Sweep:
    """Read and validate a sweep file, resolving every run's hyperparameters.

    :raises SweepError: (or another ``ConfigError``) for the first problem found; nothing is
        created or started.
    """
    path = Path(path)
    if not path.is_file():
        raise SweepError(f"sweep file {str(path)!r} does not exist")
    data = load_yaml(path)
    if not isinstance(data, dict):
        raise SweepError(f"{path.name} must be a mapping of sweep settings, got {type(data).__name__}")
    _check_keys(path, data)
    name = data["name"]
    if not isinstance(name, str) or not _NAME.match(name):
        raise SweepError(f"{_where(path, 'name')} must be a folder name (letters, digits, _ . -), got {name!r}")
    protocol = data.get("protocol", "default")
    if protocol not in PROTOCOLS:
        raise choice_error(_where(path, "protocol"), protocol, PROTOCOLS, SweepError)
    algos, tasks, seeds = _grid(path, data)
    budget = data.get("n_timesteps", "protocol")
    if isinstance(budget, dict):
        _check_names(path, "each key of n_timesteps", list(budget), registry.names())
    env_kwargs = _check_mapping(path, "env_kwargs", data.get("env_kwargs"))
    params = _check_mapping(path, "params", data.get("params"))
    algo_params = _check_mapping(path, "algo_params", data.get("algo_params"))
    _check_names(path, "each key of algo_params (one of algos)", list(algo_params), algos)
    evaluation = _check_eval(path, data.get("eval"))
    checkpoint_freq = _check_int(path, "checkpoint_freq", data.get("checkpoint_freq", DEFAULT_CHECKPOINT_FREQ), 1)
    device, tensorboard, track = _run_settings(path, data)

    runs = []
    for seed in seeds:
        for task in tasks:
            spec = wrappers.resolve_task(task)
            for algo in algos:
                overrides = {**params, **_check_mapping(path, f"algo_params.{algo}", algo_params.get(algo))}
                algo_budget = _budget(path, budget, algo)
                if algo_budget is not None:
                    overrides["n_timesteps"] = algo_budget
                try:
                    resolved = resolve_hyperparams(algo, spec, protocol, None, overrides, env_kwargs)
                except ConfigError as exc:
                    raise SweepError(f"{path.name}: {algo} on {task}: {exc}") from None
                settings = resolved.env
                runs.append(
                    RunSpec(
                        sweep=name,
                        algo=algo,
                        task=spec.name,
                        seed=seed,
                        protocol=protocol,
                        n_timesteps=int(resolved.hyperparams["n_timesteps"]),
                        action_repeat=settings.action_repeat,
                        observation=settings.observation.value,
                        resolved=resolved,
                        overrides=overrides,
                        env_kwargs=env_kwargs,
                        eval=evaluation,
                        checkpoint_freq=checkpoint_freq,
                        device=device,
                        tensorboard=tensorboard,
                        track=track,
                    )
                )
    return Sweep(path=path, name=name, runs=runs, description=str(data.get("description", "")))


def parse_only(values: list[str] | None) -> dict[str, set[str]]:
    """Parse ``--only algo=td3,task=reach_site`` (a key given twice means either value).

    :raises SweepError: for a malformed item or an unknown key.
    """
    allowed = ("algo", "task", "seed")
    out: dict[str, set[str]] = {}
    for value in values or []:
        for item in value.split(","):
            key, sep, val = item.partition("=")
            key = key.strip()
            if not sep or not val:
                raise SweepError(f"--only takes key=value items (keys: {', '.join(allowed)}), got {item!r}")
            if key not in allowed:
                raise choice_error("an --only key", key, allowed, SweepError)
            if key == "task":
                val = wrappers.resolve_task(val).name
            out.setdefault(key, set()).add(val.strip())
    return out


def select(runs: list[RunSpec], only: dict[str, set[str]]) -> list[RunSpec]:
    """The runs matching every ``--only`` key.

    :raises SweepError: when a filter matches no run of the sweep.
    """
    picked = [r for r in runs if all(str(getattr(r, key)) in vals for key, vals in only.items())]
    if only and not picked:
        raise SweepError(f"--only {only} matches no run of this sweep")
    return picked
