"""Shared test configuration.

``wrappers`` is imported first on purpose: it chooses ``MUJOCO_GL`` and the torch/dm_control
import order before any test module touches dm_control.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest

import wrappers  # noqa: F401


def pytest_configure(config: pytest.Config) -> None:
    """Each test session (each xdist worker) gets its own empty baseline cache.

    Baselines cached by an earlier session or by the user's reports would let a test pass
    without playing the episodes it means to check (``harness.agents.baselines.cached_baseline``).
    """
    os.environ["RMBENCH_CACHE_DIR"] = tempfile.mkdtemp(prefix="rmbench-test-cache-")


@pytest.fixture
def offline_hub(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty Hugging Face hub cache with the network switched off (fill it with tests.hub_cache)."""
    import huggingface_hub.constants

    cache = tmp_path / "hub-cache"
    cache.mkdir()
    monkeypatch.setattr(huggingface_hub.constants, "HF_HUB_OFFLINE", True)
    monkeypatch.setattr(huggingface_hub.constants, "HF_HUB_CACHE", str(cache))
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    return cache


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Skip ``gpu`` tests where torch sees no CUDA device (setup.cfg's marker says so)."""
    import torch

    if torch.cuda.is_available():
        return
    skip = pytest.mark.skip(reason="needs a CUDA device (torch.cuda.is_available() is False)")
    for item in items:
        if "gpu" in item.keywords:
            item.add_marker(skip)
