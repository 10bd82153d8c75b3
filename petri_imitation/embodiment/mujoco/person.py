"""The person in the 3D scene: the 2D demonstrator's seeded human motion, with a hand in MuJoCo.

The person's hand is the grip body ``grip_person`` (:mod:`.hand`), moved along the strokes of
:mod:`petri_imitation.world.hand_motion` (minimum-jerk reach and lift-carry-place strokes with seeded
speed, heights and via point), in the blocks' plane. :meth:`Person.place` reaches the block's centre,
closes the hand, carries the block above the others to its target (aimed as the 2D person aims,
:meth:`~petri_imitation.world.demonstrator.SeededPerson.target_mm`: a named position's x on the table,
or centred on its supports, let go 1 mm above them, with a seeded aiming error of ``placement_sd_mm``),
opens, withdraws to rest and waits for the scene to come to rest. A block taken tilted is turned as it
rises (:func:`~petri_imitation.world.hand_motion.turn_shares`) so that it is set down the way it should
rest, as the 2D person does (:func:`~petri_imitation.world.demonstrator.righting_turn_rad`), and a block
taken turned about the vertical is set square again (:meth:`Person.squaring_turn_rad`). It reads the
scene itself (the person sees the world; the robot does not).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from ...states import ObjectState
from ...world.demonstrator import SeededPerson, demonstration_seeds, righting_turn_rad
from ...world.errors import WorldError
from ...world.hand_motion import HandTrajectory, HumanStyle, carry_trajectory, reach_trajectory, turn_shares
from ...world.layout import BLOCK_DEPTH_MM, LOCATION_X_MM, BlockSpec, Placement, TaskDefinition
from .film import Film
from .physics import MujocoSim

__all__ = ["Person", "REST_MM", "film_demonstrations_3d"]

REST_MM = (60.0, 260.0)
"""Where the person's hand waits, (x, y) mm."""
_CLEAR_MM = 4.0


class Person(SeededPerson):
    """A person acting in ``sim`` (see the module docstring): the 2D person's seeded habits
    (:class:`~petri_imitation.world.demonstrator.SeededPerson`: ``random_state`` seeds motion and aiming,
    ``style``, ``placement_sd_mm``, ``pause_s``, where a block is aimed), knowing the positions
    ``location_x_mm`` by name."""

    def __init__(self, sim: MujocoSim, *, random_state: int | None = 0, style: HumanStyle | None = None,
                 placement_sd_mm: float = 1.0, pause_s: float = 0.8,
                 location_x_mm: Mapping[str, float] = LOCATION_X_MM) -> None:
        super().__init__(random_state=random_state, style=style, placement_sd_mm=placement_sd_mm, pause_s=pause_s)
        self.sim = sim
        self.hand = sim.hands["person"]
        self.location_x_mm = dict(location_x_mm)
        self.hand.move_to(*REST_MM)

    def _spec(self, block: str) -> BlockSpec:
        return self.sim.block(block)

    def _centre_x_mm(self, block: str) -> float:
        return self.sim.pose_mm(block)[0]

    def _top_mm(self, block: str) -> float:
        return self.sim.top_mm(block)

    def position_x_mm(self, location: str) -> float:
        if location not in self.location_x_mm:
            raise WorldError(f"unknown location {location!r}; known: {', '.join(self.location_x_mm)}")
        return self.location_x_mm[location]

    def follow(self, trajectory: HandTrajectory, turn_rad: float = 0.0, vertical_rad: float = 0.0) -> None:
        """Move the hand along ``trajectory``, turning the wrist by ``turn_rad`` in all as it rises (and by
        ``vertical_rad`` about the vertical)."""
        if not turn_rad and not vertical_rad:
            self.sim.run_hand(trajectory.positions_mm[1:])
            return
        start = self.hand.angle_rad
        shares = turn_shares(trajectory.positions_mm)
        for (x, y), share in zip(trajectory.positions_mm[1:], shares[1:], strict=True):
            self.hand.move_to(float(x), float(y))
            self.hand.turn_to(start + turn_rad * float(share), vertical_rad * float(share))
            self.sim.step()

    def squaring_turn_rad(self, block: str) -> float:
        """The turn about the vertical (rad) that sets ``block`` square to the row again (its footprint's symmetry:
        a bar's half turn, a square's quarter); 0 when it is turned under 1 degree."""
        spec, rotation = self.sim.block(block), self.sim.rotation(block)
        period = math.pi / 2 if spec.width_mm == BLOCK_DEPTH_MM else math.pi
        turned = math.atan2(rotation[1, 0], rotation[0, 0])
        turn = round(turned / period) * period - turned
        return turn if abs(turn) > math.radians(1.0) else 0.0

    def righting_turn_rad(self, block: str) -> float:
        """The turn (rad) that sets ``block`` down the way it should rest (a bar on its long side, a square on
        any side); 0 when it is tilted under 1 degree."""
        return righting_turn_rad(self.sim.block(block), self.sim.pose_mm(block)[2])

    def pause(self) -> None:
        """Keep still for ``pause_s`` and until the scene rests (at most 3 s more)."""
        self.sim.step(int(round(self.pause_s / self.sim.dt_s)))
        self.sim.settle(3.0)

    def _clearance(self, block: str, start: tuple[float, float], goal: tuple[float, float]) -> float:
        """The height above the higher end the carry must pass at, to clear the blocks between."""
        spec = self.sim.block(block)
        half, width = spec.height_mm / 2, spec.width_mm / 2
        lo, hi = sorted((start[0], goal[0]))
        tops = [self.sim.top_mm(b) for b in self.sim.block_names if b != block
                and hi + width > self.sim.pose_mm(b)[0] > lo - width]
        highest = max(tops, default=0.0) + half + _CLEAR_MM
        return max(0.0, highest - max(start[1], goal[1]))

    def place(self, placement: Placement, *, offset_mm: float = 0.0) -> None:
        """Carry ``placement.block`` to its target (see the module docstring)."""
        sim, name = self.sim, placement.block
        x, y, _ = sim.pose_mm(name)
        self.follow(reach_trajectory(self.hand.position_mm, (x, y), dt_s=sim.dt_s, random_state=self.rng,
                                     style=self.style))
        if not self.hand.grasp(name):
            raise WorldError(f"the person could not grasp {name!r} at ({x:.1f}, {y:.1f}) mm")
        target = self.target_mm(placement, offset_mm)
        start = self.hand.position_mm
        stroke = carry_trajectory(start, target, dt_s=sim.dt_s, random_state=self.rng, style=self.style,
                                  clearance_mm=self._clearance(name, start, target))
        self.follow(stroke, self.righting_turn_rad(name), self.squaring_turn_rad(name))
        sim.step(2)
        self.hand.release()
        self.hand.turn_to(0.0)
        self.follow(carry_trajectory(self.hand.position_mm, REST_MM, dt_s=sim.dt_s, random_state=self.rng,
                                     style=self.style))
        self.pause()

    def perform(self, definition: TaskDefinition, order: Sequence[Placement] | None = None) -> list[Placement]:
        """Do the task (``order``: its placements; default a seeded choice among its orders), pausing at rest
        before and after."""
        return self.perform_placements(list(order) if order is not None else self.seeded_order(definition.orders()))

    def perform_placements(self, placements: Sequence[Placement]) -> list[Placement]:
        """Do ``placements`` in order, pausing at rest before and after each."""
        self.pause()
        for placement in placements:
            self.place(placement)
        return list(placements)


def film_demonstrations_3d(start: Mapping[str, ObjectState], orders: Sequence[Sequence[Placement]], *,
                           home_x_mm: Mapping[str, float], demos: int, seed: int, jitter_mm: float = 3.0,
                           perturb: float = 0.5, fps: float = 6.0, camera_fault: str | None = None,
                           specs: Mapping[str, BlockSpec] | None = None) -> list[Film]:
    """``demos`` demonstrations in the 3D scene, filmed by its fixed camera, as
    :func:`petri_imitation.world.demonstrator.film_demonstrations` does in 2D, on the same plan
    (:func:`~petri_imitation.world.demonstrator.demonstration_seeds`): demonstration ``k``'s blocks are set
    out as the 2D staging sets them and its camera (perturbations at ``perturb``, ``fps`` frames a second)
    seeded with its scene seed, its person with its person seed."""
    from .film import Recorder
    from .world import mujoco_world

    films = []
    for scene_seed, person_seed, placements in demonstration_seeds(orders, demos=demos, seed=seed):
        world = mujoco_world(start, home_x_mm, seed=scene_seed, jitter_mm=jitter_mm, perturb=perturb, specs=specs,
                             camera_fault=camera_fault, fps=fps)
        with Recorder(world.sim, world.camera) as recorder:
            Person(world.sim, random_state=person_seed).perform_placements(placements)
        world.close()
        films.append(recorder.film)
    return films
