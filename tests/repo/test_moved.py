"""The import paths of before the folders by job still work, as the same modules (issue 40)."""

from __future__ import annotations

import importlib
import re
import subprocess
import sys
from pathlib import Path

import pytest

from harness._moved import MOVED

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("old", sorted(MOVED))
def test_an_old_path_is_the_module_it_moved_to(old: str) -> None:
    assert importlib.import_module(old) is importlib.import_module(MOVED[old])


def test_the_old_paths_plug_ins_use_work_in_a_fresh_interpreter() -> None:
    # As a plug-in written before the move imports them, before anything else of the harness.
    code = (
        "from harness import registry, rules\n"
        "from harness.errors import ConfigError\n"
        "from harness.samplers import Space, sample_sac\n"
        "from harness.config import materialize, resolve_hyperparams, validate_hyperparams\n"
        "from harness.tuning import trials_table\n"
        "from harness.agents import wrapper_kwargs\n"
        "import harness.algorithms.registry as new\n"
        "assert registry is new and ConfigError.__module__ == 'harness.cli.errors'\n"
        "assert registry.__spec__.name == 'harness.algorithms.registry'\n"
        "print('ok')\n"
    )
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=False)
    assert result.stdout.strip() == "ok", result.stderr


def test_a_name_no_module_had_is_still_an_attribute_error() -> None:
    import harness.config

    with pytest.raises(AttributeError, match="has no attribute 'no_such_name'"):
        _ = harness.config.no_such_name
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("harness.no_such_module")


def test_the_project_itself_uses_only_the_new_paths() -> None:
    # The old paths are for code outside the project; inside it, each module has one name.
    old = re.compile(r"\b(" + "|".join(re.escape(name) for name in MOVED) + r")\b(?![.\w])")
    files = subprocess.run(["git", "ls-files", "*.py"], cwd=ROOT, capture_output=True, text=True, check=True)
    bad = []
    for name in files.stdout.split():
        if name in ("harness/_moved.py", "tests/repo/test_moved.py") or not (ROOT / name).is_file():
            continue
        for number, line in enumerate((ROOT / name).read_text().splitlines(), 1):
            if old.search(line) and "import" in line:
                bad.append(f"{name}:{number}: {line.strip()}")
    assert not bad, "; ".join(bad[:10])
