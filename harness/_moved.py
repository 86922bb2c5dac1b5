"""The import paths modules had before the harness was arranged in folders by job, kept working.

``from harness import registry`` and ``from harness.errors import ConfigError`` are how plug-ins
and user scripts were written; each old path names the same module object as its new one (not
a copy), so registering an algorithm, patching a function or catching an error through either
path is the same thing. Modules that became folders (``harness.config``, ``harness.tuning``,
``harness.agents``) keep their names through the folder's ``__getattr__``.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys
from collections.abc import Callable, Sequence
from types import ModuleType
from typing import Any

#: Old module path -> the module it is now.
MOVED: dict[str, str] = {
    "harness.errors": "harness.cli.errors",
    "harness.suggest": "harness.cli.suggest",
    "harness.cli_args": "harness.cli.flags",
    "harness.devices": "harness.cli.devices",
    "harness.threads": "harness.cli.threads",
    "harness.signals": "harness.cli.signals",
    "harness.run_record": "harness.records.run_record",
    "harness.optuna_storage": "harness.records.optuna_storage",
    "harness.registry": "harness.algorithms.registry",
    "harness.algos": "harness.algorithms.classes",
    "harness.rules": "harness.algorithms.rules",
    "harness.samplers": "harness.algorithms.samplers",
    "harness.values": "harness.config.values",
    "harness.normalization": "harness.config.normalization",
    "harness.resolved": "harness.run.resolved",
    "harness.experiment": "harness.run.experiment",
    "harness.tracking": "harness.run.tracking",
    "harness.resume": "harness.run.resume",
    "harness.tuning_flags": "harness.run.tuning_flags",
    "harness.rollout": "harness.agents.rollout",
    "harness.baselines": "harness.agents.baselines",
}


class _Alias(importlib.abc.Loader):
    """Loads an old path as the module it moved to (the same object, registered under both names)."""

    def __init__(self, target: str) -> None:
        self.target = target
        self.spec: importlib.machinery.ModuleSpec | None = None

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType:
        module = importlib.import_module(self.target)
        self.spec = module.__spec__
        return module

    def exec_module(self, module: ModuleType) -> None:
        # The import system has just set the old path's spec on the module: give it back its own.
        module.__spec__ = self.spec


class _MovedFinder(importlib.abc.MetaPathFinder):
    """Finds the old paths of :data:`MOVED`."""

    def find_spec(
        self, fullname: str, path: Sequence[str] | None, target: ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname not in MOVED:
            return None
        return importlib.machinery.ModuleSpec(fullname, _Alias(MOVED[fullname]))


def install() -> None:
    """Make the old paths importable (once per interpreter)."""
    if not any(isinstance(finder, _MovedFinder) for finder in sys.meta_path):
        sys.meta_path.append(_MovedFinder())


def forward(package: str, *modules: str) -> Callable[[str], Any]:
    """A folder's ``__getattr__`` that finds the names of the module the folder was before.

    :param modules: where those names are now, searched in order.
    """

    def __getattr__(name: str) -> Any:  # noqa: N807 (the module attribute hook's name)
        if not name.startswith("__"):
            for module in modules:
                found = getattr(importlib.import_module(module), name, _MISSING)
                if found is not _MISSING:
                    return found
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    return __getattr__


_MISSING = object()
