"""One boundary for every CLI (issue 42, point 3): file-system errors and broken plug-ins are one line.

``harness.cli.errors.run_cli`` turned only the project's own errors into one ``error:`` line and exit
code 2; an ``OSError`` (an unwritable output, a file where a folder is expected) and anything a
plug-in's module raises while it is imported came out as tracebacks. Each case here was one.
"""

from __future__ import annotations

import os
import subprocess
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

from harness import evaluate, push_to_hub, sweep, train
from harness.cli.errors import ConfigError, check_output_file, os_error_line, run_cli
from harness.report import cli as report
from tests.cli_run import run_module
from tests.harness.test_no_data_loss import fake_sweep_run, fake_train_run, hashes
from tests.sweep_helpers import ROOT, write_sweep

TASK = "reach_site_features"
COMMITTED = ROOT / "results" / "cpu_features" / "runs" / "cpu_features"


def _raise(exc: BaseException) -> Callable[[], None]:
    def body() -> None:
        raise exc

    return body


def one_error_line(capsys: pytest.CaptureFixture[str]) -> str:
    """The single ``error:`` line on stderr."""
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    return err[0]


# --------------------------------------------------------------------------- OSError


def test_an_os_error_is_one_line_naming_the_path(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # Permission bits do not stop root (the test machines' user): the errors are raised by hand.
    assert run_cli(_raise(PermissionError(13, "Permission denied", "/ro/result.json"))) == 2
    assert one_error_line(capsys) == "error: '/ro/result.json': Permission denied"
    assert run_cli(_raise(OSError(28, "No space left on device"))) == 2
    assert one_error_line(capsys) == "error: OSError: No space left on device"
    assert run_cli(_raise(OSError(18, "Invalid cross-device link", "/a", None, "/b"))) == 2
    assert one_error_line(capsys) == "error: '/a' -> '/b': Invalid cross-device link"
    blocking = tmp_path / "a_file"
    blocking.write_text("")
    with pytest.raises(NotADirectoryError) as not_a_folder:
        (blocking / "sub" / "out.json").parent.mkdir(parents=True)
    expected = f"{str(blocking / 'sub')!r}: {str(blocking)!r} is a file where a folder is expected"
    assert os_error_line(not_a_folder.value) == expected
    with pytest.raises(FileExistsError) as exists:
        blocking.mkdir(parents=True, exist_ok=True)
    assert os_error_line(exists.value) == f"{str(blocking)!r} is a file where a folder is expected"
    with pytest.raises(IsADirectoryError) as is_a_folder:
        tmp_path.read_text()
    assert os_error_line(is_a_folder.value) == f"{str(tmp_path)!r} is a folder where a file is expected"


def test_a_bug_still_propagates() -> None:
    with pytest.raises(ZeroDivisionError):
        run_cli(lambda: 1 / 0)


def test_check_output_file_says_what_stands_in_the_way(tmp_path: Path) -> None:
    (tmp_path / "a_file").write_text("")
    assert check_output_file("--json", tmp_path / "new" / "deeper" / "r.json") == tmp_path / "new" / "deeper" / "r.json"
    with pytest.raises(ConfigError, match=r"--json '.*a_file/r.json': '.*a_file' is a file where a folder is expected"):
        check_output_file("--json", tmp_path / "a_file" / "r.json")
    with pytest.raises(ConfigError, match="is a folder; give a file name"):
        check_output_file("--json", tmp_path)


def _fake_run(tmp_path: Path) -> Path:
    return fake_train_run(tmp_path / "logs").parent.parent


def _fake_sweep(tmp_path: Path) -> Path:
    fake_sweep_run(tmp_path / "logs" / "tiny", "done", {"seed": 0})
    return write_sweep(tmp_path, seeds=[0])


#: (command, its main, argv with {file}: a file where a folder is expected, {tmp}, {logs}, {sweep}).
CASES: list[tuple[str, Callable[[list[str]], int], list[str]]] = [
    ("evaluate --json", evaluate.main, ["--algo", "zero", "--env", TASK, "-n", "1", "--json", "{file}/r.json"]),
    ("evaluate --video", evaluate.main, ["--algo", "zero", "--env", TASK, "-n", "1", "--video", "{file}/v.mp4"]),
    ("report -o", report.main, ["-f", str(COMMITTED), "-o", "{file}/report", "--baseline-episodes", "0"]),
    ("train -f", train.main, ["--algo", "sac", "--env", TASK, "-n", "10", "-f", "{file}", "--seed", "0"]),
    ("push_to_hub --output-dir", push_to_hub.main,
     ["--algo", "td3", "--env", TASK, "-f", "{logs}", "--repo-id", "me/x", "--output-dir", "{file}/hub", "--offline"]),
    ("sweep collect --to", sweep.main, ["collect", "{sweep}", "-f", "{logs}", "--to", "{file}"]),
]  # fmt: skip


@pytest.mark.parametrize(("name", "main", "argv"), CASES, ids=[c[0] for c in CASES])
def test_a_file_where_a_folder_is_expected_is_one_line(
    name: str, main: Callable[[list[str]], int], argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocking = tmp_path / "a_file"
    blocking.write_text("not a folder\n")
    names = {"file": str(blocking), "tmp": str(tmp_path), "logs": str(tmp_path / "logs"), "sweep": ""}
    if name.startswith("push_to_hub"):
        _fake_run(tmp_path)
    if name.startswith("sweep"):
        names["sweep"] = str(_fake_sweep(tmp_path))
    before = hashes(tmp_path)
    assert main([a.format(**names) for a in argv]) == 2, name
    line = one_error_line(capsys)
    assert f"{str(blocking)!r} is a file where a folder is expected" in line, line
    assert hashes(tmp_path) == before, "nothing written"
    if name.startswith("evaluate"):
        assert "returns:" not in capsys.readouterr().out, "refused before the episodes are played"


# --------------------------------------------------------------------------- plug-ins


def make_dist(site: Path, entry_points: dict[str, dict[str, str]], modules: dict[str, str]) -> None:
    """An installed-looking distribution ``broken-plugin 1.0``: modules of package ``plugsix`` and entry points."""
    (site / "plugsix").mkdir()
    (site / "plugsix" / "__init__.py").write_text("")
    for name, text in modules.items():
        (site / "plugsix" / f"{name}.py").write_text(text)
    info = site / "broken_plugin-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: broken-plugin\nVersion: 1.0\n")
    lines = [
        line for group, eps in entry_points.items() for line in (f"[{group}]", *(f"{k} = {v}" for k, v in eps.items()))
    ]
    (info / "entry_points.txt").write_text("\n".join(lines) + "\n")


def _cli(site: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return run_module(*args, env={**env, "PYTHONPATH": str(site), "OMP_NUM_THREADS": "1"}, timeout=300)


@pytest.mark.parametrize(
    ("source", "raised"),
    [
        ("raise RuntimeError('no GPU library here')", "RuntimeError: no GPU library here"),
        ("def broken(:\n    pass\n", "SyntaxError: "),
        ("RATE = 1 / 0\n", "ZeroDivisionError: division by zero"),
    ],
    ids=["RuntimeError", "SyntaxError", "ZeroDivisionError"],
)
def test_a_plugin_algorithm_that_raises_at_import_is_one_line(source: str, raised: str, tmp_path: Path) -> None:
    make_dist(tmp_path, {"rmbench.algorithms": {"bad": "plugsix.spec:SPEC"}}, {"spec": source})
    # The command that needs the plug-in: one line naming the entry point and its distribution.
    proc = _cli(tmp_path, "harness.train", "--algo", "bad", "--env", TASK, "-f", str(tmp_path / "logs"))
    assert proc.returncode == 2, proc.stderr[-3000:]
    lines = proc.stderr.strip().splitlines()
    assert not [line for line in lines if "Traceback" in line], proc.stderr[-3000:]
    assert lines[-1].startswith(
        "error: entry point 'bad' of broken-plugin 1.0: importing 'plugsix.spec:SPEC' raised " + raised
    ), lines[-1]
    assert not (tmp_path / "logs").exists()
    # A command that does not need it runs, with a warning naming it.
    proc = _cli(tmp_path, "harness.train", "--algo", "sac", "--env", TASK, "--help")
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "PluginWarning: entry point 'bad' of broken-plugin 1.0" in proc.stderr and "; left out" in proc.stderr


def test_a_plugin_extractor_that_raises_at_import_is_one_line(tmp_path: Path) -> None:
    make_dist(
        tmp_path, {"rmbench.features_extractors": {"BadNet": "plugsix.nets:BadNet"}}, {"nets": "raise OSError('x')"}
    )
    conf = tmp_path / "conf.yml"
    entry = {"n_timesteps": 10, "policy": "MlpPolicy", "buffer_size": 100, "batch_size": 16}
    conf.write_text(yaml.safe_dump({TASK: {**entry, "policy_kwargs": {"features_extractor_class": "BadNet"}}}))
    logs = tmp_path / "logs"
    proc = _cli(tmp_path, "harness.train", "--algo", "sac", "--env", TASK, "-conf", str(conf), "-f", str(logs))
    assert proc.returncode == 2, proc.stderr[-3000:]
    lines = proc.stderr.strip().splitlines()
    # An OSError raised by the plug-in's import is the plug-in's failure, not a path's.
    expected = "error: features extractor 'BadNet' (entry point of broken-plugin 1.0): importing 'plugsix.nets:BadNet'"
    assert lines[-1].startswith(expected) and "raised OSError: x" in lines[-1], proc.stderr[-3000:]
    assert not [line for line in lines if "Traceback" in line]
    assert not logs.exists()
