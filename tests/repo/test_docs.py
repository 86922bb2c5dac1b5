"""The repository stands alone: what its docs, comments and YAML files cite is in the repository."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: Files that live outside a clone (the team's shared reference folder), and how they were cited.
OUTSIDE = re.compile(r"PROTOCOL\.md|shared/reference|\.\./shared")
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


def _tracked(*suffixes: str) -> list[Path]:
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    return [ROOT / name for name in out.splitlines() if name.endswith(suffixes) and (ROOT / name).is_file()]


def test_nothing_cites_files_outside_the_repository() -> None:
    bad = []
    for path in _tracked(".py", ".md", ".yml", ".yaml", ".toml", ".cfg", ".sh", "Makefile"):
        if path == Path(__file__).resolve():
            continue
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), start=1):
            if OUTSIDE.search(line):
                bad.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()[:80]}")
    assert not bad, "\n".join(bad)


def test_relative_markdown_links_resolve() -> None:
    broken = []
    for path in _tracked(".md"):
        for target in LINK.findall(path.read_text()):
            if re.match(r"[a-z]+://|mailto:", target):
                continue
            if not (path.parent / target).exists():
                broken.append(f"{path.relative_to(ROOT)} -> {target}")
    assert not broken, "\n".join(broken)


def test_the_check_can_fail() -> None:
    assert OUTSIDE.search("see PROTOCOL.md") and OUTSIDE.search("[paper](../shared/reference/x.tex)")
    assert LINK.findall("a [b](docs/x.md#y) and [c](https://e.org)") == ["docs/x.md", "https://e.org"]


def test_the_readme_layout_table_matches_the_tree() -> None:
    # Every top-level folder of the checkout and every harness folder has a row, every row names
    # a folder that exists, and harness's row names each of its commands.
    readme = (ROOT / "README.md").read_text()
    layout = readme.split("## Layout", 1)[1].split("\n## ", 1)[0]
    rows = re.findall(r"^\| `([^`]+)/` \|(.*)$", layout, flags=re.M)
    named = {folder for folder, _ in rows}
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    folders = {line.split("/", 1)[0] for line in tracked.splitlines() if "/" in line and not line.startswith(".")}
    assert folders <= named, f"folders without a Layout row: {sorted(folders - named)}"
    assert all((ROOT / folder).is_dir() for folder in named), "a Layout row names a folder that is gone"
    inside = {f"harness/{p.parent.name}" for p in (ROOT / "harness").glob("*/__init__.py")}
    assert inside <= named, f"harness folders without a Layout row: {sorted(inside - named)}"
    harness_row = dict(rows)["harness"]
    commands = {p.stem for p in (ROOT / "harness").glob("*.py") if not p.stem.startswith("_")}
    missing = sorted(m for m in commands if f"`{m}`" not in harness_row)
    assert not missing, f"harness commands the Layout row does not name: {missing}"


#: A new user's fresh shell: no activated environment, the system's PATH (a login shell adds
#: what the user's profile adds, as a terminal would).
FRESH_SHELL = {"HOME": str(Path.home()), "PATH": "/usr/local/bin:/usr/bin:/bin", "LANG": "C.UTF-8"}


def _section(readme: str, title: str) -> str:
    return readme.split(f"\n## {title}", 1)[1].split("\n## ", 1)[0]


def _commands(markdown: str) -> list[str]:
    # The shell commands of a section's bash blocks, continuation lines joined, comments dropped.
    commands = []
    for block in re.findall(r"```bash\n(.*?)```", markdown, flags=re.S):
        for command in block.replace("\\\n", " ").splitlines():
            command = command.split("  #", 1)[0].strip()
            if command and not command.startswith("#"):
                commands.append(command)
    return commands


def _fresh_shell(script: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        ["bash", "-lc", script], cwd=ROOT, env=FRESH_SHELL, capture_output=True, text=True, timeout=300
    )


def test_the_readme_commands_after_set_up_work_in_a_fresh_shell() -> None:
    # Issue 41: after `make demo`, the README's next command failed (ModuleNotFoundError) because
    # it never said to activate .venv. The set-up section's commands after `make` (which the
    # test does not redo: it installs packages), then the Training section's first command with
    # --help (parsed, not run), as written, in one fresh login shell from the repository root.
    if not (ROOT / ".venv" / "bin" / "python").is_file():
        pytest.skip("no .venv in this checkout (make setup creates it)")
    readme = (ROOT / "README.md").read_text()
    after_setup = [c for c in _commands(_section(readme, "Set-up")) if not c.startswith("make ")]
    assert after_setup, "the Set-up section shows no command to run after set-up"
    first_training = _commands(_section(readme, "Training"))[0]
    assert first_training.startswith("python -m harness.train "), first_training
    script = "\n".join(["set -e", *after_setup, f"{first_training} --help"])
    result = _fresh_shell(script)
    assert result.returncode == 0, f"{script}\n{result.stderr[-2000:]}"
    assert result.stdout.count("usage: python -m harness.train") == 2, result.stdout[-2000:]


def test_the_fresh_shell_check_can_fail() -> None:
    # Without the activation line the same shell has no project environment: the README test
    # above fails when the README loses that line.
    probe = _fresh_shell("python -m harness.train --help")
    if probe.returncode == 0:
        pytest.skip("this machine's login shell has the project's packages outside .venv")
    assert "ModuleNotFoundError" in probe.stderr or "not found" in probe.stderr, probe.stderr[-2000:]


def _build_site(project: Path, out: Path) -> subprocess.CompletedProcess[str]:
    # make docs' build (mkdocs.yml of ``project``), into ``out``.
    import sys

    command = [sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(out)]
    return subprocess.run(command, cwd=project, capture_output=True, text=True, timeout=300)


def test_the_documentation_site_builds_strictly(tmp_path: Path) -> None:
    # make docs: every page in the nav, every internal link and anchor resolving, the API
    # reference rendered from the docstrings; mkdocs --strict turns each warning into a failure.
    result = _build_site(ROOT, tmp_path / "site")
    assert result.returncode == 0, result.stderr[-3000:]
    api = (tmp_path / "site" / "api" / "harness" / "index.html").read_text()
    assert "harness.run.resolved.resolve" in api and "harness.algorithms.registry.AlgoSpec" in api


def test_the_site_check_can_fail(tmp_path: Path) -> None:
    # A copy of the site's sources with one broken link: the strict build must refuse it.
    import shutil

    shutil.copytree(ROOT / "docs", tmp_path / "docs")
    shutil.copy(ROOT / "mkdocs.yml", tmp_path / "mkdocs.yml")
    page = tmp_path / "docs" / "tasks.md"
    page.write_text(page.read_text() + "\nSee [the missing page](no_such_page.md).\n")
    config = (tmp_path / "mkdocs.yml").read_text().replace("paths: [.]", f"paths: [{ROOT}]")
    (tmp_path / "mkdocs.yml").write_text(config)
    result = _build_site(tmp_path, tmp_path / "site")
    assert result.returncode != 0 and "no_such_page.md" in result.stderr
