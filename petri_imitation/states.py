"""The symbolic object states shared by the world (ground truth), vision (perception) and task nets.

An :class:`ObjectState` says which block, where on the table, on what, and whether it is
misaligned. The world derives true states from physics, vision perceives them from camera
frames, and a learned task net has one place per object state (its id from :meth:`place_id`,
its readable meaning from :meth:`describe`). A :data:`Scene` maps each block to its state.

Locations are names of positions along the table. The built-in layout names five, left to
right: ``L``, ``CL``, ``C``, ``CR``, ``R`` (:data:`LOCATIONS`; ``CL`` and ``CR`` are the two
halves of the centre, where two blocks stand side by side); positions learned from what the
robot sees take other names. A location name is a letter followed by letters or digits
(``"?"`` when unknown); whoever names positions says where each lies in millimetres. ``support`` is
``"table"`` or the block(s) underneath, sorted and joined by ``+`` (``"blue+red"``).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

__all__ = ["ObjectState", "Scene", "LOCATIONS", "TABLE", "scene_key", "describe_scene", "parse_place_id"]

LOCATIONS: tuple[str, ...] = ("L", "CL", "C", "CR", "R")
TABLE = "table"
_UNKNOWN = "?"
_LOCATION = re.compile(r"[A-Za-z][A-Za-z0-9]*")
_PLACE_ID = re.compile(r"^(?P<block>[a-z]+)_(?P<loc>[A-Za-z][A-Za-z0-9]*|\?)_(?P<support>[a-z+]+)(?P<mis>_mis)?$")


@dataclass(frozen=True, order=True)
class ObjectState:
    """One block's symbolic state.

    ``block``: the block's name (its colour, e.g. ``"red"``); ``location``: the name of a
    position on the table (e.g. one of :data:`LOCATIONS`), or ``"?"`` when unknown;
    ``support``: ``"table"`` or the supporting block names joined by ``+`` in sorted order;
    ``aligned``: False when the block is off-centre on its support or tilted beyond the
    tolerance of the layer that made it.
    """

    block: str
    location: str
    support: str = TABLE
    aligned: bool = True

    def __post_init__(self) -> None:
        if not re.fullmatch(r"[a-z]+", self.block):
            raise ValueError(f"block name {self.block!r} must be lower-case letters")
        if self.location != _UNKNOWN and not _LOCATION.fullmatch(self.location):
            raise ValueError(f"location {self.location!r} must be a letter followed by letters or digits, or '?'")
        parts = self.support.split("+")
        if self.support != TABLE and (parts != sorted(parts) or not all(re.fullmatch(r"[a-z]+", p) for p in parts)):
            raise ValueError(f"support {self.support!r} must be 'table' or sorted block names joined by '+'")

    @property
    def on_table(self) -> bool:
        return self.support == TABLE

    def place_id(self) -> str:
        """A PNML-safe id, e.g. ``red_C_table`` or ``green_C_blue+red_mis``."""
        return f"{self.block}_{self.location}_{self.support}" + ("" if self.aligned else "_mis")

    def describe(self) -> str:
        """Readable meaning, e.g. ``"red block on the table at C"``, ``"green block on blue+red at C, misaligned"``."""
        where = "the table" if self.on_table else self.support
        text = f"{self.block} block on {where} at {self.location}"
        return text if self.aligned else text + ", misaligned"


Scene = Mapping[str, ObjectState]
"""Each block's state, by block name."""


def scene_key(scene: Scene) -> tuple[ObjectState, ...]:
    """A hashable, order-independent key of a scene (states sorted by block)."""
    return tuple(scene[block] for block in sorted(scene))


def describe_scene(scene: Scene) -> str:
    """All blocks' meanings, one clause each, sorted by block name."""
    return "; ".join(scene[block].describe() for block in sorted(scene))


def parse_place_id(place_id: str) -> ObjectState:
    """The inverse of :meth:`ObjectState.place_id`; ``ValueError`` names a malformed id.

    >>> parse_place_id("green_C_blue+red_mis").describe()
    'green block on blue+red at C, misaligned'
    """
    match = _PLACE_ID.match(place_id)
    if match is None:
        raise ValueError(f"{place_id!r} is not an object-state place id like 'red_C_table'")
    return ObjectState(match["block"], match["loc"], match["support"], aligned=match["mis"] is None)
