"""The block world on pymunk, in millimetres, grams and seconds.

Gravity is 9810 mm/s^2 downwards; the table top is the static box ``y <= 0`` from
x = -300 to +300 mm, with a floor 740 mm below it that catches blocks falling off. Blocks are
dynamic boxes with wood friction (see :mod:`.layout`). Time advances in fixed steps of
``dt_s`` (default 1/240 s), each split into ``substeps`` pymunk steps (default 4: with fewer, a
block dropped a few centimetres sinks a millimetre into the table and creeps back).

A hand is a kinematic body (:class:`Hand`; the world starts with one, ``world.hand``, and
:meth:`BlockWorld.add_hand` adds more, e.g. the robot's beside the demonstrator's).
:meth:`Hand.move_to` sets where the hand must be at the end of the next
:meth:`BlockWorld.step`, and the step moves it there with the matching velocity, so the
contacts it makes see a real speed. :meth:`BlockWorld.grasp` pins the block whose centre lies
within ``grasp_tolerance_mm`` of the hand (a pivot at the grasp point and a gear joint that
holds the relative angle, both with a grip-force limit); :meth:`BlockWorld.release` lets go.
The empty hand passes through blocks unless it is made :attr:`Hand.solid`, when a fingertip
disc of radius :attr:`Hand.radius_mm` pushes them (used to tap a block into line).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

import pymunk

from .errors import WorldError
from .layout import BLOCK_RESTITUTION, BLOCKS, TABLE_HALF_WIDTH_MM, WOOD_FRICTION, BlockSpec

__all__ = ["BlockWorld", "Block", "BlockPose", "Hand", "SteppedWorld", "GRAVITY_MM_S2", "FLOOR_Y_MM"]

GRAVITY_MM_S2 = 9810.0
FLOOR_Y_MM = -740.0
"""The floor under the table (a block that falls off the table lands here)."""
_BLOCK_CATEGORY = 0b01
_HAND_CATEGORY = 0b10
_REST_SPEED_MM_S = 2.0
_REST_SPIN_RAD_S = 0.02
_SHAPE_FRICTION = math.sqrt(WOOD_FRICTION)
"""pymunk multiplies the two shapes' frictions; each gets the root so a contact has ``WOOD_FRICTION``."""


@dataclass(frozen=True)
class BlockPose:
    """A block's centre ``x_mm``, ``y_mm`` and its ``angle_rad`` (counter-clockwise)."""

    x_mm: float
    y_mm: float
    angle_rad: float


class Block:
    """One block in the world: its ``spec``, pymunk ``body`` and ``shape``."""

    def __init__(self, spec: BlockSpec, body: pymunk.Body, shape: pymunk.Poly) -> None:
        self.spec = spec
        self.body = body
        self.shape = shape

    @property
    def name(self) -> str:
        return self.spec.name

    def pose(self) -> BlockPose:
        x, y = self.body.position
        return BlockPose(float(x), float(y), float(self.body.angle))

    def corners_mm(self, inset_mm: float = 0.0) -> list[tuple[float, float]]:
        """The four corners in world coordinates (mm), counter-clockwise, each side moved in by ``inset_mm``."""
        hw, hh = self.spec.width_mm / 2 - inset_mm, self.spec.height_mm / 2 - inset_mm
        local = [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
        return [tuple(self.body.local_to_world(p)) for p in local]  # type: ignore[misc]

    def speed_mm_s(self) -> float:
        return float(self.body.velocity.length)


class Hand:
    """A hand in the world (the demonstrator's or the robot's): a kinematic point, in mm.

    Use :meth:`move_to` then :meth:`BlockWorld.step`; :attr:`position_mm` is where it is now;
    :attr:`held` names the block it holds. ``kind`` (``"human"`` or ``"robot"``) only sets how the
    camera draws it.
    """

    radius_mm = 9.0

    def __init__(self, space: pymunk.Space, name: str, x_mm: float, y_mm: float, kind: str = "human") -> None:
        if kind not in ("human", "robot"):
            raise WorldError(f"hand kind {kind!r} must be 'human' or 'robot'")
        self.name = name
        self.kind = kind
        self.held: str | None = None
        self._grip: list[pymunk.Constraint] = []
        self.body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.body.position = (x_mm, y_mm)
        self.shape = pymunk.Circle(self.body, self.radius_mm)
        self.shape.friction = _SHAPE_FRICTION
        self.shape.filter = pymunk.ShapeFilter(categories=_HAND_CATEGORY, mask=0)
        space.add(self.body, self.shape)
        self._target: tuple[float, float] | None = None
        self._target_angle: float | None = None

    @property
    def position_mm(self) -> tuple[float, float]:
        x, y = self.body.position
        return float(x), float(y)

    @property
    def solid(self) -> bool:
        """True when the empty hand pushes blocks (its fingertip disc collides)."""
        return bool(self.shape.filter.mask & _BLOCK_CATEGORY)

    @solid.setter
    def solid(self, value: bool) -> None:
        mask = _BLOCK_CATEGORY if value else 0
        self.shape.filter = pymunk.ShapeFilter(categories=_HAND_CATEGORY, mask=mask)

    @property
    def angle_rad(self) -> float:
        """The hand's (wrist's) angle, counter-clockwise; a held block turns with it."""
        return float(self.body.angle)

    def move_to(self, x_mm: float, y_mm: float, angle_rad: float | None = None) -> None:
        """Be at (``x_mm``, ``y_mm``) at the end of the next world step (and at ``angle_rad``, if given)."""
        if not (math.isfinite(x_mm) and math.isfinite(y_mm)) or (
            angle_rad is not None and not math.isfinite(angle_rad)
        ):
            raise WorldError(f"hand target ({x_mm!r}, {y_mm!r}, angle {angle_rad!r}) is not finite")
        self._target = (float(x_mm), float(y_mm))
        self._target_angle = None if angle_rad is None else float(angle_rad)

    def _prepare(self, dt_s: float) -> None:
        if self._target is None:
            self.body.velocity = (0.0, 0.0)
            self.body.angular_velocity = 0.0
            return
        x, y = self.body.position
        self.body.velocity = ((self._target[0] - x) / dt_s, (self._target[1] - y) / dt_s)
        turn = 0.0 if self._target_angle is None else self._target_angle - self.body.angle
        self.body.angular_velocity = turn / dt_s

    def _finish(self) -> None:
        if self._target is not None:
            self.body.position = self._target  # remove round-off of the substeps
            if self._target_angle is not None:
                self.body.angle = self._target_angle
            self._target = None
            self._target_angle = None
        self.body.velocity = (0.0, 0.0)
        self.body.angular_velocity = 0.0



class SteppedWorld:
    """What every world stepped in fixed time steps of ``dt_s`` seconds shares (this 2D world and the 3D
    :class:`~petri_imitation.embodiment.mujoco.physics.MujocoSim`): :meth:`settle`, from the world's own
    :meth:`step` and :meth:`is_stable`."""

    dt_s: float

    def step(self, steps: int = 1) -> None:
        """Advance ``steps`` fixed time steps."""
        raise NotImplementedError

    def is_stable(self) -> bool:
        """True when every block is at rest."""
        raise NotImplementedError

    def settle(self, max_seconds: float = 3.0, *, rest_seconds: float = 0.1) -> bool:
        """Step (hands still) until all blocks rest for ``rest_seconds``; False if ``max_seconds`` pass first."""
        if max_seconds < 0:
            raise WorldError(f"max_seconds = {max_seconds!r} must not be negative")
        needed = max(1, int(round(rest_seconds / self.dt_s)))
        calm = 0
        for _ in range(int(math.ceil(max_seconds / self.dt_s))):
            self.step()
            calm = calm + 1 if self.is_stable() else 0
            if calm >= needed:
                return True
        return False


class BlockWorld(SteppedWorld):
    """A table with blocks and a hand; see the module docstring.

    ``blocks``: block name -> x of its centre on the table (mm); the block specs come from
    ``specs`` (default :data:`.layout.BLOCKS`). ``hand_start_mm``: the hand's rest position.
    """

    def __init__(
        self,
        blocks: Mapping[str, float],
        *,
        specs: Mapping[str, BlockSpec] = BLOCKS,
        dt_s: float = 1 / 240,
        substeps: int = 4,
        iterations: int = 20,
        grasp_tolerance_mm: float = 8.0,
        grip_force_factor: float = 30.0,
        hand_start_mm: tuple[float, float] = (0.0, 200.0),
    ) -> None:
        if not (0 < dt_s <= 0.02):
            raise WorldError(f"dt_s = {dt_s!r} must be in (0, 0.02] seconds for stable contacts")
        if substeps < 1 or iterations < 1:
            raise WorldError(f"substeps ({substeps}) and iterations ({iterations}) must be at least 1")
        self.dt_s = float(dt_s)
        self.substeps = int(substeps)
        self.grasp_tolerance_mm = float(grasp_tolerance_mm)
        self.grip_force_factor = float(grip_force_factor)
        self.specs = dict(specs)
        self.space = pymunk.Space()
        self.space.gravity = (0.0, -GRAVITY_MM_S2)
        self.space.iterations = int(iterations)
        self._add_table()
        self.blocks: dict[str, Block] = {}
        for name, x_mm in blocks.items():
            self.add_block(name, x_mm)
        self.hands: dict[str, Hand] = {}
        self.hand = self.add_hand("human", *hand_start_mm)
        """The first hand (the demonstrator's); :meth:`add_hand` adds more (e.g. the robot's)."""
        self.time_s = 0.0
        self.controllers: list[Callable[[BlockWorld], bool]] = []
        """Called with the world at the start of every :meth:`step`, before the hands move (a
        controller sets hand targets); one that returns False is removed."""
        self._last_positions = self._positions()
        self._drift_mm_s: dict[str, float] = dict.fromkeys(self.blocks, 0.0)
        self.observers: list[Callable[[BlockWorld], None]] = []
        """Called with the world after every :meth:`step` (e.g. an episode recorder)."""

    def _add_table(self) -> None:
        static = self.space.static_body
        w = TABLE_HALF_WIDTH_MM
        table = pymunk.Poly(static, [(-w, -30.0), (w, -30.0), (w, 0.0), (-w, 0.0)])
        floor = pymunk.Segment(static, (-5000.0, FLOOR_Y_MM), (5000.0, FLOOR_Y_MM), 5.0)
        for shape in (table, floor):
            shape.friction = _SHAPE_FRICTION
            shape.elasticity = math.sqrt(BLOCK_RESTITUTION)
        self.space.add(table, floor)

    # ---- blocks ------------------------------------------------------------------------

    def add_block(self, name: str, x_mm: float, y_mm: float | None = None, angle_rad: float = 0.0) -> Block:
        """Put block ``name`` with its centre at (``x_mm``, ``y_mm``); ``y_mm=None`` stands it on the table."""
        if name in self.blocks:
            raise WorldError(f"block {name!r} is already in the world")
        if name not in self.specs:
            raise WorldError(f"no block spec named {name!r}; known: {', '.join(self.specs)}")
        spec = self.specs[name]
        moment = pymunk.moment_for_box(spec.mass_g, (spec.width_mm, spec.height_mm))
        body = pymunk.Body(spec.mass_g, moment)
        body.position = (float(x_mm), spec.height_mm / 2 if y_mm is None else float(y_mm))
        body.angle = float(angle_rad)
        shape = pymunk.Poly.create_box(body, (spec.width_mm, spec.height_mm), radius=0.0)
        shape.friction = _SHAPE_FRICTION
        shape.elasticity = math.sqrt(BLOCK_RESTITUTION)
        shape.filter = pymunk.ShapeFilter(categories=_BLOCK_CATEGORY)
        self.space.add(body, shape)
        block = Block(spec, body, shape)
        self.blocks[name] = block
        return block

    def block(self, name: str) -> Block:
        try:
            return self.blocks[name]
        except KeyError:
            raise WorldError(f"no block {name!r} in the world; present: {', '.join(self.blocks)}") from None

    def poses(self) -> dict[str, BlockPose]:
        """Each block's pose, by name."""
        return {name: block.pose() for name, block in self.blocks.items()}

    def top_mm(self, name: str) -> float:
        """The height of the highest corner of block ``name`` (mm above the table)."""
        return max(y for _, y in self.block(name).corners_mm())

    # ---- hands -------------------------------------------------------------------------

    def add_hand(self, name: str, x_mm: float, y_mm: float, kind: str = "human") -> Hand:
        """A new hand called ``name`` at (``x_mm``, ``y_mm``); ``kind`` is ``"human"`` or ``"robot"``."""
        if name in self.hands:
            raise WorldError(f"hand {name!r} is already in the world")
        hand = Hand(self.space, name, x_mm, y_mm, kind)
        self.hands[name] = hand
        return hand

    def _hand(self, hand: Hand | str | None) -> Hand:
        if hand is None:
            return self.hand
        if isinstance(hand, Hand):
            return hand
        try:
            return self.hands[hand]
        except KeyError:
            raise WorldError(f"no hand {hand!r}; present: {', '.join(self.hands)}") from None

    @property
    def held(self) -> str | None:
        """The block the first hand holds (None when empty)."""
        return self.hand.held

    def holder(self, name: str) -> Hand | None:
        """The hand holding block ``name``, if any."""
        return next((h for h in self.hands.values() if h.held == name), None)

    def grasp(self, name: str, hand: Hand | str | None = None) -> bool:
        """Grip block ``name`` at the point of ``hand`` (default: the first hand); True on success.

        Fails (False) when the hand already holds a block, another hand holds this one, or the
        block's centre is farther than ``grasp_tolerance_mm`` from the hand.
        """
        block = self.block(name)
        gripper = self._hand(hand)
        if gripper.held is not None or self.holder(name) is not None:
            return False
        hx, hy = gripper.position_mm
        pose = block.pose()
        if math.hypot(pose.x_mm - hx, pose.y_mm - hy) > self.grasp_tolerance_mm:
            return False
        max_force = self.grip_force_factor * block.spec.mass_g * GRAVITY_MM_S2
        anchor = block.body.world_to_local((hx, hy))
        pivot = pymunk.PivotJoint(gripper.body, block.body, (0.0, 0.0), anchor)
        gear = pymunk.GearJoint(gripper.body, block.body, block.body.angle - gripper.body.angle, 1.0)
        for constraint in (pivot, gear):
            constraint.max_force = max_force
            constraint.collide_bodies = False
        gear.max_force = max_force * 50.0  # a torque: force times a lever of 50 mm
        self.space.add(pivot, gear)
        gripper._grip = [pivot, gear]
        gripper.held = name
        return True

    def release(self, hand: Hand | str | None = None) -> str | None:
        """``hand`` (default: the first) lets go of its block, if any; returns the block's name."""
        gripper = self._hand(hand)
        if gripper._grip:
            self.space.remove(*gripper._grip)
        gripper._grip = []
        held, gripper.held = gripper.held, None
        return held

    # ---- time --------------------------------------------------------------------------

    def step(self, steps: int = 1) -> None:
        """Advance ``steps`` fixed time steps; the hand reaches its :meth:`Hand.move_to` target in the first."""
        for _ in range(steps):
            self.controllers[:] = [c for c in list(self.controllers) if c(self)]
            for hand in self.hands.values():
                hand._prepare(self.dt_s)
            sub = self.dt_s / self.substeps
            for _ in range(self.substeps):
                self.space.step(sub)
            for hand in self.hands.values():
                hand._finish()
            self._track_drift()
            self.time_s += self.dt_s
            for observer in self.observers:
                observer(self)

    def _positions(self) -> dict[str, tuple[float, float]]:
        return {name: (float(b.body.position.x), float(b.body.position.y)) for name, b in self.blocks.items()}

    def _track_drift(self) -> None:
        """Speed from the last step's displacement (catches contact position correction, which has no velocity)."""
        now = self._positions()
        for name, (x, y) in now.items():
            x0, y0 = self._last_positions.get(name, (x, y))
            self._drift_mm_s[name] = math.hypot(x - x0, y - y0) / self.dt_s
        self._last_positions = now

    def is_stable(self) -> bool:
        """True when every block is at rest (speed and last-step displacement < 2 mm/s, spin < 0.02 rad/s)."""
        return all(
            max(b.speed_mm_s(), self._drift_mm_s.get(name, 0.0)) < _REST_SPEED_MM_S
            and abs(b.body.angular_velocity) < _REST_SPIN_RAD_S
            for name, b in self.blocks.items()
        )

    def run_until(self, condition: Callable[[], bool], max_seconds: float = 30.0) -> bool:
        """Step until ``condition()`` holds (checked before each step); False if ``max_seconds`` pass first."""
        for _ in range(int(math.ceil(max_seconds / self.dt_s))):
            if condition():
                return True
            self.step()
        return bool(condition())

    def run_hand(self, positions_mm: Iterable[tuple[float, float]], hand: Hand | str | None = None) -> None:
        """Move ``hand`` (default: the first) through ``positions_mm``, one per step (e.g. a trajectory's)."""
        mover = self._hand(hand)
        for x, y in positions_mm:
            mover.move_to(float(x), float(y))
            self.step()
