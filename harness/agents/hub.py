"""A run's Hugging Face hub folder (rl-zoo's layout): model card, files, and the upload.

What ``python -m harness.push_to_hub`` writes (see that command for the folder's contents), and
what ``benchmarks/publish_best.py`` rewrites: the model card. A folder is written only where it
is missing, empty or one this module wrote (:data:`MARKER`), so no run's files are ever deleted.
"""

from __future__ import annotations

import json
import shutil
import zipfile
from pathlib import Path
from typing import Any

import yaml

from harness.agents.evaluation import DEFAULT_SEED, evaluate
from harness.agents.loading import AgentSource, load_stats
from harness.cli.errors import ConfigError, HarnessError, check_int
from harness.config.normalization import HUB_STATS_FILE
from harness.records import run_record

#: The files this command writes besides the model zip; earlier copies are removed first so
#: nothing stale remains (only in a folder this command made: :func:`prepare_output_dir`).
HUB_FILES = (
    "config.yml",
    "args.yml",
    "env_kwargs.yml",
    "run.yml",
    "command.txt",
    "results.json",
    "train_eval_metrics.zip",
    "replay.mp4",
    "README.md",
    "vec_normalize.pkl",
)


#: Written first into every folder this command writes; lists the files it wrote there. A
#: folder without it is written into only when empty (or a hub folder from before the marker).
MARKER = ".harness-hub-folder"
#: Files that make a folder (not written by this command) a training run's: its records, monitor
#: and evaluation logs, and ``<task>/config.yml`` (rl-zoo's layout); ``run.yml`` for ``<run>/<task>/``.
RUN_FILES = ("run.yml", "done.yml", "sweep_run.yml", "evaluations.npz", "*.monitor.csv", "*/config.yml", "*/run.yml")


class UploadError(HarnessError):
    """The folder was written but could not be uploaded."""


class OutputFolderError(ConfigError):
    """``--output-dir`` names a folder this command did not make: a run folder or one with other files."""


def card_metadata(source: AgentSource, results: dict[str, Any]) -> dict[str, Any]:
    """The model card's YAML header: library, tags and the ``model-index`` the hub's leaderboards read.

    ``model-index`` comes from ``huggingface_hub.metadata_eval_result``, as in huggingface_sb3's
    cards (which rl-zoo's ``push_to_hub`` writes), so its layout is the one the hub validates.
    """
    from huggingface_hub import metadata_eval_result

    return {
        "library_name": "stable-baselines3",
        "tags": ["reinforcement-learning", "stable-baselines3", "deep-reinforcement-learning", "rmbench", source.task],
        **metadata_eval_result(
            model_pretty_name=source.algo.upper(),
            task_pretty_name="reinforcement-learning",
            task_id="reinforcement-learning",
            metrics_pretty_name="mean_reward",
            metrics_id="mean_reward",
            metrics_value=f"{results['mean_return']:.2f} +/- {results['std_return']:.2f}",
            dataset_pretty_name=source.task,
            dataset_id=source.task,
        ),
    }


def model_card_body(
    source: AgentSource, repo_id: str, results: dict[str, Any], hyperparams: dict[str, Any], selection: str = ""
) -> str:
    """The Markdown of the model card below its YAML header: what was trained, how to load it, provenance."""
    record = source.record
    mean, std = results["mean_return"], results["std_return"]
    git = record.get("git") or {}
    machine = record.get("machine") or {}
    recorded = results.get("eval_machine") or {}
    eval_cpu = f"{recorded.get('cpu', 'an unrecorded CPU')} ({recorded.get('cpu_capability', '?')})"
    body = f"""
# {source.algo.upper()} on RMBench `{source.task}`

A {source.algo} agent trained with rmbench-sb3 (Stable-Baselines3 on the
dm_control Jaco manipulation tasks) on `{source.task}`: {record.get("num_timesteps")} agent steps,
seed {record.get("seed")}, protocol `{record.get("protocol")}` (entry `{record.get("hyperparams_entry")}`).

Evaluation of this one agent (seed {record.get("seed")}): {results["n_episodes"]} fresh episodes,
{"deterministic" if results["deterministic"] else "stochastic"} actions, first episode seed {results["seed"]}:
**{mean:.2f} +/- {std:.2f}** (mean +/- std over episodes; `results.json` holds every return). A
benchmark table reports something else: the mean over seeds of each seed's final evaluation.
Recorded on {eval_cpu}; a replay matches these returns episode for episode only on that kind of
CPU, elsewhere the distribution of returns agrees (contact dynamics amplify last-bit differences).
{selection_paragraph(selection)}
## Use

From this folder, as shipped (no hub needed):

```bash
python -m harness.evaluate --model {source.algo}-{source.task}.zip -n 10 --seed {results["seed"]}
```

Once the folder is uploaded to the hub as `{repo_id}`:

```bash
python -m harness.evaluate --repo-id {repo_id} --trust-pickles -n 10
```

Loading a downloaded zip unpickles objects saved in it: only pass `--trust-pickles` for authors you trust.
{_optimizer_paragraph(results)}
## Environment

```yaml
{yaml.safe_dump(source.env_kwargs, sort_keys=True).strip()}
```

## Hyperparameters

```yaml
{yaml.safe_dump(hyperparams, sort_keys=True).strip()}
```

## Provenance

Commit `{git.get("commit")}`{" (uncommitted changes)" if git.get("dirty") else ""}; machine
{machine.get("hostname")}, {machine.get("cpus")} CPUs, CUDA {machine.get("cuda")}; trained
{record.get("started_at")} to {record.get("finished_at")} ({record.get("wall_time_s")} s).
"""
    return body


def _optimizer_paragraph(results: dict[str, Any]) -> str:
    """What the card says when the zip was shipped without its optimizers' state (empty otherwise)."""
    if results.get("optimizer_state", True):  # folders from before the key shipped it
        return ""
    return (
        "\nThe zip holds the trained networks without the optimizers' state (Adam's moments, twice the\n"
        "networks' size): it plays exactly as trained; training on from it (`harness.train -i`) starts\n"
        "the optimizers afresh.\n"
    )


def selection_paragraph(selection: str) -> str:
    """The card's paragraph on why this agent was published (empty without one), wrapped at 96."""
    if not selection:
        return ""
    import textwrap

    return "\n" + textwrap.fill(selection, width=96) + "\n"


def write_model_card(
    path: Path,
    source: AgentSource,
    repo_id: str,
    results: dict[str, Any],
    hyperparams: dict[str, Any],
    selection: str = "",
) -> None:
    """Write the repository's ``README.md``: the body, then the header with ``huggingface_hub.metadata_save``.

    :param selection: why this agent was published (the rule that chose it), said on the card.
    """
    from huggingface_hub import metadata_save

    path.write_text(model_card_body(source, repo_id, results, hyperparams, selection))
    metadata_save(path, card_metadata(source, results))


def rewrite_card(folder: Path, repo_id: str, selection: str = "") -> Path:
    """Write a hub folder's ``README.md`` again from the files it holds (no new evaluation).

    For a card whose wording changed: the numbers are those of its ``results.json``.

    :param selection: why this agent was published (see :func:`write_model_card`).
    """
    from harness.agents.loading import from_model_file

    models = sorted(p for p in folder.glob("*.zip") if p.name != "train_eval_metrics.zip")
    if len(models) != 1:
        raise ConfigError(f"{folder} should hold exactly one model zip, found {[p.name for p in models]}")
    source = from_model_file(models[0])
    results = run_record.read_mapping(folder / "results.json")
    hyperparams = run_record.read_mapping(folder / "config.yml", missing_ok=True)
    write_model_card(folder / "README.md", source, repo_id, results, hyperparams, selection)
    return folder / "README.md"


def _run_files(folder: Path) -> list[str]:
    """The entries of ``folder`` that only a training run writes (:data:`RUN_FILES`), sorted."""
    return sorted(str(p.relative_to(folder)) for pattern in RUN_FILES for p in folder.glob(pattern))


def _written_files(folder: Path) -> list[str] | None:
    """The files an earlier call of this command wrote into ``folder``, or ``None`` if it wrote none.

    The marker lists them. A hub folder written before the marker existed (those committed under
    ``results/*/hub/``) is recognised by its contents: nothing but :data:`HUB_FILES` and one model
    zip, with ``results.json`` and ``README.md``, which no training run writes.
    """
    marker = folder / MARKER
    if marker.is_file():
        files = run_record.read_mapping(marker, missing_ok=True).get("files")
        # Plain names only: the files are removed, and a path could name something outside the folder.
        if not (isinstance(files, list) and all(isinstance(f, str) and f == Path(f).name != ".." for f in files)):
            raise OutputFolderError(f"{marker} is damaged (no list of file names under 'files'); remove the folder")
        return list(files)
    entries = list(folder.iterdir())
    models = [p for p in entries if p.suffix == ".zip" and p.name not in HUB_FILES]
    others = [p for p in entries if p not in models]
    legacy = (
        len(models) == 1
        and all(p.is_file() for p in entries)
        and all(p.name in HUB_FILES for p in others)
        and {"results.json", "README.md"} <= {p.name for p in others}
    )
    return [p.name for p in entries] if legacy else None


def prepare_output_dir(out: Path, files: list[str]) -> Path:
    """Make ``out`` ready for a hub folder of ``files``; return it.

    Only an empty or missing folder, or one this command wrote (:func:`_written_files`), is
    written into; the files the earlier call wrote are removed (a model zip of another name
    would otherwise remain beside the new one), then the marker is written listing ``files``,
    before any of them, so that an interrupted call leaves a folder the next call may use.

    :raises OutputFolderError: naming ``out`` when it is a file, a run folder or a folder with
        files this command did not write; nothing is changed then.
    """
    if out.exists() and not out.is_dir():
        raise OutputFolderError(f"--output-dir {str(out)!r} is a file, not a folder")
    if out.is_dir() and any(out.iterdir()):
        earlier = _written_files(out)
        if earlier is None and (run_files := _run_files(out)):
            raise OutputFolderError(
                f"--output-dir {str(out)!r} is a run folder (it holds {', '.join(run_files[:3])}): a hub folder "
                "is written only into an empty folder or one push_to_hub wrote; choose another (default: <run>/hub)"
            )
        if earlier is None:
            raise OutputFolderError(
                f"--output-dir {str(out)!r} holds files push_to_hub did not write (no {MARKER}): a hub folder "
                "is written only into an empty folder or one push_to_hub wrote; choose another"
            )
        for name in earlier:
            (out / name).unlink(missing_ok=True)
    out.mkdir(parents=True, exist_ok=True)
    run_record.write_yaml(out / MARKER, {"written_by": "harness.push_to_hub", "files": files})
    return out


def copy_without_optimizer_state(model: Path, target: Path) -> None:
    """Copy the Stable-Baselines3 zip ``model`` to ``target`` with its optimizers' state emptied.

    Every entry is kept byte for byte except each optimizer's ``state_dict``, whose per-parameter
    ``state`` (Adam's step and moments: as large as the networks twice over) is emptied, its
    ``param_groups`` (learning rate, betas) kept. The networks are untouched, so the copy plays
    exactly as the model does and ``load`` still finds every entry it expects; training on from
    it starts the optimizers afresh, as a new optimizer would. Optimizer entries are recognised
    by their content (a mapping of exactly ``state`` and ``param_groups``), not their names,
    which differ between algorithms.
    """
    import io

    import torch

    with zipfile.ZipFile(model) as original, zipfile.ZipFile(target, "w") as copy:
        for info in original.infolist():
            data = original.read(info)
            if info.filename.endswith(".pth"):
                state = torch.load(io.BytesIO(data), map_location="cpu", weights_only=True)
                if isinstance(state, dict) and set(state) == {"state", "param_groups"}:
                    buffer = io.BytesIO()
                    torch.save({"state": {}, "param_groups": state["param_groups"]}, buffer)
                    data = buffer.getvalue()
            copy.writestr(info, data)


def write_hub_folder(
    source: AgentSource,
    repo_id: str,
    output_dir: str | Path,
    *,
    n_eval_episodes: int = 10,
    seed: int = DEFAULT_SEED,
    video_length: int = 250,
    device: str = "auto",
    optimizer_state: bool = True,
) -> Path:
    """Write the hub folder of the run behind ``source``; return the folder.

    :param optimizer_state: ship the optimizers' state in the model zip (rl-zoo's folders do);
        without it the zip is the networks' size (:func:`copy_without_optimizer_state`), which
        ``results.json`` and the card say.
    """
    if source.model_path is None or source.folder is None:
        raise ConfigError(f"{source.origin} is not a run with a model and a config folder")
    check_int("--n-eval-episodes", n_eval_episodes)
    check_int("--video-length", video_length, 0)
    if source.stats is not None:
        load_stats(source)  # refuses a missing or unreadable file before anything is written
    model_name = f"{source.algo}-{source.task}.zip"
    out = prepare_output_dir(Path(output_dir), [model_name, *HUB_FILES])
    if optimizer_state:
        shutil.copy(source.model_path, out / model_name)
    else:
        copy_without_optimizer_state(source.model_path, out / model_name)
    for name in ("config.yml", "args.yml", "run.yml", "command.txt"):
        if (source.folder / name).is_file():
            shutil.copy(source.folder / name, out / name)
    run_record.write_yaml(out / "env_kwargs.yml", source.env_kwargs)
    if source.stats is not None:
        # rl-zoo's hub name; harness.evaluate and rl-zoo's loader read it back.
        shutil.copy(source.stats, out / HUB_STATS_FILE)
    run = source.model_path.parent
    with zipfile.ZipFile(out / "train_eval_metrics.zip", "w", zipfile.ZIP_DEFLATED) as metrics:
        for log in sorted([*run.glob("*.monitor.csv"), *run.glob("evaluations.npz")]):
            metrics.write(log, log.name)
    result = evaluate(
        source,
        n_eval_episodes,
        seed=seed,
        video=out / "replay.mp4" if video_length else None,
        video_max_frames=video_length or None,
        device=device,
    )
    results = {**result.as_dict(), "model": model_name, "eval_datetime": run_record.now()}
    # Where the evaluation ran, not where the model trained (run.yml): replays match bitwise only
    # on the same kind of CPU.
    results["eval_machine"] = run_record.machine()
    results["video"] = "replay.mp4" if video_length else None
    results["optimizer_state"] = optimizer_state
    (out / "results.json").write_text(json.dumps(results, indent=2) + "\n")
    hyperparams = run_record.read_mapping(out / "config.yml", missing_ok=True)
    write_model_card(out / "README.md", source, repo_id, results, hyperparams)
    return out


def upload(folder: Path, repo_id: str, commit_message: str) -> str:
    """Create (if needed) and upload to the hub repository; return its URL."""
    from huggingface_hub import HfApi
    from huggingface_hub.errors import HfHubHTTPError

    api = HfApi()
    try:
        api.create_repo(repo_id, exist_ok=True)
        # The marker says which local files this command wrote; it is no part of the repository.
        api.upload_folder(
            folder_path=str(folder), repo_id=repo_id, commit_message=commit_message, ignore_patterns=[MARKER]
        )
    except (HfHubHTTPError, OSError, ValueError) as exc:
        reason = " ".join(str(exc).split())[:300]
        raise UploadError(f"wrote {folder}, but the upload to {repo_id!r} failed: {reason}") from None
    return f"https://huggingface.co/{repo_id}"
