"""The person's side of a physical world: the person at the table putting blocks into a scene the robot names.

Shared by the 2D world (:class:`~.physical.PhysicalWorld`) and the 3D world
(:class:`~.mujoco.world.MujocoWorld`); each supplies only how its person is told a position and
how it reads its own blocks.

The robot names the positions it learned its own way; a world's ``location_x_mm`` knows both its
names and the world's layout's. :meth:`PersonSide.in_world_terms` names a scene as the layout does.
A block is **wrong** when its true state is not the target's in world terms, or when the target puts
it on the table and it stands farther than :attr:`PersonSide.SPOT_TOLERANCE_MM` from that spot (the
layout's coarse names can call both places the same). :meth:`PersonSide.arrange` puts every wrong
block right: blocks going to the table first (those on top first), then the stacked ones; a block
going back to its start state goes back to where it started. The person reads the world itself (its
truth); the robot never does.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

from ..states import TABLE, ObjectState, Scene
from ..world.demonstrator import SeededPerson
from ..world.layout import Placement, nearest_location

__all__ = ["PersonSide"]


class PersonSide:
    """The person's side of a world (see the module docstring). A world sets ``person``, ``location_x_mm``,
    ``home`` (its start scene), ``home_x_mm`` (the blocks' start x, mm), ``helps`` and ``corrections``, and
    implements :meth:`truth`, :meth:`_told`, :meth:`_block_x_mm` and :meth:`_fell`."""

    #: A person sees a block on the table as off its spot this far from it, mm (a learned position's radius).
    SPOT_TOLERANCE_MM = 11.0

    person: SeededPerson
    location_x_mm: dict[str, float]
    home: dict[str, ObjectState]
    home_x_mm: dict[str, float]
    helps: bool
    corrections: list[dict[str, Any]]

    # ------------------------------------------------------------------ what a world supplies
    def truth(self) -> dict[str, ObjectState]:
        """The world's true scene: for scoring code and the person only."""
        raise NotImplementedError

    def _told(self, state: ObjectState, there: ObjectState) -> str:
        """The position's name the person is told for a block going into ``state`` (the robot's names), ``there``
        in world terms (:meth:`in_world_terms`)."""
        raise NotImplementedError

    def _block_x_mm(self, block: str) -> float | None:
        """The true x (mm) of ``block``'s centre; None when the world has no such block."""
        raise NotImplementedError

    def _fell(self, block: str) -> bool:
        """``block`` has left the table."""
        raise NotImplementedError

    # ------------------------------------------------------------------ the person
    def in_world_terms(self, scene: Mapping[str, ObjectState]) -> dict[str, ObjectState]:
        """``scene`` with each location named as the world's layout names the position nearest its x
        (the robot names the positions it learned its own way; ``location_x_mm`` knows both names)."""
        out = {}
        for block, state in scene.items():
            x = self.location_x_mm.get(state.location)
            out[block] = state if x is None else replace(state, location=nearest_location(x))
        return out

    def _off_its_spot(self, block: str, state: ObjectState) -> bool:
        """A block ``state`` puts on the table stands farther than :attr:`SPOT_TOLERANCE_MM` from that
        spot (the world's coarse position names can call both places the same)."""
        x = self.location_x_mm.get(state.location)
        if state.support != TABLE or x is None:
            return False
        at = self._block_x_mm(block)
        return at is not None and abs(at - x) > self.SPOT_TOLERANCE_MM

    def arrange(self, target: Scene) -> None:
        """A person puts the blocks into ``target``: to the table first (blocks on top first), then the stacked."""
        truth = self.truth()
        world_target = self.in_world_terms(target)
        wrong = [b for b in target if truth.get(b) != world_target[b] or self._off_its_spot(b, target[b])]
        for block in sorted(wrong, key=lambda b: (target[b].support != TABLE, truth[b].support == TABLE, b)):
            state, there = target[block], world_target[block]
            onto = () if state.support == TABLE else tuple(state.support.split("+"))
            told = self._told(state, there)
            aimed = self.person.position_x_mm(told)  # where the person takes the name it is told to be
            wanted = self.location_x_mm.get(state.location, aimed)
            if there == self.home.get(block):  # back to where it started (two blocks may start "at R")
                wanted = self.home_x_mm[block]
            self.person.place(Placement(block, told, onto), offset_mm=wanted - aimed)

    def _before_correcting(self, target: Mapping[str, ObjectState]) -> tuple[dict[str, ObjectState], set[str]]:
        """The true scene and the blocks off their spots (:meth:`_off_its_spot`), when the person can correct
        towards ``target``; LookupError when the person does not help, ``target`` is not of the world's blocks,
        or a block has left the table."""
        truth = self.truth()
        if not self.helps or set(truth) != set(target) or any(self._fell(b) for b in truth):
            raise LookupError("no correction: the person cannot help with this")
        return truth, {b for b in target if self._off_its_spot(b, target[b])}

    def _corrected(self, before: Mapping[str, ObjectState], target: Mapping[str, ObjectState], off_spot: set[str],
                   tapped: Sequence[str], frames: list[Any]) -> dict[str, Any]:
        """The record of a correction towards ``target`` (world terms) from the true scene ``before``: ``kind``
        (``"tap"`` when blocks were only tapped, else ``"place"``), ``blocks`` (those tapped, or those put right
        that were wrong or off their spot), kept in :attr:`corrections`; with ``frames`` (what the robot's camera
        saw of it) in the record returned."""
        now = self.truth()
        placed = sorted(b for b in target if now[b] == target[b] and (before[b] != target[b] or b in off_spot)
                        and b not in tapped)
        record: dict[str, Any] = ({"kind": "tap", "blocks": list(tapped)} if tapped and not placed
                                  else {"kind": "place", "blocks": placed})
        self.corrections.append(dict(record))
        record["frames"] = frames
        return record
