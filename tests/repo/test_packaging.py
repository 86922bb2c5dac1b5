"""The wheel: a plain (not editable) install trains from any directory."""

from __future__ import annotations

import os
import shutil
import site
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
#: What a checkout holds beside the sources: never part of a build.
_NOT_SOURCES = shutil.ignore_patterns(
    ".git",
    ".venv",
    "results",
    "logs",
    "build",
    "dist",
    "*.egg-info",
    "__pycache__",
    ".mypy_cache",
    ".ruff_cache",
    ".pytest_cache",
    ".hypothesis",
)


def _run(args: list[str], cwd: Path, env: dict[str, str] | None = None) -> str:
    result = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, f"{' '.join(args)}\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}"
    return result.stdout


def _fresh_venv(root: Path, wheel: Path) -> Path:
    """A venv holding only ``wheel``, borrowing this interpreter's installed dependencies.

    The dependencies come through a ``.pth`` line per site-packages folder: Python adds those
    folders to ``sys.path`` but processes no ``.pth`` file inside them, so the development
    install's editable finder (which maps ``harness`` to a checkout) stays out.
    """
    venv = root / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", str(venv)], cwd=root)
    python = venv / "bin" / "python"
    # Installed before the .pth exists: pip would otherwise see the development install's
    # rmbench-sb3 of the same version and call it satisfied.
    _run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "-q", "--no-deps", "--no-index", str(wheel)],
        root,
    )
    purelib = _run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], cwd=root)
    borrowed = dict.fromkeys(
        [*site.getsitepackages(), sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]]
    )
    (Path(purelib.strip()) / "borrowed_dependencies.pth").write_text("".join(f"{p}\n" for p in borrowed))
    return python


@pytest.mark.slow
def test_wheel_installs_and_trains_from_another_directory(tmp_path: Path) -> None:
    # Built from a copy: setuptools writes build/ and *.egg-info beside the sources it builds.
    source = tmp_path / "source"
    shutil.copytree(REPO, source, ignore=_NOT_SOURCES)
    dist = tmp_path / "dist"
    _run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w", str(dist), "."], source
    )
    (wheel,) = dist.glob("rmbench_sb3-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    bundled = sorted(p.relative_to(REPO).as_posix() for p in (REPO / "hyperparams").glob("*/*.yml"))
    assert bundled and set(bundled) <= names, sorted(set(bundled) - names)

    python = _fresh_venv(tmp_path, wheel)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    where = _run(
        [str(python), "-c", "import harness, hyperparams; print(harness.__file__, hyperparams.__file__)"],
        elsewhere,
        env,
    )
    venv = python.parent.parent.resolve()
    for module_file in where.split():
        assert Path(module_file).resolve().is_relative_to(venv), f"{module_file} is not the wheel's (under {venv})"

    train = [str(python), "-m", "harness.train", "--algo", "td3", "--env", "reach_site_features", "-n", "300"]
    train += ["--eval-freq", "300", "--eval-episodes", "1", "-f", "logs", "--seed", "0", "--verbose", "0"]
    train += ["--num-threads", "1", "-params", "learning_starts:100", "buffer_size:1000", "batch_size:16"]
    _run([*train, "policy_kwargs:{net_arch: [8]}"], elsewhere, env)
    run = elsewhere / "logs" / "td3" / "reach_site_features_1"
    for name in ("reach_site_features.zip", "evaluations.npz", "0.monitor.csv", "reach_site_features/config.yml"):
        assert (run / name).is_file(), name
    record = yaml.safe_load((run / "reach_site_features" / "run.yml").read_text())
    assert record["status"] == "finished" and record["num_timesteps"] >= 300
    assert record["hyperparams_file"] == "hyperparams/default/td3.yml"
    assert record["git"] == {"commit": None, "dirty": None}, "a wheel install is not a checkout"
