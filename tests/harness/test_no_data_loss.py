"""No command deletes or overwrites a file it did not write (issue 42, point 1).

Each case points a command at a folder holding someone else's files (a finished run, a run's
settings folder, a plain rl-zoo log folder, a destination holding another run) and compares
every file's SHA-256 before and after: the command must refuse with one ``error:`` line and
exit code 2, and change nothing. The folders are written by hand (no training), as the
commands only read their names and records before they would write.
"""

from __future__ import annotations

import hashlib
import zipfile
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

from harness import push_to_hub, sweep
from harness.agents import hub
from harness.sweeps.spec import load_sweep
from tests.sweep_helpers import write_sweep

TASK = "reach_site_features"
ENV = {"observation": "features", "frame_stack": 1, "action_repeat": 2, "render_quality": "default"}


def hashes(folder: Path) -> dict[str, str]:
    """SHA-256 of every file under ``folder``, by path relative to it."""
    return {
        str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def fake_model(path: Path, tag: str) -> None:
    """A zip that passes for a Stable-Baselines3 model by its entries (``data``), told apart by ``tag``."""
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("data", "{}")
        archive.writestr("tag", tag)


def fake_train_run(logs: Path, algo: str = "td3") -> Path:
    """A finished ``harness.train`` run in rl-zoo's layout: models, checkpoints, logs, records."""
    run = logs / algo / f"{TASK}_1"
    (run / TASK).mkdir(parents=True)
    for name in (f"{TASK}.zip", "best_model.zip", "rl_model_100_steps.zip"):
        fake_model(run / name, name)
    (run / "0.monitor.csv").write_text('#{"t_start": 0}\nr,l,t\n1.5,125,0.1\n')
    (run / "evaluations.npz").write_bytes(b"not read here")
    record = {"algo": algo, "task": TASK, "env": ENV, "seed": 0, "status": "finished"}
    (run / TASK / "run.yml").write_text(yaml.safe_dump(record))
    (run / TASK / "config.yml").write_text("n_timesteps: 250\npolicy: MlpPolicy\n")
    (run / TASK / "args.yml").write_text("seed: 0\n")
    (run / TASK / "command.txt").write_text(f"python -m harness.train --algo {algo} --env {TASK}\n")
    return run


def one_error_line(capsys: pytest.CaptureFixture[str]) -> str:
    """The single ``error:`` line the command printed on stderr."""
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    return err[0]


# --------------------------------------------------------------------------- push_to_hub


def _push(logs: Path, output_dir: Path) -> int:
    argv = ["--algo", "td3", "--env", TASK, "-f", str(logs), "--repo-id", "me/td3", "--output-dir", str(output_dir)]
    return push_to_hub.main([*argv, "--offline", "--n-eval-episodes", "1", "--video-length", "0"])


@pytest.mark.parametrize("where", ["run", "settings"])
def test_push_to_hub_refuses_a_run_folder_and_deletes_nothing(
    where: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = fake_train_run(tmp_path / "logs")
    before = hashes(tmp_path)
    # The run folder itself (its models were deleted as "stale"), or its <task>/ folder (config.yml,
    # args.yml, run.yml and command.txt were).
    output = run if where == "run" else run / TASK
    assert _push(tmp_path / "logs", output) == 2
    line = one_error_line(capsys)
    assert f"--output-dir {str(output)!r} is a run folder" in line
    assert hashes(tmp_path) == before


def test_push_to_hub_refuses_a_folder_with_other_files_or_a_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fake_train_run(tmp_path / "logs")
    mine = tmp_path / "mine"
    mine.mkdir()
    fake_model(mine / "my_agent.zip", "mine")
    (mine / "README.md").write_text("my notes\n")
    (tmp_path / "a_file").write_text("x")
    before = hashes(tmp_path)
    assert _push(tmp_path / "logs", mine) == 2
    assert "holds files push_to_hub did not write (no .harness-hub-folder)" in one_error_line(capsys)
    assert _push(tmp_path / "logs", tmp_path / "a_file") == 2
    assert "is a file, not a folder" in one_error_line(capsys)
    assert hashes(tmp_path) == before


def test_a_folder_push_to_hub_wrote_is_rewritten_keeping_what_it_did_not_write(tmp_path: Path) -> None:
    out = tmp_path / "hub"
    files = ["sac-x.zip", *hub.HUB_FILES]
    hub.prepare_output_dir(out, files)
    for name in ("sac-x.zip", "results.json", "README.md"):
        (out / name).write_text(name)
    (out / "notes.txt").write_text("the user's")
    # Written again for another algorithm: the earlier model zip goes (two models would be
    # ambiguous), the user's file stays.
    hub.prepare_output_dir(out, ["td3-x.zip", *hub.HUB_FILES])
    assert sorted(p.name for p in out.iterdir()) == [hub.MARKER, "notes.txt"]
    marker = yaml.safe_load((out / hub.MARKER).read_text())
    assert marker["files"][0] == "td3-x.zip"


def test_a_hub_folder_written_before_the_marker_is_recognised(tmp_path: Path) -> None:
    # As committed under results/*/hub/: hub files and one model zip, no marker.
    out = tmp_path / "hub"
    out.mkdir()
    for name in ("ddpg-x.zip", "README.md", "results.json", "config.yml", "run.yml", "env_kwargs.yml"):
        (out / name).write_text(name)
    hub.prepare_output_dir(out, ["ddpg-x.zip", *hub.HUB_FILES])
    assert [p.name for p in out.iterdir()] == [hub.MARKER]
    # With one file more it is not recognisably ours: refused, nothing removed.
    for name in ("ddpg-x.zip", "README.md", "results.json", "0.monitor.csv"):
        (out / name).write_text(name)
    (out / hub.MARKER).unlink()
    before = hashes(out)
    with pytest.raises(hub.OutputFolderError, match="is a run folder"):
        hub.prepare_output_dir(out, ["ddpg-x.zip"])
    assert hashes(out) == before


# --------------------------------------------------------------------------- sweep run


@pytest.mark.parametrize("dry_run", [True, False])
def test_sweep_run_refuses_a_run_folder_it_did_not_make(
    dry_run: bool, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # A plain log folder named like the sweep: its ppo run 1 is finished, with no sweep_run.yml.
    logs = tmp_path / "logs"
    run = fake_train_run(logs / "tiny", "ppo")
    before = hashes(logs)
    argv = ["run", str(write_sweep(tmp_path, seeds=[0])), "-f", str(logs), *(["--dry-run"] if dry_run else [])]
    assert sweep.main(argv) == 2
    line = one_error_line(capsys)
    assert f"{run} holds a run this sweep did not make (no sweep_run.yml" in line
    assert hashes(logs) == before
    # status says so too: not "pending", which reads as "will be trained".
    assert sweep.main(["status", argv[1], "-f", str(logs)]) == 0
    status = capsys.readouterr().out
    assert "foreign" in status and "not made by this sweep" in status and " pending " not in status.split("\n")[2]
    # What a sweep itself leaves before the fingerprint (its console log, the worker's lock) is no
    # foreign run: such a folder is pending.
    other = tmp_path / "other"
    folder = other / "tiny" / "ppo" / f"{TASK}_1"
    folder.mkdir(parents=True)
    (folder / "console.log").write_text("")
    (folder / "lock").write_text("")
    assert sweep.main(["run", str(write_sweep(tmp_path, seeds=[0])), "-f", str(other), "--dry-run"]) == 0
    assert "would train ppo/reach_site_features/0" in capsys.readouterr().out


def test_the_worker_also_refuses_a_run_folder_it_did_not_make(tmp_path: Path) -> None:
    from harness.sweeps.spec import SweepError
    from harness.sweeps.state import check_fingerprints

    spec = load_sweep(write_sweep(tmp_path, seeds=[0])).runs[0]
    root = tmp_path / "logs" / "tiny"
    fake_train_run(root, "ppo")
    with pytest.raises(SweepError, match="did not make"):
        check_fingerprints([spec], root)


# --------------------------------------------------------------------------- sweep collect


def fake_sweep_run(root: Path, tag: str, fingerprint: dict[str, object]) -> Path:
    """A finished run of sweep ``tiny`` (seed 0) as a sweep leaves it, told apart by ``tag``."""
    run = fake_train_run(root, "ppo")
    (run / "sweep_run.yml").write_text(
        yaml.safe_dump({"sweep": "tiny", "run": f"ppo/{TASK}/0", "fingerprint": fingerprint, "train_command": tag})
    )
    (run / "done.yml").write_text(yaml.safe_dump({"run": f"ppo/{TASK}/0", "finished_at": tag}))
    return run


def test_collect_refuses_a_destination_holding_another_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sweep_file = write_sweep(tmp_path, seeds=[0])
    logs, results = tmp_path / "logs", tmp_path / "results"
    fake_sweep_run(logs / "tiny", "this one", {"seed": 0, "n_timesteps": 300})
    collect = ["collect", str(sweep_file), "-f", str(logs), "--to", str(results)]
    cases: dict[str, Callable[[Path], Path]] = {
        # Another setting, collected earlier with its model (--keep-models).
        "other settings": lambda root: fake_sweep_run(root, "other", {"seed": 0, "n_timesteps": 999}),
        # The same settings, trained again after the first copy was collected.
        "another training": lambda root: fake_sweep_run(root, "earlier", {"seed": 0, "n_timesteps": 300}),
        # A plain run, not a sweep's.
        "no sweep_run.yml": lambda root: fake_train_run(root, "ppo"),
        # The same done.yml bytes under other settings (a hand-made copy): counted as collected before.
        "same done.yml, other settings": lambda root: fake_sweep_run(root, "this one", {"seed": 0, "n_timesteps": 999}),
    }
    for case, make in cases.items():
        destination = make(results / "tiny")
        before = hashes(results)
        assert sweep.main(collect) == 2, case
        line = one_error_line(capsys)
        assert f"{destination} holds another run" in line, (case, line)
        assert hashes(results) == before, case
        for path in sorted(results.rglob("*"), reverse=True):
            path.unlink() if path.is_file() else path.rmdir()


def test_collect_adds_to_a_copy_of_the_same_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sweep_file = write_sweep(tmp_path, seeds=[0])
    logs, results = tmp_path / "logs", tmp_path / "results"
    run = fake_sweep_run(logs / "tiny", "this one", {"seed": 0, "n_timesteps": 300})
    collect = ["collect", str(sweep_file), "-f", str(logs), "--to", str(results)]
    assert sweep.main(collect) == 0
    copy = results / "tiny" / "ppo" / f"{TASK}_1"
    assert (copy / "done.yml").is_file() and not list(copy.glob("*.zip"))
    # Moved log folders change train_command, not what the run is.
    record = yaml.safe_load((copy / "sweep_run.yml").read_text())
    (copy / "sweep_run.yml").write_text(yaml.safe_dump({**record, "train_command": "elsewhere"}))
    assert sweep.main([*collect, "--keep-models"]) == 0
    assert "copied 1 finished runs" in capsys.readouterr().out
    assert hashes(copy)[f"{TASK}.zip"] == hashes(run)[f"{TASK}.zip"]
