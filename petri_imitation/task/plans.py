"""Symbolic demonstrations from plans: the scenes a sequence of placements goes through.

A *placement* puts one block into a new object state (``Placement.goal_state()`` of the
world's task definitions, or any object with ``block`` and ``goal_state()``). Used to
demonstrate tasks without the world (tests, the symbolic mode) and to write larger
block-stacking tasks from plans.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol

from ..states import ObjectState
from .errors import TaskError
from .events import Observation, symbolic_observation
from .tasknet import TaskNet

__all__ = ["PlacementLike", "definition_task_net", "plan_scenes", "plan_observation", "task_observations"]


class PlacementLike(Protocol):
    """Anything with a ``block`` name and the block's ``goal_state()`` after placing it."""

    block: str

    def goal_state(self) -> ObjectState: ...


def plan_scenes(initial: Mapping[str, ObjectState],
                placements: Sequence[PlacementLike]) -> list[dict[str, ObjectState]]:
    """The scene before the plan and after each placement."""
    scenes = [dict(initial)]
    for k, placement in enumerate(placements):
        if placement.block not in initial:
            raise TaskError(f"plan step {k} places {placement.block!r}, which is not in the scene")
        scene = dict(scenes[-1])
        scene[placement.block] = placement.goal_state()
        scenes.append(scene)
    return scenes


def plan_observation(initial: Mapping[str, ObjectState], placements: Sequence[PlacementLike],
                     location_x_mm: Mapping[str, float], *, name: str = "demonstration",
                     block_height_mm: float = 40.0) -> Observation:
    """A symbolic observation of a plan: scenes, and smooth arcs between the locations' x (mm)."""
    positions = {loc: (float(x), block_height_mm / 2) for loc, x in location_x_mm.items()}
    return symbolic_observation(plan_scenes(initial, placements), positions, name=name)


def task_observations(task: Any, location_x_mm: Mapping[str, float]) -> list[Observation]:
    """One symbolic observation per order of a world task definition (``task.orders()``)."""
    return [plan_observation(task.initial_scene(), order, location_x_mm, name=f"{task.name}-{k + 1}")
            for k, order in enumerate(task.orders())]


def definition_task_net(task: Any, location_x_mm: Mapping[str, float] | None = None) -> TaskNet:
    """The task net of a task definition of the catalogue (:data:`petri_imitation.world.layout.TASKS`),
    learned from its symbolic demonstrations, one per order; it keeps ``location_x_mm``
    (default: the built-in layout's) as the positions it places blocks at.

    >>> from petri_imitation.world.layout import TASKS
    >>> task = definition_task_net(TASKS["three_blocks"])
    >>> task.net.transition_ids, task.goal
    (('t1', 't2', 't3'), ('blue_CR_table', 'green_C_blue+red', 'red_CL_table'))
    """
    from ..world.layout import LOCATION_X_MM
    from .merging import learn_task

    positions = dict(LOCATION_X_MM if location_x_mm is None else location_x_mm)
    return learn_task(task_observations(task, positions), name=task.name, positions_mm=positions)
