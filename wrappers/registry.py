"""The task registry: which dm_control manipulation tasks exist and how users name them.

A task is named by its short name: ``reach_site`` is the pixel (``_vision``) variant and
``reach_site_features`` the state variant. dm_control's own name (``reach_site_vision``) and the
gymnasium id (``rmbench/reach_site-v0``) resolve to the same task.

The list is written out here rather than read from ``dm_control.manipulation`` so that it is a
spec a reader can check; ``tests/harness/algorithms/test_registry.py`` asserts it equals dm_control's tags.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from wrappers.errors import UnknownTaskError

GYM_NAMESPACE = "rmbench"


class Modality(str, enum.Enum):
    """What a task observes: camera pixels (``_vision``) or simulator state (``_features``)."""

    VISION = "vision"
    FEATURES = "features"


#: The 9 tasks of the RMBench paper (all in both variants).
PAPER_TASKS: tuple[str, ...] = (
    "place_brick",
    "place_cradle",
    "reach_duplo",
    "reach_site",
    "lift_large_box",
    "lift_brick",
    "stack_2_bricks",
    "stack_2_bricks_moveable_base",
    "reassemble_5_bricks_random_order",
)

#: dm_control's other tasks that have a ``_vision`` variant.
_EXTRA_VISION_TASKS: tuple[str, ...] = (
    "stack_3_bricks",
    "stack_2_of_3_bricks_random_order",
    "reassemble_3_bricks_fixed_order",
)

#: dm_control tasks that exist only as ``_features``.
_FEATURES_ONLY_TASKS: tuple[str, ...] = ("stack_3_bricks_random_order",)

#: Tasks whose episodes differ between two envs given the same seed: none. shimmy marks
#: reassemble_5_bricks_random_order nondeterministic because it seeds the random state after
#: the task is built, and that task draws its brick order at construction. We build the task
#: with the seed (``manipulation.load(name, seed=seed)``), which makes it deterministic;
#: ``tests/wrappers/test_tasks.py::test_seeding`` checks every task, across processes too.
NONDETERMINISTIC_BASES: frozenset[str] = frozenset()


@dataclass(frozen=True)
class TaskSpec:
    """One registered task.

    :param base: the task without a modality suffix, e.g. ``reach_site``.
    :param modality: pixels or state.
    """

    base: str
    modality: Modality

    @property
    def name(self) -> str:
        """The short name users type: ``reach_site`` or ``reach_site_features``."""
        return self.base if self.modality is Modality.VISION else f"{self.base}_features"

    @property
    def dm_control_name(self) -> str:
        """The name ``dm_control.manipulation.load`` takes, e.g. ``reach_site_vision``."""
        return f"{self.base}_{self.modality.value}"

    @property
    def gym_id(self) -> str:
        """The gymnasium id, e.g. ``rmbench/reach_site-v0``."""
        return f"{GYM_NAMESPACE}/{self.name}-v0"

    @property
    def in_paper(self) -> bool:
        """Whether RMBench reports this task (in its pixel form)."""
        return self.base in PAPER_TASKS

    @property
    def nondeterministic(self) -> bool:
        """Whether equal seeds fail to give equal episodes (dm_control's own behaviour)."""
        return self.base in NONDETERMINISTIC_BASES


def _build_registry() -> dict[str, TaskSpec]:
    vision = PAPER_TASKS + _EXTRA_VISION_TASKS
    specs = [TaskSpec(base, Modality.VISION) for base in vision]
    specs += [TaskSpec(base, Modality.FEATURES) for base in vision + _FEATURES_ONLY_TASKS]
    return {spec.name: spec for spec in specs}


#: Every task by short name: 12 vision and 13 features tasks.
TASKS: dict[str, TaskSpec] = _build_registry()

_ALIASES: dict[str, TaskSpec] = {
    alias: spec for spec in TASKS.values() for alias in (spec.name, spec.dm_control_name, spec.gym_id)
}


def resolve_task(name: str) -> TaskSpec:
    """Return the task a user named, by short name, dm_control name or gymnasium id.

    :raises UnknownTaskError: with the closest short names when ``name`` is not registered.
    """
    spec = _ALIASES.get(name)
    if spec is None:
        raise UnknownTaskError(name, TASKS)
    return spec


def tasks(modality: Modality | None = None, paper_only: bool = False) -> list[TaskSpec]:
    """List registered tasks, optionally only one modality or only the paper's nine.

    :param modality: keep only this modality.
    :param paper_only: keep only the paper's tasks.
    """
    return [
        spec
        for spec in TASKS.values()
        if (modality is None or spec.modality is modality) and (not paper_only or spec.in_paper)
    ]
