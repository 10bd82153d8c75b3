"""The table, the toy blocks, the named positions and the two tasks, in millimetres.

The thesis's text stops before the chapter that describes its blocks, so the figures here
are our choice, made to be realistic for wooden toy blocks in front of a NAO robot:

- Blocks are beech wood (density about 0.7 g/cm^3), 40 mm deep. Red and blue are 40 x 40 mm
  cubes (45 g); green is a double block, 80 x 40 mm (90 g), long enough to lie across red
  and blue standing side by side in the 3-block task.
- Friction wood on wood mu = 0.4 (static and kinetic in pymunk's Coulomb model); blocks hardly
  bounce (restitution 0.05).
- The table top is the line y = 0; x = 0 is the centre of the table; x grows to the right and
  y upwards. The named positions (:data:`petri_imitation.states.LOCATIONS`) sit at
  L = -100, CL = -22, C = 0, CR = +22, R = +100 mm: CL and CR are the two halves of the
  centre, 4 mm apart edge to edge for two 40 mm blocks, within reach of a NAO arm.

Tasks (thesis 5.3; METHOD.md section "Facts recovered"):

- ``two_blocks``: red starts at L, blue at R; red is moved to C, then blue onto red at C.
- ``three_blocks``: red starts at L, blue at R, green lies at x = +165 mm (nearest named
  position R, beside blue); red goes to CL and blue to CR in either order (the parallel
  part), then green onto both at C (the sequential part).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from ..states import LOCATIONS, TABLE, ObjectState
from .errors import WorldError

__all__ = [
    "BlockSpec",
    "Placement",
    "TaskDefinition",
    "BLOCKS",
    "LOCATION_X_MM",
    "PALETTE",
    "WOOD_DENSITY_G_PER_MM3",
    "WOOD_FRICTION",
    "BLOCK_RESTITUTION",
    "BLOCK_DEPTH_MM",
    "TABLE_HALF_WIDTH_MM",
    "TASKS",
    "location_x",
    "nearest_location",
    "task",
]

WOOD_DENSITY_G_PER_MM3 = 0.7e-3
"""Beech wood, 0.7 g/cm^3."""
BLOCK_DEPTH_MM = 40.0
"""Depth of every block (perpendicular to the camera's view); it only sets the mass."""
WOOD_FRICTION = 0.4
"""Coulomb friction coefficient of wood on wood (and of a block on the table)."""
BLOCK_RESTITUTION = 0.05
TABLE_HALF_WIDTH_MM = 300.0
"""The table runs from x = -300 to +300 mm."""

LOCATION_X_MM: Mapping[str, float] = {"L": -100.0, "CL": -22.0, "C": 0.0, "CR": 22.0, "R": 100.0}
"""x of each named position in mm (block centre when standing there)."""


@dataclass(frozen=True)
class BlockSpec:
    """One toy block: ``name`` (its colour), ``width_mm`` x ``height_mm``, ``rgb`` colour (0-255)."""

    name: str
    width_mm: float
    height_mm: float
    rgb: tuple[int, int, int]

    @property
    def mass_g(self) -> float:
        """Mass in grams from the wood density and :data:`BLOCK_DEPTH_MM`."""
        return self.width_mm * self.height_mm * BLOCK_DEPTH_MM * WOOD_DENSITY_G_PER_MM3


BLOCKS: Mapping[str, BlockSpec] = {
    "red": BlockSpec("red", 40.0, 40.0, (200, 30, 30)),
    "green": BlockSpec("green", 80.0, 40.0, (30, 160, 50)),
    "blue": BlockSpec("blue", 40.0, 40.0, (30, 60, 200)),
}
"""The toy blocks by name (see the module docstring for the choice of sizes)."""


PALETTE: Mapping[str, tuple[int, int, int]] = {
    "red": (200, 30, 30), "yellow": (215, 190, 20), "green": (30, 160, 50), "cyan": (20, 170, 190),
    "blue": (30, 60, 200), "magenta": (190, 40, 170),
}
"""Paint for toy blocks of distinct colours, hues at least 55 degrees apart (red, yellow, green, cyan,
blue, magenta): what the world paints; the robot is not told these colours."""


@dataclass(frozen=True)
class Placement:
    """One step of a task: put ``block`` at ``location`` on ``onto`` (block names; empty = the table)."""

    block: str
    location: str
    onto: tuple[str, ...] = ()

    def goal_state(self) -> ObjectState:
        """The block's state after a good placement."""
        support = "+".join(sorted(self.onto)) if self.onto else TABLE
        return ObjectState(self.block, self.location, support, aligned=True)


@dataclass(frozen=True)
class TaskDefinition:
    """A block task: the start x of each block (on the table), and its steps.

    ``steps`` is a tuple of stages; the placements inside one stage may be done in any
    order (the parallel part of a task), stages follow each other (the sequential part).
    """

    name: str
    initial_x_mm: Mapping[str, float]
    steps: tuple[tuple[Placement, ...], ...]
    description: str = ""
    blocks: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "blocks", tuple(self.initial_x_mm))
        for stage in self.steps:
            for placement in stage:
                if placement.block not in self.initial_x_mm:
                    raise WorldError(f"task {self.name!r}: step block {placement.block!r} has no start position")

    def initial_scene(self) -> dict[str, ObjectState]:
        """Each block's state at the start (on the table, at the nearest named position)."""
        return {b: ObjectState(b, nearest_location(x), TABLE) for b, x in self.initial_x_mm.items()}

    def goal_scene(self) -> dict[str, ObjectState]:
        """Each block's state when the task is done."""
        scene = self.initial_scene()
        for stage in self.steps:
            for placement in stage:
                scene[placement.block] = placement.goal_state()
        return scene

    def orders(self) -> list[list[Placement]]:
        """Every sequence of placements that performs the task (permutations inside each stage)."""
        import itertools

        sequences: list[list[Placement]] = [[]]
        for stage in self.steps:
            sequences = [seq + list(perm) for seq in sequences for perm in itertools.permutations(stage)]
        return sequences


TASKS: Mapping[str, TaskDefinition] = {
    "two_blocks": TaskDefinition(
        "two_blocks",
        {"red": LOCATION_X_MM["L"], "blue": LOCATION_X_MM["R"]},
        ((Placement("red", "C"),), (Placement("blue", "C", ("red",)),)),
        "red from L to the centre, then blue from R on top of red",
    ),
    "three_blocks": TaskDefinition(
        "three_blocks",
        {"red": LOCATION_X_MM["L"], "blue": LOCATION_X_MM["R"], "green": 165.0},
        (
            (Placement("red", "CL"), Placement("blue", "CR")),
            (Placement("green", "C", ("blue", "red")),),
        ),
        "red from L to CL and blue from R to CR in either order, then green across both at C",
    ),
}


def task(name: str) -> TaskDefinition:
    """The task called ``name`` (``"two_blocks"`` or ``"three_blocks"``)."""
    try:
        return TASKS[name]
    except KeyError:
        raise WorldError(f"unknown task {name!r}; known: {', '.join(TASKS)}") from None


def location_x(location: str) -> float:
    """x in mm of a named position; :class:`WorldError` for an unknown name."""
    try:
        return LOCATION_X_MM[location]
    except KeyError:
        raise WorldError(f"unknown location {location!r}; known: {', '.join(LOCATIONS)}") from None


def nearest_location(x_mm: float) -> str:
    """The named position nearest to ``x_mm`` (ties go to the first in :data:`LOCATIONS`)."""
    if not math.isfinite(x_mm):
        raise WorldError(f"x = {x_mm!r} mm is not a finite position")
    return min(LOCATIONS, key=lambda name: abs(LOCATION_X_MM[name] - x_mm))
