"""Scripted demonstrations of 3, 4 and 5 blocks of distinct colours in the real 2D world, filmed at 6 fps.

Used by the perceiver tests; the truth (``world.truth``) is read here and in the tests only,
for scoring, never by the perceiver.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from petri_imitation.embodiment.protocols import Frame
from petri_imitation.world.camera import Camera
from petri_imitation.world.demonstrator import Demonstrator, task_world
from petri_imitation.world.episode import Episode, EpisodeRecorder
from petri_imitation.world.layout import BLOCKS, BlockSpec, Placement, TaskDefinition

SPECS = dict(BLOCKS) | {
    "yellow": BlockSpec("yellow", 40.0, 40.0, (220, 200, 30)),
    "purple": BlockSpec("purple", 40.0, 40.0, (140, 40, 200)),
}
"""The built-in red, green (80 mm long) and blue blocks, and two more colours."""

TASKS = {
    3: TaskDefinition(
        "tower3",
        {"red": -100.0, "blue": 100.0, "yellow": 165.0},
        ((Placement("red", "C"),), (Placement("blue", "C", ("red",)),), (Placement("yellow", "C", ("blue",)),)),
        "a tower of three at the centre",
    ),
    4: TaskDefinition(
        "bridge4",
        {"red": -100.0, "blue": 100.0, "green": 165.0, "yellow": -165.0},
        (
            (Placement("red", "CL"), Placement("blue", "CR")),
            (Placement("green", "C", ("blue", "red")),),
            (Placement("yellow", "C", ("green",)),),
        ),
        "red and blue side by side, green across them, yellow on green",
    ),
    5: TaskDefinition(
        "bridge5",
        {"red": -100.0, "blue": 100.0, "green": 165.0, "yellow": -165.0, "purple": -215.0},
        (
            (Placement("red", "CL"), Placement("blue", "CR")),
            (Placement("green", "C", ("blue", "red")),),
            (Placement("yellow", "C", ("green",)),),
            (Placement("purple", "L"),),
        ),
        "the 4-block bridge, then purple from the far left to L",
    ),
}


@dataclass
class Demonstration:
    """A filmed demonstration: the episode (frames with the truth beside them) and its task."""

    task: TaskDefinition
    episode: Episode

    def frames(self) -> list[Frame]:
        """The camera frames as the robot's sensor gives them."""
        return [Frame(f.index, f.time_s, f.image) for f in self.episode.frames]

    def images(self) -> list[np.ndarray]:
        return [f.image for f in self.episode.frames]

    def truly_still(self) -> np.ndarray:
        """Shape (F,): the world rests and no hand moved since the frame before (truth, for scoring)."""
        ep = self.episode
        flags = np.zeros(len(ep), dtype=bool)
        for k in range(1, len(ep)):
            hands_still = all(
                np.allclose(ep.hand_positions[k][h], ep.hand_positions[k - 1][h]) for h in ep.hand_positions[k]
            )
            flags[k] = ep.still[k] and hands_still
        return flags


def demonstrate(
    n_blocks: int, seed: int, *, misplace: dict[str, float] | None = None, perturb: float = 1.0
) -> Demonstration:
    """The ``n_blocks`` task done once by the scripted person (seeded), filmed by a perturbed camera.

    ``misplace``: block -> offset in mm to put it off-centre on purpose.
    """
    definition = TASKS[n_blocks]
    world = task_world(definition, specs=SPECS)
    person = Demonstrator(world, random_state=seed)
    offsets = misplace or {}
    with EpisodeRecorder(world, Camera(random_state=seed, perturb=perturb)) as recorder:
        person.run(person.pause_script())
        for placement in definition.orders()[0]:
            person.place(placement, offset_mm=offsets.get(placement.block, 0.0))
    return Demonstration(definition, recorder.episode)
