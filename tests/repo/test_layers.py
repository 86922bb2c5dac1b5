"""The import rules between packages: the lower packages import neither the harness nor each other.

``wrappers``, ``drqv2`` and ``vpg`` import nothing from ``harness``, and none imports another;
the harness may import all three.

Two checks, as each misses what the other finds: importing every module in a fresh interpreter
shows what really loads (also through third-party code), and reading every file with ``ast``
finds imports inside functions, which run only when the function does.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

#: Each lower package and the packages it may not import.
FORBIDDEN: dict[str, tuple[str, ...]] = {
    "wrappers": ("harness", "drqv2", "vpg"),
    "drqv2": ("harness", "wrappers", "vpg"),
    "vpg": ("harness", "wrappers", "drqv2"),
}


def _modules(package: str) -> list[str]:
    return sorted(
        ".".join(path.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
        for path in (ROOT / package).rglob("*.py")
    )


def _top_level(name: str) -> str:
    return name.split(".", 1)[0]


def _imported_names(tree: ast.AST, module: str) -> list[tuple[int, str]]:
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: resolve against the module's package
                base = module.split(".")[: -node.level]
                found.append((node.lineno, ".".join([*base, node.module or ""])))
            elif node.module is not None:
                found.append((node.lineno, node.module))
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute | ast.Name)
            and (node.func.attr if isinstance(node.func, ast.Attribute) else node.func.id)
            in ("import_module", "__import__")
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
        ):
            found.append((node.lineno, node.args[0].value))
    return found


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_no_forbidden_import_statements(package: str) -> None:
    files = sorted((ROOT / package).rglob("*.py"))
    assert files, f"no modules found under {package}/"
    bad = []
    for path in files:
        module = ".".join(path.relative_to(ROOT).with_suffix("").parts)
        for line, name in _imported_names(ast.parse(path.read_text(), str(path)), module):
            if _top_level(name) in FORBIDDEN[package]:
                bad.append(f"{path.relative_to(ROOT)}:{line} imports {name}")
    assert not bad, "; ".join(bad)


def test_the_static_check_sees_lazy_and_dynamic_imports() -> None:
    # The check above must be able to fail: imports inside functions and by name count too.
    source = (
        "def f():\n    from harness.cli.errors import ConfigError\n"
        "def g():\n    import wrappers.factory\n"
        "def h():\n    importlib.import_module('harness.config.entries')\n"
    )
    names = {name for _, name in _imported_names(ast.parse(source), "drqv2.x")}
    assert names == {"harness.cli.errors", "wrappers.factory", "harness.config.entries"}


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_importing_every_module_loads_no_forbidden_package(package: str) -> None:
    modules = _modules(package)
    assert package in modules and len(modules) >= 3
    code = (
        "import importlib, sys\n"
        f"for name in {modules!r}:\n"
        "    importlib.import_module(name)\n"
        f"print(sorted(m for m in sys.modules if m.split('.')[0] in {FORBIDDEN[package]!r}))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300, check=False
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]", f"importing {package} loaded {result.stdout.strip()}"


#: Inside the harness: modules that may not import the ones named (any import, lazy ones too).
#: The run is resolved below the commands and the tuner: resolving never imports the CLI module,
#: the tuner or the experiment that trains it, and a sweep worker builds runs without the CLI.
HARNESS_BELOW: dict[str, tuple[str, ...]] = {
    "harness.run.resolved": ("harness.train", "harness.tuning.tuner", "harness.run.experiment", "harness.sweep"),
    "harness.run.tuning_flags": (
        "harness.train",
        "harness.tuning.tuner",
        "harness.run.experiment",
        "harness.run.resolved",
    ),
    "harness.run.args": (
        "harness.train",
        "harness.tuning.tuner",
        "harness.run.experiment",
        "harness.run.resolved",
        "harness.run.tuning_flags",
        "harness.run.tracking",
    ),
    "harness.config.entries": (
        "harness.train",
        "harness.tuning.tuner",
        "harness.run.experiment",
        "harness.run.resolved",
    ),
    "harness.sweeps.worker": ("harness.train", "harness.sweep"),
}


@pytest.mark.parametrize("module", sorted(HARNESS_BELOW))
def test_no_harness_module_imports_what_sits_above_it(module: str) -> None:
    # Issue 40: resolved imported train (build_parser) and tuning, which import resolved: a circle.
    path = ROOT / Path(*module.split(".")).with_suffix(".py")
    tree = ast.parse(path.read_text(), str(path))
    # Imports for type annotations only (``if TYPE_CHECKING:``) never run: no arrow.
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
            node.body = []
    bad = [
        f"{module}:{line} imports {name}"
        for line, name in _imported_names(tree, module)
        if any(name == above or name.startswith(above + ".") for above in HARNESS_BELOW[module])
    ]
    assert not bad, "; ".join(bad)


#: The harness's folders from the bottom up: a module imports only from its own folder or one
#: below (type-only imports too: they are arrows of the picture a reader sees). The top-level
#: modules are the commands; ``harness._moved`` keeps the old import paths and imports nothing.
FOLDERS = ("_moved", "cli", "algorithms", "records", "config", "agents", "run", "tuning", "sweeps", "report")
COMMANDS = ("train", "evaluate", "push_to_hub", "sweep", "zoo", "demo")


def _rank(module: str) -> int:
    parts = module.split(".")
    if len(parts) == 1:  # the package itself: its face, which imports only _moved
        return 0
    if parts[1] in FOLDERS:
        return FOLDERS.index(parts[1])
    if parts[1] in COMMANDS:
        return len(FOLDERS)
    raise AssertionError(f"{module}: not in a folder of FOLDERS nor a command of COMMANDS")


def test_the_harness_is_folders_by_job_with_the_commands_on_top() -> None:
    top_level = sorted(p.stem for p in (ROOT / "harness").glob("*.py") if p.stem != "__init__")
    assert top_level == sorted(("_moved", *COMMANDS)), "a module outside the folders that is no command"
    folders = sorted(p.parent.name for p in (ROOT / "harness").glob("*/__init__.py"))
    assert folders == sorted(f for f in FOLDERS if f != "_moved")
    for folder in folders:
        doc = ast.get_docstring(ast.parse((ROOT / "harness" / folder / "__init__.py").read_text()))
        assert doc, f"harness/{folder}/__init__.py says its one job in its docstring"


def test_no_import_runs_back_up_the_folders() -> None:
    bad = []
    for path in sorted((ROOT / "harness").rglob("*.py")):
        module = ".".join(path.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
        for line, name in _imported_names(ast.parse(path.read_text(), str(path)), module):
            if _top_level(name) == "harness" and name != "harness" and _rank(name) > _rank(module):
                bad.append(f"{path.relative_to(ROOT)}:{line} imports {name}")
    assert not bad, "; ".join(bad)


def test_the_folder_check_can_fail() -> None:
    tree = ast.parse("def f():\n    from harness.run import resolved\n")
    ((_, name),) = _imported_names(tree, "harness.config.entries")
    assert _rank(name) > _rank("harness.config.entries")


def test_the_tests_mirror_the_packages() -> None:
    # Each harness folder and each lower package has its folder of tests, and no test sits loose.
    tests = ROOT / "tests"
    for folder in FOLDERS[1:]:
        assert (tests / "harness" / folder).is_dir(), f"no tests/harness/{folder}/"
    for package in FORBIDDEN:
        assert (tests / package).is_dir(), f"no tests/{package}/"
    assert not sorted(tests.glob("test_*.py")), "a test file outside the mirror folders"
