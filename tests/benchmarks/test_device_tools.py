"""The GPU check's helpers that run here: the device pack's wheel trimming and the learning check."""

from __future__ import annotations

import base64
import hashlib
import importlib.util
import sys
import zipfile
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from tests.harness.report.test_report import _drqv2_run

ROOT = Path(__file__).resolve().parents[2]


def benchmark(name: str) -> ModuleType:
    """A script of ``benchmarks/`` as a module (the folder is not a package)."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" / f"{name}.py")
    if spec is None or spec.loader is None:
        raise ImportError(name)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def test_a_trimmed_wheel_keeps_the_rest_and_a_record_that_matches_it(tmp_path: Path) -> None:
    pack = benchmark("device_pack")
    wheel = tmp_path / "demo-1.0-py3-none-any.whl"
    files = {
        "demo/__init__.py": b"x = 1\n",
        "demo/assets/big.xml": b"<mujoco/>" * 1000,
        "demo/keep/small.xml": b"<mujoco/>",
    }
    with zipfile.ZipFile(wheel, "w") as archive:
        for name, data in files.items():
            archive.writestr(name, data)
        archive.writestr("demo-1.0.dist-info/RECORD", "stale\n")
    before, after = pack.trim_wheel(wheel, ("demo/assets/",))
    assert after < before
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
        record = archive.read("demo-1.0.dist-info/RECORD").decode().splitlines()
        assert names == {"demo/__init__.py", "demo/keep/small.xml", "demo-1.0.dist-info/RECORD"}
        for line in record[:-1]:
            name, digest, size = line.split(",")
            data = archive.read(name)
            expected = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
            assert digest == f"sha256={expected}" and int(size) == len(data)
        assert record[-1] == "demo-1.0.dist-info/RECORD,,"


def test_the_device_pack_never_carries_the_images_torch() -> None:
    pack = benchmark("device_pack")
    for name in ("torch", "triton", "nvidia-cudnn-cu13", "cuda-bindings"):
        assert pack.TORCH.match(name)
    assert not pack.TORCH.match("torchmetrics") and "huggingface-hub" not in pack.IMAGE_HAS


def test_learning_check_sets_a_run_beside_the_reference(tmp_path: Path, capsys: Any) -> None:
    check = benchmark("learning_check")
    folder = _drqv2_run(tmp_path / "logs", 0)
    assert check.main([str(folder), "--out", str(tmp_path / "learning.png")]) == 0
    out = capsys.readouterr().out
    # The run's one evaluation at agent step 1000 is frame 2000; the reference's mean there lies
    # between its 0 and 20k points.
    assert "| 2000 | 1.0 |" in out and "settings: the reference's" in out
    assert (tmp_path / "learning.png").read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(SystemExit, match="no run with evaluations"):
        check.main([str(tmp_path)])
