"""The scripted human demonstrator: picks, carries and places blocks with human-like motion.

Every activity is a *script*, a generator that sets the hand's target for one world step per
``next()`` (and grasps or releases between steps). :meth:`Demonstrator.run` drives a script by
stepping the world itself (blocking); :meth:`Demonstrator.help` instead hands it to the world
as a controller, so it advances whenever someone else (the robot) steps the world: the human
does a step of the task while the robot works.

A placement aims at the centre of the support (the blocks underneath, or the named position
on the table) with a small seeded human error (``placement_sd_mm``, clipped at
``2.5 * placement_sd_mm``) and lets go 1 mm above the support; what happens then is physics.
Strokes come from :mod:`.hand_motion` (minimum jerk, seeded speed, height and path); a carry
that would sweep the carried block through another block is regenerated higher. A block
picked up tilted (knocked over, or leaning) is turned while carried, so that it is set down
the way it should rest.

:meth:`Demonstrator.tap` corrects a block that lies off-centre on its support: the hand comes
down beside it, turns solid and pushes it sideways until it is centred, then withdraws.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator, Mapping, Sequence
from typing import TypeVar

import numpy as np

from ..states import ObjectState
from .camera import Camera
from .episode import Episode, EpisodeRecorder
from .errors import WorldError
from .hand_motion import (
    HandTrajectory,
    HumanStyle,
    carry_trajectory,
    minimum_jerk_profile,
    reach_trajectory,
    turn_shares,
)
from .layout import BlockSpec, Placement, TaskDefinition, location_x, task
from .physics import BlockWorld, Hand
from .truth import true_states

__all__ = ["Demonstrator", "Activity", "REST_MM", "SeededPerson", "demonstration_seeds", "film_demonstration",
           "film_demonstrations", "film_task", "righting_turn_rad", "task_world"]

REST_MM = (170.0, 230.0)
"""Where the demonstrator's hand waits between actions (up and to the right, clear of the blocks)."""
_DROP_GAP_MM = 1.0
_CARRY_MARGIN_MM = 0.5
Script = Iterator[None]
_Order = TypeVar("_Order", bound=Sequence[Placement])


def task_world(definition: TaskDefinition | str, **world_options: object) -> BlockWorld:
    """A world with the task's blocks at their start positions and the hand at :data:`REST_MM`."""
    spec = task(definition) if isinstance(definition, str) else definition
    options = {"hand_start_mm": REST_MM} | dict(world_options)
    return BlockWorld(dict(spec.initial_x_mm), **options)  # type: ignore[arg-type]


class Activity:
    """A script run as a world controller; :attr:`done` once it has finished."""

    def __init__(self, script: Script) -> None:
        self._script = script
        self.done = False

    def __call__(self, world: BlockWorld) -> bool:
        if self.done:
            return False
        try:
            next(self._script)
        except StopIteration:
            self.done = True
            return False
        return True


def righting_turn_rad(spec: BlockSpec, angle_rad: float) -> float:
    """The turn (rad) that sets a block of ``spec`` tilted by ``angle_rad`` down the way it should rest, as a
    person turns it while carrying it: a bar with its long side down, a square on any side; 0 when it is
    tilted under 1 degree (the 2D and the 3D person alike)."""
    quarter = math.pi / 2 if spec.width_mm == spec.height_mm else math.pi
    turn = round(angle_rad / quarter) * quarter - angle_rad
    return turn if abs(turn) > math.radians(1.0) else 0.0


class SeededPerson:
    """What a scripted person is in every world (the 2D :class:`Demonstrator`, the 3D
    :class:`~petri_imitation.embodiment.mujoco.person.Person`).

    ``random_state`` seeds the motion and placement errors; ``style`` sets the motion's spreads;
    ``placement_sd_mm``: the sd of the aim's error along x (clipped at 2.5 sd); ``pause_s``: the stillness
    after each action (so a camera at 6 fps sees several stationary frames). :meth:`target_mm` is where
    the person aims a block; a task's order, when not told, is a seeded choice (:meth:`seeded_order`).
    A world's person says how it reads its world (:meth:`_spec`, :meth:`_centre_x_mm`, :meth:`_top_mm`,
    :meth:`position_x_mm`) and how it carries a block (:meth:`place`).
    """

    def __init__(self, *, random_state: int | np.random.Generator | None, style: HumanStyle | None,
                 placement_sd_mm: float, pause_s: float) -> None:
        if placement_sd_mm < 0 or pause_s < 0:
            raise WorldError(f"placement_sd_mm ({placement_sd_mm}) and pause_s ({pause_s}) must not be negative")
        self.rng = np.random.default_rng(random_state)
        self.style = style or HumanStyle()
        self.placement_sd_mm = float(placement_sd_mm)
        self.pause_s = float(pause_s)

    # ---- how a world's person reads its world --------------------------------------------

    def _spec(self, block: str) -> BlockSpec:
        raise NotImplementedError

    def _centre_x_mm(self, block: str) -> float:
        raise NotImplementedError

    def _top_mm(self, block: str) -> float:
        raise NotImplementedError

    def position_x_mm(self, location: str) -> float:
        """x (mm) of a named position as this person knows it; :class:`WorldError` for a name it does not know."""
        raise NotImplementedError

    def place(self, placement: Placement, *, offset_mm: float = 0.0) -> None:
        """Carry ``placement.block`` to :meth:`target_mm` (``offset_mm`` misplaces it on purpose), blocking."""
        raise NotImplementedError

    # ---- shared habits -----------------------------------------------------------------

    def _noise_mm(self) -> float:
        sd = self.placement_sd_mm
        return float(np.clip(self.rng.normal(0.0, sd), -2.5 * sd, 2.5 * sd)) if sd > 0 else 0.0

    def target_mm(self, placement: Placement, offset_mm: float = 0.0) -> tuple[float, float]:
        """Where the person lets go of the block's centre, (x, y) mm: over the middle of its supports (or at
        its named position on the table), ``offset_mm`` and the seeded aiming error along x, 1 mm above them."""
        spec = self._spec(placement.block)
        if placement.onto:
            x = float(np.mean([self._centre_x_mm(b) for b in placement.onto]))
            top = max(self._top_mm(b) for b in placement.onto)
        else:
            x, top = self.position_x_mm(placement.location), 0.0
        return x + offset_mm + self._noise_mm(), top + spec.height_mm / 2 + _DROP_GAP_MM

    def seeded_order(self, orders: Sequence[_Order]) -> _Order:
        """One of ``orders``, a seeded choice (a person doing a task the way they happen to)."""
        return orders[int(self.rng.integers(len(orders)))]


class Demonstrator(SeededPerson):
    """A human demonstrator acting with ``hand`` (default: the world's first hand) in ``world``.

    ``random_state``, ``style``, ``placement_sd_mm``, ``pause_s``: see :class:`SeededPerson`;
    ``rest_mm``: the waiting pose.
    """

    def __init__(
        self,
        world: BlockWorld,
        *,
        hand: Hand | str | None = None,
        random_state: int | np.random.Generator | None = None,
        style: HumanStyle | None = None,
        placement_sd_mm: float = 1.0,
        pause_s: float = 0.8,
        rest_mm: tuple[float, float] = REST_MM,
    ) -> None:
        super().__init__(random_state=random_state, style=style, placement_sd_mm=placement_sd_mm, pause_s=pause_s)
        self.world = world
        self.hand = world._hand(hand)
        self.rest_mm = rest_mm

    # ---- blocking front ends -----------------------------------------------------------

    def run(self, script: Script, max_seconds: float = 60.0) -> None:
        """Step the world until ``script`` ends; :class:`WorldError` if it takes over ``max_seconds``."""
        limit = int(max_seconds / self.world.dt_s)
        for _ in range(limit):
            try:
                next(script)
            except StopIteration:
                return
            self.world.step()
        raise WorldError(f"the demonstrator's activity did not end within {max_seconds} s of world time")

    def place(self, placement: Placement, *, offset_mm: float = 0.0) -> None:
        """Carry ``placement.block`` to its location (onto its blocks); ``offset_mm`` misplaces it on purpose."""
        self.run(self.place_script(placement, offset_mm=offset_mm))

    def perform(
        self, definition: TaskDefinition | str, order: int | Sequence[Placement] | None = None
    ) -> list[Placement]:
        """Do a whole task; ``order``: an index into ``task.orders()``, a sequence, or None (seeded choice).

        Returns the placements in the order done. Starts and ends with a pause at rest.
        """
        spec = task(definition) if isinstance(definition, str) else definition
        orders = spec.orders()
        if order is None:
            sequence = self.seeded_order(orders)
        elif isinstance(order, int):
            if not 0 <= order < len(orders):
                raise WorldError(f"task {spec.name!r} has orders 0..{len(orders) - 1}, not {order}")
            sequence = orders[order]
        else:
            sequence = list(order)
        self.run(self.pause_script())
        for placement in sequence:
            self.place(placement)
        return sequence

    def tap(self, block: str) -> bool:
        """Push ``block`` sideways until centred on its support; False when there was nothing to correct."""
        script = self.tap_script(block)
        if script is None:
            return False
        self.run(script)
        return True

    def help(self, placement: Placement, *, offset_mm: float = 0.0) -> Activity:
        """Start ``placement`` as a world controller: it advances while anyone steps the world."""
        activity = Activity(self.place_script(placement, offset_mm=offset_mm, wait_for_world=False))
        self.world.controllers.append(activity)
        return activity

    # ---- scripts -----------------------------------------------------------------------

    def follow(self, trajectory: HandTrajectory, *, turn_rad: float = 0.0) -> Script:
        """Move the hand along ``trajectory`` (its first sample is the current position), turning the
        wrist by ``turn_rad`` in all as the hand rises (:func:`.hand_motion.turn_shares`; a held block
        turns with it)."""
        start = self.hand.angle_rad
        shares = turn_shares(trajectory.positions_mm) if turn_rad else None
        for k, (x, y) in enumerate(trajectory.positions_mm[1:], start=1):
            angle = start + turn_rad * float(shares[k]) if shares is not None else None
            self.hand.move_to(float(x), float(y), angle)
            yield

    def pause_script(self, wait_for_world: bool = True, block: str | None = None) -> Script:
        """Keep still for ``pause_s``, and until the world (or only ``block``) rests, at most 3 s more."""
        for _ in range(int(round(self.pause_s / self.world.dt_s))):
            yield
        for _ in range(int(3.0 / self.world.dt_s)):
            if wait_for_world and self.world.is_stable():
                return
            if not wait_for_world and (block is None or self._block_rests(block)):
                return
            yield

    def _block_rests(self, name: str) -> bool:
        body = self.world.block(name).body
        return bool(body.velocity.length < 2.0 and abs(body.angular_velocity) < 0.02)

    def place_script(self, placement: Placement, *, offset_mm: float = 0.0, wait_for_world: bool = True) -> Script:
        """Reach the block, grasp it, carry it to the placement's target, release, withdraw to rest, pause."""
        world, name = self.world, placement.block
        block = world.block(name)
        yield from self.follow(self._reach(block.pose().x_mm, block.pose().y_mm))
        if not world.grasp(name, self.hand):
            raise WorldError(f"the demonstrator could not grasp {name!r} (held elsewhere or not where expected)")
        target = self.target_mm(placement, offset_mm)
        stroke = self._carry(name, target)
        yield from self.follow(stroke, turn_rad=righting_turn_rad(block.spec, block.pose().angle_rad))
        world.release(self.hand)
        yield from self.follow(self._withdraw())
        yield from self.pause_script(wait_for_world, block=name)

    def tap_script(self, name: str) -> Script | None:
        """A script that pushes block ``name`` centred on its support, or None when it is centred already."""
        truth = true_states(self.world)[name]
        if truth.state.on_table or abs(truth.offset_mm) <= 1.0:
            return None
        return self._tap(name, truth.x_mm - truth.offset_mm)

    # ---- planning ----------------------------------------------------------------------

    def _spec(self, block: str) -> BlockSpec:
        return self.world.block(block).spec

    def _centre_x_mm(self, block: str) -> float:
        return self.world.block(block).pose().x_mm

    def _top_mm(self, block: str) -> float:
        return self.world.top_mm(block)

    def position_x_mm(self, location: str) -> float:
        return location_x(location)

    def _reach(self, x: float, y: float) -> HandTrajectory:
        return reach_trajectory(
            self.hand.position_mm, (x, y), dt_s=self.world.dt_s, random_state=self.rng, style=self.style
        )

    def _withdraw(self) -> HandTrajectory:
        return carry_trajectory(
            self.hand.position_mm, self.rest_mm, dt_s=self.world.dt_s, random_state=self.rng, style=self.style
        )

    def _carry(self, name: str, target: tuple[float, float]) -> HandTrajectory:
        """A carry whose block clears every other block; heights grow until it does."""
        style = self.style
        for _ in range(12):
            stroke = carry_trajectory(
                self.hand.position_mm, target, dt_s=self.world.dt_s, random_state=self.rng, style=style
            )
            if not self._sweeps_through(name, stroke.positions_mm):
                return stroke
            style = dataclasses.replace(style, lift_mm=style.lift_mm * 1.3, carry_mm=style.carry_mm * 1.3)
        raise WorldError(f"no carry of {name!r} to {target} clears the other blocks")

    def _sweeps_through(self, name: str, positions: np.ndarray) -> bool:
        """True when the block held at the hand would overlap another block somewhere along ``positions``."""
        block = self.world.block(name)
        hx, hy = self.hand.position_mm
        pose = block.pose()
        dx, dy = pose.x_mm - hx, pose.y_mm - hy
        hw, hh = block.spec.width_mm / 2, block.spec.height_mm / 2
        near_ends = (np.linalg.norm(positions - positions[0], axis=1) < 3.0) | (
            np.linalg.norm(positions - positions[-1], axis=1) < 3.0
        )
        positions = positions[~near_ends]  # lifting off and setting down touch the supports
        cx, cy = positions[:, 0] + dx, positions[:, 1] + dy
        for other in self.world.blocks.values():
            if other is block:
                continue
            xs = [x for x, _ in other.corners_mm()]
            ys = [y for _, y in other.corners_mm()]
            overlap_x = (cx + hw > min(xs)) & (cx - hw < max(xs))
            overlap_y = (cy - hh < max(ys) + _CARRY_MARGIN_MM) & (cy + hh > min(ys))
            if np.any(overlap_x & overlap_y):
                return True
        return False

    def _tap(self, name: str, centre_x: float) -> Script:
        world = self.world
        block = world.block(name)
        pose = block.pose()
        side = 1.0 if pose.x_mm > centre_x else -1.0
        reach = block.spec.width_mm / 2 + self.hand.radius_mm
        push_y = pose.y_mm - block.spec.height_mm / 2 + 12.0
        start_x = pose.x_mm + side * (reach + 12.0)
        contact_x = centre_x + side * reach + side * self._noise_mm() * 0.5
        yield from self.follow(self._reach(start_x, push_y))
        self.hand.solid = True
        duration = max(0.4, abs(start_x - contact_x) / 60.0)
        steps = max(2, int(round(duration / world.dt_s)))
        s = minimum_jerk_profile(np.linspace(0.0, 1.0, steps + 1))
        for x in start_x + (contact_x - start_x) * s[1:]:
            self.hand.move_to(float(x), push_y)
            yield
        for _ in range(int(0.1 / world.dt_s)):
            yield
        for k in range(1, 25):
            self.hand.move_to(contact_x + side * 0.5 * k, push_y)
            yield
        self.hand.solid = False
        yield from self.follow(self._withdraw())
        yield from self.pause_script()


def film_demonstration(world: BlockWorld, placements: Sequence[Placement], camera: Camera, *,
                       random_state: int | None = None, max_frames: int = 5000) -> Episode:
    """A person does ``placements`` in ``world`` (changed in place), filmed by ``camera`` at its fps.

    The person is a seeded :class:`Demonstrator` (human-like motion, a small placement error); the
    episode keeps the camera's frames (what the robot may see) and, beside each, the world's truth
    (for scoring only).
    """
    start = {b: world.block(b).pose().x_mm for b in sorted(world.blocks)}
    definition = TaskDefinition("demonstration", start, tuple((p,) for p in placements))
    with EpisodeRecorder(world, camera, max_frames=max_frames) as recorder:
        Demonstrator(world, random_state=random_state).perform(definition, list(placements))
    return recorder.episode


def film_task(definition: TaskDefinition, *, demos: int, seed: int, jitter_mm: float = 3.0,
              perturb: float = 0.5, fps: float = 6.0, camera_fault: str | None = None) -> list[Episode]:
    """``demos`` filmed demonstrations of ``definition``, cycling through the orders the task allows
    (see :func:`film_demonstrations`)."""
    return film_demonstrations(definition.initial_scene(), definition.orders(), home_x_mm=definition.initial_x_mm,
                               demos=demos, seed=seed, jitter_mm=jitter_mm, perturb=perturb, fps=fps,
                               camera_fault=camera_fault)


def film_demonstrations(start: Mapping[str, ObjectState], orders: Sequence[Sequence[Placement]], *,
                        home_x_mm: Mapping[str, float], demos: int, seed: int, jitter_mm: float = 3.0,
                        perturb: float = 0.5, fps: float = 6.0, camera_fault: str | None = None,
                        specs: Mapping[str, BlockSpec] | None = None) -> list[Episode]:
    """``demos`` filmed demonstrations from the scene ``start``, cycling through ``orders`` of placements.

    For demonstration ``k`` the person sets the blocks out by hand (``home_x_mm`` for blocks in their
    start state, seeded jitter ``jitter_mm``, seed ``seed * 1000 + k``) and does the placements with
    seeded human motion; the camera (seeded perturbations at strength ``perturb``, ``fps`` frames a
    second; ``camera_fault`` breaks it on purpose, see :class:`~.camera.Camera`) films it. ``specs``:
    the blocks (default the built-in ones).
    """
    from .layout import LOCATION_X_MM
    from .staging import staged_world

    episodes = []
    for scene_seed, person_seed, placements in demonstration_seeds(orders, demos=demos, seed=seed):
        world = staged_world(dict(start), dict(LOCATION_X_MM), dict(home_x_mm), jitter_mm=jitter_mm,
                             random_state=scene_seed, specs=dict(specs) if specs is not None else None)
        camera = Camera(fps=fps, perturb=perturb, random_state=scene_seed, fault=camera_fault)
        episodes.append(film_demonstration(world, placements, camera, random_state=person_seed))
    return episodes


def demonstration_seeds(orders: Sequence[Sequence[Placement]], *, demos: int,
                        seed: int) -> list[tuple[int, int, Sequence[Placement]]]:
    """The plan of ``demos`` filmed demonstrations, in every world alike: demonstration ``k`` sets its scene
    out and seeds its camera with ``seed * 1000 + k``, seeds its person with ``seed * 1000 + k + 500``, and does
    ``orders[k % len(orders)]``; (scene seed, person seed, placements) each. :class:`WorldError` for fewer than
    one demonstration or no order."""
    if demos < 1:
        raise WorldError(f"demos must be at least 1, not {demos}")
    if not orders:
        raise WorldError("no order of placements to demonstrate")
    return [(seed * 1000 + k, seed * 1000 + k + 500, orders[k % len(orders)]) for k in range(demos)]
