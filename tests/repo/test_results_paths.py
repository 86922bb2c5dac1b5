"""Committed results name no local paths: records are published, and a path says nothing elsewhere."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

RESULTS = Path(__file__).resolve().parents[2] / "results"
TEXT_SUFFIXES = (".yml", ".yaml", ".json", ".txt", ".md", ".csv")
#: Home, work and temp folders of Linux and macOS, and Windows drive letters (``C:\``, ``d:/``).
LOCAL_PATH = re.compile(r"(?<![\w.~])/(?:work|home|root|tmp|Users)/|(?<![A-Za-z0-9])[A-Za-z]:[\\/](?=[\w.\\/])")


def _text_files() -> list[Path]:
    return sorted(p for p in RESULTS.rglob("*") if p.is_file() and p.suffix in TEXT_SUFFIXES)


@pytest.mark.parametrize(
    ("text", "local"),
    [
        ("hyperparams_file: /work/main/hyperparams/default/td3.yml", True),
        ("log: /tmp/SB3-2024", True),
        ('"C:\\Users\\me\\run"', True),
        ("path d:/data/x", True),
        ("hyperparams_file: hyperparams/default/td3.yml", False),
        ("url: https://huggingface.co/x/y", False),
        ("time 12:30/45", False),
    ],
)
def test_the_pattern(text: str, local: bool) -> None:
    assert bool(LOCAL_PATH.search(text)) is local


def test_results_hold_no_absolute_local_paths() -> None:
    files = _text_files()
    assert files, f"no text files under {RESULTS}"
    offenders = []
    for path in files:
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            if LOCAL_PATH.search(line):
                offenders.append(f"{path.relative_to(RESULTS)}:{number}: {line.strip()[:120]}")
    assert not offenders, "\n".join(offenders)
