"""Experiment tracking with Weights & Biases, as rl-baselines3-zoo's ``--track`` does it.

``--track`` starts one W&B run per training run: its config holds the hyperparameters, the env
settings and the run record; its metrics come from the run's TensorBoard events through W&B's
TensorBoard sync (rl-zoo's way: ``sync_tensorboard=True``), so a tracked run always writes
TensorBoard events, into ``-tb`` or else ``<run folder>/tensorboard``. Flags are rl-zoo's
(``--wandb-project-name``, ``--wandb-entity``, ``-tags``) plus ``--wandb-group``.

Differences from rl-zoo, each on purpose:

- the W&B files live in the run folder (``<run>/wandb/``), not in the working directory;
- the W&B run id is kept in ``<run>/<task>/wandb_run_id.txt``, so a run that a sweep resumes
  after a kill continues the same W&B run (``resume="allow"``): one curve, not two;
- a missing ``wandb`` is a one-line error before anything is built (rl-zoo raises an
  ImportError traceback mid-way).

Offline use (no account, no network): ``WANDB_MODE=offline``; ``wandb sync <run>/wandb/offline-run-*``
uploads later. ``wandb`` is an optional extra: ``pip install '.[track]'``.
"""

from __future__ import annotations

import importlib
import secrets
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

from harness.cli.errors import ConfigError
from harness.run.args import DEFAULT_PROJECT as DEFAULT_PROJECT  # the flag's default

if TYPE_CHECKING:
    from harness.run.args import TrainArgs

#: Where a run keeps its W&B run id, inside ``<run>/<task>/``.
RUN_ID_FILE = "wandb_run_id.txt"


def require_wandb() -> ModuleType:
    """Import ``wandb``.

    :raises ConfigError: naming the extra to install when it is missing.
    """
    try:
        return importlib.import_module("wandb")
    except ImportError as exc:
        raise ConfigError(f"--track needs the wandb package ({exc}): pip install '.[track]'") from None


#: ``WANDB_MODE`` values W&B accepts (``wandb.sdk.wandb_settings``); any other fails inside ``wandb.init``.
WANDB_MODES = ("online", "offline", "disabled", "dryrun", "run", "shared")
#: Characters W&B refuses in a project name, and its longest name.
PROJECT_FORBIDDEN = "/\\#?%:"
PROJECT_MAX_LEN = 128


def check_mode() -> None:
    """Refuse a ``WANDB_MODE`` W&B would reject mid-run, naming the allowed values."""
    import os

    mode = os.environ.get("WANDB_MODE")
    if mode is not None and mode not in WANDB_MODES:
        from harness.cli.errors import choice_error

        raise choice_error("the environment variable WANDB_MODE", mode, WANDB_MODES)


def check_project(name: str, where: str = "--wandb-project-name") -> None:
    """Refuse a project name W&B would reject: empty, too long, or with a character it forbids."""
    if not name.strip():
        raise ConfigError(f"{where} must not be empty")
    bad = sorted({c for c in name if c in PROJECT_FORBIDDEN})
    if bad or len(name) > PROJECT_MAX_LEN:
        why = f"it contains {' '.join(bad)}" if bad else f"it is {len(name)} characters long"
        raise ConfigError(
            f"{where} {name!r}: W&B refuses it ({why}); project names are 1 to {PROJECT_MAX_LEN} characters "
            f"without {' '.join(PROJECT_FORBIDDEN)}"
        )


def check(args: TrainArgs) -> None:
    """Refuse ``--track`` without wandb, and malformed tracking flags, before anything is built.

    :raises ConfigError: naming the flag.
    """
    if not args.track:
        return
    require_wandb()
    check_mode()
    check_project(str(args.wandb_project_name or ""))
    for tag in args.wandb_tags or []:
        if not tag or len(tag) > 64:
            raise ConfigError(f"-tags: W&B tags are 1 to 64 characters, got {tag!r}")


def run_name(algo: str, task: str, seed: int) -> str:
    """The W&B name of a run: ``<algo>-<task>-<seed>``."""
    return f"{algo}-{task}-{seed}"


def start(
    args: TrainArgs,
    folder: Path,
    name: str,
    config: dict[str, Any],
    group: str | None = None,
    params_folder: Path | None = None,
) -> Any:
    """Start a W&B run: a training run's (continued when it holds an id) or a tuning trial's.

    A training run (``params_folder`` given) keeps its id there and takes its metrics from its
    TensorBoard events: call it before the model's TensorBoard writer exists, as W&B's sync
    patches the writer when it starts. A trial (no ``params_folder``) logs its evaluations itself.

    :param args: the train CLI's flags (the tracking ones).
    :param folder: where W&B's files go (``<folder>/wandb``): the run folder, or the study's.
    :param name: the W&B run name.
    :param config: the run's config (hyperparameters, env settings, record).
    :param group: the W&B group (default: ``--wandb-group``).
    :param params_folder: ``<run>/<task>/`` of a training run, where its W&B run id is kept.
    :return: the W&B run.
    """
    wandb = require_wandb()
    resume: dict[str, Any] = {}
    if params_folder is not None:
        id_file = params_folder / RUN_ID_FILE
        # W&B ids are 8 lower-case letters or digits; a random one (an identifier, not a result).
        run_id = id_file.read_text().strip() if id_file.is_file() else secrets.token_hex(4)
        params_folder.mkdir(parents=True, exist_ok=True)
        id_file.write_text(run_id + "\n")
        resume = {"id": run_id, "resume": "allow", "sync_tensorboard": True}
    folder.mkdir(parents=True, exist_ok=True)
    return wandb.init(
        project=args.wandb_project_name,
        entity=args.wandb_entity,
        group=group if group is not None else args.wandb_group,
        name=name,
        tags=list(args.wandb_tags or []),
        config=config,
        dir=str(folder),
        save_code=False,
        reinit="finish_previous",
        **resume,
    )


def finish(run: Any, exit_code: int = 0) -> None:
    """Finish a W&B run started by :func:`start` (no-op for ``None``)."""
    if run is not None:
        run.finish(exit_code=exit_code)
