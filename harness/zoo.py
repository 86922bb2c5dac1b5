"""Run one of rl-baselines3-zoo's own tools on this project's run folders.

``python -m harness.zoo enjoy --algo vpg --env reach_site_features -f logs`` is
``python -m rl_zoo3.enjoy ...`` after two registrations rl-zoo cannot make itself: the tasks as
gymnasium ids (its ``--gym-packages wrappers`` does this for ``enjoy`` only; ``record_video``
has no such flag) and every algorithm of this project's registry in rl-zoo's ``ALGOS`` (VPG,
DrQ-v2, TQC's and CrossQ's names as ours, installed plug-ins). The tools then find run folders
by their short task names (``logs/vpg/reach_site_features_1``) and rebuild the env from the
run's ``args.yml`` (``env_kwargs``: the settings the run's envs were built with).

Tools: ``enjoy``, ``record_video``, ``record_training``, ``push_to_hub`` (rl-zoo's own upload;
this project's ``harness.push_to_hub`` writes the same layout and checks more) and
``load_from_hub`` (rl-zoo's download into its run layout). ``load_from_hub --from-folder DIR``
lays out a hub folder on disk instead of a download (a published folder of this repository,
offline), by rl-zoo's own code with the hub's download swapped for the folder's files::

    python -m harness.zoo load_from_hub --algo td3 --env reach_duplo_features -f zoo_logs \
        --from-folder results/cpu_features/hub/td3-reach_duplo_features
    python -m harness.zoo enjoy --algo td3 --env reach_duplo_features -f zoo_logs --no-render

Before a tool runs, the statistics rl-zoo will load beside the model (``<run>/<task>/vecnormalize.pkl``,
for the final, best and checkpoint models alike: rl-zoo's rule) are checked as ``harness.evaluate``
checks them: statistics of another task (the task inside the file) or of another observation shape
than the model's are one line naming both files, not a traceback from inside SB3 or, worse, a
silently wrong normalisation.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import runpy
import sys
from collections.abc import Iterator
from pathlib import Path

import wrappers  # noqa: F401  (registers the tasks with gymnasium; MUJOCO_GL before dm_control)
from harness.agents.loading import saved_observation_space
from harness.algorithms.classes import register_with_rl_zoo
from harness.cli.errors import ConfigError, choice_error, run_cli
from harness.config import normalization

TOOLS = ("enjoy", "record_video", "record_training", "push_to_hub", "load_from_hub")
#: What rl-zoo's ``load_from_hub`` fetches besides the model zip, all but the last required.
HUB_FOLDER_FILES = ("config.yml", "args.yml", "env_kwargs.yml", "train_eval_metrics.zip", "vec_normalize.pkl")


def main(argv: list[str] | None = None) -> int:
    """Entry point: ``python -m harness.zoo TOOL [rl-zoo's flags]``; exit code 2 on a bad tool name."""
    args = list(sys.argv[1:] if argv is None else argv)
    served: list[Path] = []  # load_from_hub's --from-folder, once checked

    def check() -> None:
        if not args or args[0] in ("-h", "--help"):
            raise ConfigError(f"usage: python -m harness.zoo {{{','.join(TOOLS)}}} [rl-zoo's flags]")
        if args[0] not in TOOLS:
            raise choice_error("the rl-zoo tool", args[0], TOOLS)
        if args[0] == "push_to_hub":
            check_importable(args[0])
        if args[0] == "load_from_hub":
            args[1:], folder = take_folder(args[1:])
            served.extend([folder] if folder else [])
        else:
            check_statistics(args[1:])

    code = run_cli(check)
    if code:
        return code
    register_with_rl_zoo()
    tool, rest = args[0], args[1:]
    sys.argv = [f"rl_zoo3.{tool}", *rest]
    try:
        with serving(served[0]) if served else contextlib.nullcontext():
            runpy.run_module(f"rl_zoo3.{tool}", run_name="__main__", alter_sys=True)
    except SystemExit as exc:  # argparse's --help and errors, and the tools' own exits
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    except ValueError as exc:
        # load_from_hub's one refusal (the run folder exists: --force or --exp-id 0) is raised
        # as a traceback; anything else is a bug and stays one.
        if tool != "load_from_hub" or "already exists" not in str(exc):
            raise
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


def check_importable(tool: str) -> None:
    """Refuse a tool whose module cannot be imported with the installed packages, naming why.

    rl-zoo3 2.9's ``push_to_hub`` imports ``generate_metadata``, which huggingface_sb3 3.0 (the
    version SB3's hub package installs with it) renamed: the tool fails before parsing a flag.

    :raises ConfigError: naming the import error and this project's own upload command.
    """
    import importlib

    try:
        importlib.import_module(f"rl_zoo3.{tool}")
    except ImportError as exc:  # reported, not silenced: the user learns why and what to use
        raise ConfigError(
            f"rl-zoo's {tool} cannot be imported with the installed packages ({exc}); "
            "python -m harness.push_to_hub writes the same hub folder and uploads it"
        ) from None


def take_folder(tool_args: list[str]) -> tuple[list[str], Path | None]:
    """Take ``--from-folder DIR`` out of ``load_from_hub``'s flags, checking the folder first.

    :returns: the flags left for rl-zoo, and the folder (``None``: a real download).
    :raises ConfigError: when the folder is missing or lacks a file rl-zoo needs.
    """
    parser = argparse.ArgumentParser(add_help=False)
    parser.add_argument("--from-folder")
    parser.add_argument("--env")
    parser.add_argument("--algo")
    known, rest = parser.parse_known_args(tool_args)
    if known.from_folder is None:
        return tool_args, None
    folder = Path(known.from_folder)
    if not folder.is_dir():
        raise ConfigError(f"--from-folder {str(folder)!r} is not a folder")
    if not known.env or not known.algo:  # rl-zoo requires both; its parser says so
        raise ConfigError("load_from_hub --from-folder needs --algo and --env (the folder's model is <algo>-<env>.zip)")
    model = f"{known.algo}-{known.env}.zip"  # huggingface_sb3's ModelName(algo, env).filename
    missing = [name for name in (model, *HUB_FOLDER_FILES[:-1]) if not (folder / name).is_file()]
    if missing:
        zips = sorted(p.name for p in folder.glob("*.zip") if p.name != "train_eval_metrics.zip")
        raise ConfigError(
            f"--from-folder {str(folder)!r} lacks {', '.join(missing)} for --algo {known.algo} --env {known.env}"
            + (f" (it holds {', '.join(zips)})" if zips else "")
        )
    return [*rest, "--env", known.env, "--algo", known.algo], folder


@contextlib.contextmanager
def serving(folder: Path) -> Iterator[None]:
    """Within the block, huggingface_sb3's ``load_from_hub`` returns ``folder``'s files, downloading nothing.

    rl-zoo's ``load_from_hub`` asks that function for each file of the repository by name, so
    rl-zoo's own code lays the folder out as it lays out a download. A missing
    ``vec_normalize.pkl`` raises the HTTP error rl-zoo reads as "no statistics".
    """
    import huggingface_sb3
    from requests.exceptions import HTTPError

    def from_folder(repo_id: str, filename: str) -> str:
        path = folder / filename
        if not path.is_file():  # only vec_normalize.pkl may be missing (take_folder checked the rest)
            raise HTTPError(f"{filename} is not in {folder}")
        return str(path)

    print(f"--from-folder: rl-zoo's download below reads {folder}; nothing is downloaded", flush=True)
    original = huggingface_sb3.load_from_hub
    # rl_zoo3.load_from_hub runs afresh (runpy) and imports the function from the package then.
    huggingface_sb3.load_from_hub = from_folder
    try:
        yield
    finally:
        huggingface_sb3.load_from_hub = original


def check_statistics(tool_args: list[str]) -> None:
    """Refuse statistics that rl-zoo would load beside the model but that belong to another run.

    Reads only the flags that locate the model (rl-zoo's names and defaults); anything else is
    left to rl-zoo's own messages.

    :raises ConfigError: for a run folder or model that is not there (rl-zoo's message), and for
        statistics of another task or observation shape than the model's.
    """
    from huggingface_sb3 import EnvironmentName
    from rl_zoo3.utils import get_model_path

    parser = argparse.ArgumentParser(add_help=False)
    parser.add_argument("--env")
    parser.add_argument("--algo")
    parser.add_argument("-f", "--folder", default="rl-trained-agents")
    parser.add_argument("--exp-id", type=int, default=0)
    parser.add_argument("--load-best", action="store_true")
    parser.add_argument("--load-checkpoint")
    parser.add_argument("--load-last-checkpoint", action="store_true")
    try:
        known, _ = parser.parse_known_args(tool_args)
    except SystemExit:  # a malformed flag: rl-zoo's parser says so in its own words
        return
    if not known.env or not known.algo:
        return
    env = EnvironmentName(known.env)
    try:
        which = (known.load_best, known.load_checkpoint, known.load_last_checkpoint)
        with contextlib.redirect_stdout(io.StringIO()):  # its "Loading latest experiment": rl-zoo prints it
            _, model_path, log_path = get_model_path(known.exp_id, known.folder, known.algo, env, *which)
    except (AssertionError, ValueError) as exc:  # no such run or model: rl-zoo's words, without its traceback
        if "rl-trained-agents" in known.folder:
            return  # rl-zoo downloads its own published agents into that folder
        raise ConfigError(f"{exc} (--algo {known.algo} --env {known.env} -f {known.folder})") from None
    stats_file = Path(log_path) / env / normalization.STATS_FILE
    if not stats_file.is_file():
        return
    stats = normalization.load_stats(stats_file)
    # The space only: rl-zoo loads the parameters itself, and says so if they are damaged.
    model = argparse.Namespace(observation_space=saved_observation_space(Path(model_path)))
    normalization.check_matches(stats, model, str(stats_file), str(model_path), task=str(env))


if __name__ == "__main__":
    sys.exit(main())
