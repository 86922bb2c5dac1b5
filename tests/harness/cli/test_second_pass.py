"""Issue 42's second adversarial pass: the cases a re-check found after the first fixes.

Each was a traceback or a silent wrong result before: out-of-range episode seeds, binary files
where YAML or CSV belongs, a plug-in calling ``sys.exit`` at import, a ``net_arch`` SB3 refuses
only deep inside, a model zip with garbage parameters, ``-i`` of a same-shaped model of another
task, a hub folder written into its run, and ``harness.zoo`` on a missing run folder.
"""

from __future__ import annotations

import shutil
import zipfile
from pathlib import Path

import pytest

from harness import evaluate, push_to_hub, sweep, train, zoo
from harness.agents import loading
from harness.cli.errors import MAX_EPISODE_SEED, ConfigError, check_episode_seeds
from harness.report import cli as report
from tests.harness.cli.test_boundary import _cli, make_dist, one_error_line
from tests.harness.test_no_data_loss import fake_train_run, hashes
from tests.sweep_helpers import ROOT

TASK = "reach_site_features"
HUB = ROOT / "results" / "cpu_features" / "hub"
COMMITTED = ROOT / "results" / "cpu_features" / "runs" / "cpu_features"
BINARY = b"\xff\xfe\x00g\x80 not text"

# --------------------------------------------------------------------------- episode seeds


def test_episode_seeds_stay_below_two_to_the_32() -> None:
    assert check_episode_seeds("--seed", MAX_EPISODE_SEED - 9, 10) == MAX_EPISODE_SEED - 9
    for seed, n in ((MAX_EPISODE_SEED - 8, 10), (MAX_EPISODE_SEED + 1, 1), (-1, 1), (True, 1), ("3", 1)):
        with pytest.raises(ConfigError, match=r"--seed must be an integer in \[0, \d+\] for \d+ episodes"):
            check_episode_seeds("--seed", seed, n)


@pytest.mark.parametrize(
    "argv",
    [
        ["evaluate", "--algo", "zero", "--env", TASK, "-n", "1", "--seed", str(2**32)],
        ["evaluate", "--algo", "zero", "--env", TASK, "-n", "3", "--seed", str(2**32 - 1)],
        ["evaluate", "--algo", "random", "--env", TASK, "-n", "1", "--seed", "-5"],
        ["push_to_hub", "--algo", "td3", "--env", TASK, "-f", "{logs}", "--repo-id", "me/x", "--output-dir",
         "{tmp}/hub", "--offline", "--seed", str(2**32 - 1)],
        ["report", "-f", str(COMMITTED), "-o", "{tmp}/report", "--baseline-episodes", "2",
         "--baseline-seed", str(2**32 - 1)],
    ],
    ids=["evaluate-above", "evaluate-overflowing", "evaluate-negative", "push_to_hub", "report"],
)  # fmt: skip
def test_an_out_of_range_seed_is_one_line_before_anything_runs(
    argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fake_train_run(tmp_path / "logs")
    mains = {"evaluate": evaluate.main, "push_to_hub": push_to_hub.main, "report": report.main}
    before = hashes(tmp_path)
    args = [a.format(logs=tmp_path / "logs", tmp=tmp_path) for a in argv[1:]]
    assert mains[argv[0]](args) == 2
    assert "seed must be an integer in [0, " in one_error_line(capsys)
    assert hashes(tmp_path) == before, "nothing written (push_to_hub left a half hub folder)"


# --------------------------------------------------------------------------- binary files


def test_a_binary_file_where_text_belongs_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    junk = tmp_path / "junk.yml"
    junk.write_bytes(BINARY)
    assert sweep.main(["plan", str(junk)]) == 2
    assert f"cannot read {junk}: not a UTF-8 text file" in one_error_line(capsys)
    assert train.main(["--algo", "sac", "--env", TASK, "-conf", str(junk), "-f", str(tmp_path / "logs")]) == 2
    assert "not a UTF-8 text file" in one_error_line(capsys)
    assert report.main(["-f", str(COMMITTED), "-o", str(tmp_path / "r"), "--paper-csv", str(junk)]) == 2
    assert f"cannot read --paper-csv {str(junk)!r}: not a UTF-8 text file" in one_error_line(capsys)
    run = fake_train_run(tmp_path / "runs")
    (run / TASK / "run.yml").write_bytes(BINARY)
    assert evaluate.main(["--model", str(run / f"{TASK}.zip"), "-n", "1"]) == 2
    assert "not a UTF-8 text file" in one_error_line(capsys)


# --------------------------------------------------------------------------- plug-ins


def test_a_plugin_calling_sys_exit_at_import_is_one_line_and_breaks_nothing_else(tmp_path: Path) -> None:
    # SystemExit is no Exception: it ended every command silently with the plug-in's exit code.
    make_dist(tmp_path, {"rmbench.algorithms": {"bad": "plugsix.spec:SPEC"}}, {"spec": "import sys\nsys.exit(0)\n"})
    proc = _cli(tmp_path, "harness.train", "--algo", "bad", "--env", TASK, "-f", str(tmp_path / "logs"))
    assert proc.returncode == 2, proc.stderr[-3000:]
    assert (
        proc.stderr.strip()
        .splitlines()[-1]
        .startswith("error: entry point 'bad' of broken-plugin 1.0: importing 'plugsix.spec:SPEC' called sys.exit(0)")
    ), proc.stderr[-3000:]
    proc = _cli(tmp_path, "harness.report", "-f", str(COMMITTED), "-o", str(tmp_path / "r"), "--baseline-episodes", "0")
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (tmp_path / "r" / "report.md").is_file() and "PluginWarning" in proc.stderr


# --------------------------------------------------------------------------- models


@pytest.mark.parametrize(
    ("algo", "net_arch"),
    [("td3", "big"), ("td3", [8, "x"]), ("td3", [-3]), ("td3", {"pi": [8], "vf": [8]}), ("ppo", "big"),
     ("ppo", {"pi": [8], "qf": [8]}), ("sac", [8, True])],
)  # fmt: skip
def test_a_net_arch_sb3_refuses_deep_inside_is_one_line_before_the_run(
    algo: str, net_arch: object, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = [
        "--algo",
        algo,
        "--env",
        TASK,
        "-n",
        "64",
        "-f",
        str(tmp_path),
        "-params",
        f"policy_kwargs:{{net_arch: {net_arch!r}}}",
    ]
    assert train.main(argv) == 2
    assert "policy_kwargs net_arch for " + algo + " must be a list of layer widths" in one_error_line(capsys)
    assert not list(tmp_path.iterdir()), "no run folder"


def _garbled_parameters(tmp_path: Path) -> Path:
    # The committed TD3 agent with every .pth entry (torch's pickled parameters) replaced by garbage.
    source = HUB / "td3-reach_site_features" / "td3-reach_site_features.zip"
    out = tmp_path / "garbled.zip"
    with zipfile.ZipFile(source) as old, zipfile.ZipFile(out, "w") as new:
        for item in old.infolist():
            new.writestr(item, b"garbage" if item.filename.endswith(".pth") else old.read(item))
    return out


def test_a_model_with_garbage_parameters_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    model = _garbled_parameters(tmp_path)
    argv = ["--model", str(model), "--algo", "td3", "--env", TASK, "--env-kwargs", "action_repeat:2", "frame_stack:1"]
    assert evaluate.main([*argv, "-n", "1"]) == 2
    assert f"cannot load model {str(model)!r}: " in one_error_line(capsys)
    logs = tmp_path / "logs"
    assert train.main(["--algo", "td3", "--env", TASK, "-n", "64", "-f", str(logs), "-i", str(model)]) == 2
    err = capsys.readouterr().err.strip().splitlines()  # the drawn seed's line, then the error
    assert err[-1].startswith(f"error: -i {model}: cannot load the model: ") and len(err) == 2, err
    assert not list(logs.glob("td3/*")), "a failed start leaves no run folder"


def test_continuing_a_model_of_another_task_is_refused_even_with_the_same_shape(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # reach_duplo_features and lift_brick_features share their observation shape: SB3 loads the
    # model, and the run's hyperparameters and statistics (kept under its task) were left behind.
    model = HUB / "td3-reach_duplo_features" / "td3-reach_duplo_features.zip"
    argv = ["--algo", "td3", "--env", "lift_brick_features", "-n", "64", "-f", str(tmp_path), "-i", str(model)]
    assert train.main(argv) == 2
    line = one_error_line(capsys)
    assert "its run trained on reach_duplo_features" in line and "not lift_brick_features" in line, line
    assert "--env reach_duplo_features" in line
    assert not list(tmp_path.iterdir())


def test_a_hub_folder_inside_its_run_is_not_the_runs_config_folder(tmp_path: Path) -> None:
    # push_to_hub's default output is <run>/hub/, which holds a run.yml too: a second push (or an
    # evaluate of the run's model) found two config folders and refused the run.
    run = fake_train_run(tmp_path / "logs")
    shutil.copytree(run / TASK, run / "hub")
    shutil.copy(run / f"{TASK}.zip", run / "hub" / f"td3-{TASK}.zip")
    for name in (f"{TASK}.zip", "best_model.zip", "rl_model_100_steps.zip"):
        assert loading.recorded_task(run / name) == (TASK, run / TASK / "run.yml"), name
    assert loading.recorded_task(run / "hub" / f"td3-{TASK}.zip") == (TASK, run / "hub" / "run.yml")


def test_every_reader_of_a_models_records_finds_the_same_folder(tmp_path: Path) -> None:
    # run.yml (evaluate), config.yml (-i continues with it; the statistics check reads it) and
    # rl-zoo's env settings were found by three searches with rules of their own: the first
    # skipped hub folders, the second took the first sub-folder by name (a run of rl-zoo's with
    # a hub folder in it played with the hub's settings), the third looked under the task's name.
    from harness.run import resolved

    run = fake_train_run(tmp_path / "logs")
    shutil.copytree(run / TASK, run / "hub")
    shutil.copy(run / f"{TASK}.zip", run / "hub" / f"td3-{TASK}.zip")
    (run / "other_task").mkdir()
    (run / "other_task" / "config.yml").write_text("{}\n")  # a second candidate: the task's name picks
    for model, folder in ((run / "best_model.zip", run / TASK), (run / "hub" / f"td3-{TASK}.zip", run / "hub")):
        assert loading.records_folder(model) == folder
        assert loading.records_folder(model, "config.yml", TASK) == folder
        assert resolved.recorded_config(model, TASK) == (folder / "config.yml", "custom")
    # Two candidates and neither named after the model or the task: no guess.
    assert loading.records_folder(run / "best_model.zip", "config.yml", "reach_duplo_features") is None
    # A run written by rl-zoo (no run.yml): its env settings come from <run>/<task>/config.yml.
    (run / TASK / "run.yml").unlink()
    (run / TASK / "config.yml").write_text("env_kwargs: {frame_stack: 3}\n")
    (run / "hub" / "config.yml").write_text("env_kwargs: {frame_stack: 1}\n")
    source = loading.from_model_file(run / "best_model.zip", "td3", TASK)
    assert (source.env_kwargs, source.settings_source) == ({"frame_stack": 3}, "config.yml")


# --------------------------------------------------------------------------- rl-zoo's tools


def test_rl_zoo_tools_on_a_missing_run_folder_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    missing = tmp_path / "nosuch"
    assert zoo.main(["enjoy", "--algo", "td3", "--env", TASK, "-f", str(missing), "-n", "2", "--no-render"]) == 2
    assert f"error: The {missing}/td3 folder was not found" in one_error_line(capsys)


def test_rl_zoo_load_from_hub_from_a_folder_is_one_line_when_it_cannot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder, logs = HUB / "td3-reach_duplo_features", tmp_path / "zoo"
    argv = ["load_from_hub", "--env", "reach_duplo_features", "-f", str(logs), "--from-folder", str(folder)]
    assert zoo.main([*argv, "--algo", "sac"]) == 2  # the folder holds td3's model
    line = one_error_line(capsys)
    assert "lacks sac-reach_duplo_features.zip" in line and "it holds td3-reach_duplo_features.zip" in line, line
    assert zoo.main(["load_from_hub", "--algo", "td3", "--env", "reach_duplo_features", "--from-folder", "nosuch"]) == 2
    assert "--from-folder 'nosuch' is not a folder" in one_error_line(capsys)
    assert zoo.main([*argv, "--algo", "td3", "--exp-id", "1"]) == 0
    assert (logs / "td3" / "reach_duplo_features_1" / "reach_duplo_features.zip").is_file()
    capsys.readouterr()
    assert zoo.main([*argv, "--algo", "td3", "--exp-id", "1"]) == 2  # rl-zoo's ValueError, not its traceback
    assert "already exists, use --force" in capsys.readouterr().err


# --------------------------------------------------------------------------- sweeps


def test_a_dry_run_into_an_unwritable_folder_is_refused_as_the_run_is(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from tests.sweep_helpers import write_sweep

    blocking = tmp_path / "a_file"
    blocking.write_text("not a folder\n")
    spec = write_sweep(tmp_path, seeds=[0])
    for extra in (["--dry-run"], []):
        assert sweep.main(["run", str(spec), "-f", str(blocking), *extra]) == 2
        assert f"{str(blocking)!r} is a file where a folder is expected" in one_error_line(capsys)
