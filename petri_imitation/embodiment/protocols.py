"""What the robot can sense and do: typed protocols, and the values that cross them.

The path a frame takes to the arm goes one way (``docs/architecture.md``)::

    Sensor.frame() -> Frame -> Perception.perceive(frame) -> Percept
        -> (task net: marking) -> executor -> Action -> Body.carry(action) -> Outcome

- a :class:`Sensor` gives :class:`Frame` s: a camera image (the physical worlds) or the
  symbols a fast symbolic world shows (named as such in every output);
- a :class:`Perception` turns frames into :class:`Percept` s: the blocks seen, where they are
  (mm on the table), how big, their object states, which are hidden, whether all is still.
  It is the robot's only source of what it knows;
- a :class:`Body` carries out an :class:`Action` (move a block along a hand path to a target,
  or push it along a path) and says how it went in an :class:`Outcome`;
- an :class:`Embodiment` is one world seen and acted on: its body, its sensor and its clock.

Ground truth (the simulator's own state) never crosses these protocols: only scoring code
reads it, through :meth:`Embodiment.truth`.

Coordinates are millimetres in the table's plane: x to the right, y up, the table top at
y = 0. Times are seconds of the world's clock.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from ..states import ObjectState, Scene

__all__ = [
    "ActionKind", "Action", "BlockView", "Body", "Embodiment", "Frame", "Outcome", "Percept", "Perception",
    "Sensor",
]

ActionKind = Literal["carry", "push"]
"""``carry``: grasp the block, follow the path, release; ``push``: move the open hand along the path."""


@dataclass(frozen=True, eq=False)
class Frame:
    """One reading of a sensor.

    ``index``: frame number; ``time_s``: world time; ``image``: RGB uint8, shape (H, W, 3), for a
    camera; ``symbols``: the scene a symbolic world shows (None for a camera).
    """

    index: int
    time_s: float
    image: NDArray[np.uint8] | None = None
    symbols: Scene | None = None

    @property
    def kind(self) -> str:
        """``"camera"`` or ``"symbolic"``."""
        return "camera" if self.image is not None else "symbolic"


@dataclass(frozen=True)
class BlockView:
    """What the robot perceives of one block.

    ``state``: its object state (None: seen, but in no resting state the robot knows, e.g. in
    the air); ``centre_mm``: centre (x, y); ``size_mm``: (width, height) as seen upright;
    ``top_mm``: highest point; ``visible``: fraction of its usual area seen (1 = fully);
    ``tilt_deg``: the angle of its long side from the horizontal, counter-clockwise, degrees
    (a bar in [-90, 90), a square in [-45, 45)). The geometry is None in a symbolic world.
    ``turn_deg``: its turn about the vertical (positive: its right end turned away from the camera), read by the
    3D-specific step :mod:`petri_imitation.vision.faces`; None where it is not read (the 2D world).
    """

    block: str
    state: ObjectState | None
    centre_mm: tuple[float, float] | None = None
    size_mm: tuple[float, float] | None = None
    top_mm: float | None = None
    visible: float = 1.0
    tilt_deg: float | None = None
    turn_deg: float | None = None


@dataclass(frozen=True)
class Percept:
    """What the robot perceives at one moment.

    ``blocks``: the blocks seen, by name; ``hidden``: blocks the robot knows of that it does not
    see now (wholly or mostly covered); ``still``: nothing has moved over the perception's
    window of frames; ``time_s``: world time of the frame; ``frame_index``: its number.
    """

    blocks: Mapping[str, BlockView]
    hidden: tuple[str, ...] = ()
    still: bool = True
    time_s: float = 0.0
    frame_index: int = 0
    source: str = "camera"

    @property
    def scene(self) -> dict[str, ObjectState]:
        """Each seen block whose state is known, with that state."""
        return {b: v.state for b, v in self.blocks.items() if v.state is not None}

    @property
    def unreadable(self) -> tuple[str, ...]:
        """Blocks seen whose state the robot cannot read."""
        return tuple(sorted(b for b, v in self.blocks.items() if v.state is None))

    def centre_mm(self, block: str) -> NDArray[np.float64]:
        """The perceived centre of ``block`` as an array (x, y); KeyError when it has no geometry."""
        view = self.blocks[block]
        if view.centre_mm is None:
            raise KeyError(f"block {block!r} has no perceived position (a symbolic world)")
        return np.asarray(view.centre_mm, dtype=float)


@dataclass(frozen=True, eq=False)
class Action:
    """One action for the body.

    ``block``: the block acted on; ``target``: the object state the action should put it in
    (what a symbolic body applies); ``path_mm``: the block's (carry) or hand's (push) path,
    shape (T, 2) mm, one point per world step, planned from *perceived* positions (None in a
    symbolic world); ``kind``: see :data:`ActionKind`; ``transition``: the net transition;
    ``turn_deg``: how far the hand turns the carried block over the path (counter-clockwise,
    degrees; a learned correction that sets a tilted block right); ``turn_vertical_deg``: how far it turns it
    about the vertical (the sign of :attr:`BlockView.turn_deg`; a block seen turned set square, 3D world only).
    """

    block: str
    target: ObjectState
    path_mm: NDArray[np.float64] | None = None
    kind: ActionKind = "carry"
    transition: str = ""
    turn_deg: float = 0.0
    turn_vertical_deg: float = 0.0


@dataclass(frozen=True)
class Outcome:
    """How the body carried out an action: ``ok``; ``cause`` when not (e.g. the grasp missed);
    ``detail``: JSON-ready facts (arm used, tracking error in mm, ...)."""

    ok: bool
    cause: str | None = None
    detail: Mapping[str, object] = field(default_factory=dict)


@runtime_checkable
class Sensor(Protocol):
    """Gives frames of the world as it is now."""

    def frame(self) -> Frame:
        """A new frame."""
        ...


@runtime_checkable
class Perception(Protocol):
    """Turns frames into percepts (keeps what it needs across frames, e.g. for stillness)."""

    def perceive(self, frame: Frame) -> Percept:
        """What ``frame`` shows, in the light of the frames before it."""
        ...


@runtime_checkable
class Body(Protocol):
    """Carries out actions on objects."""

    def carry(self, action: Action) -> Outcome:
        """Carry out ``action``; the world moves on while it does."""
        ...


@runtime_checkable
class Embodiment(Protocol):
    """One world seen and acted on: a body, a sensor and a clock.

    ``kind`` names the world (``"physical"``, ``"symbolic"``, ...) for every output;
    :meth:`wait` lets ``seconds`` of world time pass (the robot waits for things to settle);
    :meth:`truth` is the world's true scene, for scoring code only.
    """

    @property
    def kind(self) -> str:
        """The world's name in every output (``"physical"``, ``"symbolic"``, ...)."""
        ...

    @property
    def body(self) -> Body:
        """What carries out the robot's actions."""
        ...

    @property
    def sensor(self) -> Sensor:
        """What gives the robot its frames."""
        ...

    @property
    def time_s(self) -> float:
        """The world's clock (s)."""
        ...

    def wait(self, seconds: float) -> None:
        """Let ``seconds`` of world time pass."""
        ...

    def truth(self) -> dict[str, ObjectState]:
        """The world's true scene: for scoring code only, never for the robot."""
        ...
