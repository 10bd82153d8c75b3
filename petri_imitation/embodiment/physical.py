"""The physical 2D world as an embodiment: the pymunk block world, the NAO arms (or a plain hand), the camera.

:class:`PhysicalWorld` implements :class:`~.protocols.Embodiment`:

- its **sensor** renders the world's side-view camera (320 x 240 px, seeded perturbations) at
  the world's time: :class:`CameraSensor`;
- its **body** (:class:`ArmBody`) carries a block along the action's path, which the robot
  planned from what it *perceived*: the hand reaches the path's first point and grasps there
  (a grasp that finds no block there misses, and the action fails), follows the path, lets go
  at its end, withdraws, and the world settles. With ``robot`` (a
  :class:`petri_imitation.robot.executor.NaoRobot`) the NAO arm does it through IK with its
  joint and velocity limits, so the block goes where the arm can put it; the arm is the one
  that reaches both the path's start and end. When neither does (each NAO arm reaches only
  about 20 mm past the midline) and the path crosses the midline, the block is *handed over*:
  the first arm carries it to the path's point nearest the midline, the second arm's hand comes
  to it, the first lets go and the second grips within the same physics step, and the second arm
  carries it on. Without a robot, the world's own hand follows the path exactly;
- its **clock** is the physics (:meth:`wait` steps it).

Faults for experiments are physical: ``offsets_mm`` shifts the release point of an action along
x (physics turns it into a misalignment, a slide or a fall); ``arrange`` has a person rearrange
the blocks during an action. :meth:`correct` is the scripted person correcting an error (taps
misaligned blocks into line, puts other blocks where they should be: :class:`~.person_side.PersonSide`,
shared with the 3D world, with its rule that a block more than 11 mm off its spot is wrong). Both the
person and :meth:`truth` read the world itself: the person sees the world; the robot does not.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..robot.executor import NaoRobot
from ..robot.kinematics import ArmSide
from ..states import ObjectState, Scene
from ..world.camera import Camera
from ..world.demonstrator import Demonstrator
from ..world.episode import Episode, EpisodeRecorder
from ..world.hand_motion import reach_trajectory, turn_shares
from ..world.layout import LOCATION_X_MM, Placement
from ..world.physics import BlockWorld
from ..world.truth import true_scene
from .person_side import PersonSide
from .protocols import Action, Frame, Outcome

__all__ = ["ArmBody", "CameraSensor", "PhysicalWorld", "frames_of"]


def frames_of(episode: Episode) -> list[Frame]:
    """The camera frames of a recorded episode as the robot gets them: images and times, nothing else."""
    return [Frame(f.index, float(f.time_s), image=f.image) for f in episode.frames]


class CameraSensor:
    """Frames of the world's camera at the world's time.

    ``glitch_after``: action indices after which the first frame comes out blank (a camera
    glitch for experiments); ``actions`` counts the actions done so far (set by the body).
    """

    def __init__(self, world: BlockWorld, camera: Camera, *, glitch_after: set[int] | None = None) -> None:
        self.world = world
        self.camera = camera
        self.glitch_after = set(glitch_after or ())
        self.actions = 0
        self._glitched: set[int] = set()

    def frame(self) -> Frame:
        shot = self.camera.render(self.world)
        done = self.actions - 1
        if done in self.glitch_after and done not in self._glitched:
            self._glitched.add(done)
            blank = np.full_like(shot.image, 128)
            return Frame(shot.index, float(shot.time_s), image=blank)
        return Frame(shot.index, float(shot.time_s), image=shot.image)


def _shifted(path: NDArray[np.float64], offset_mm: float) -> NDArray[np.float64]:
    """``path`` bent so that it ends ``offset_mm`` further along x (a release off the planned point)."""
    if not offset_mm:
        return path
    ramp = np.linspace(0.0, 1.0, len(path)) ** 2
    out = np.array(path, dtype=float)
    out[:, 0] += offset_mm * ramp
    return out


class ArmBody:
    """Carries blocks in a :class:`PhysicalWorld` (see the module docstring)."""

    def __init__(self, owner: PhysicalWorld) -> None:
        self.owner = owner

    def carry(self, action: Action) -> Outcome:
        owner = self.owner
        k, owner.actions = owner.actions, owner.actions + 1
        owner.sensor.actions = owner.actions
        if action.path_mm is None or action.kind == "push":
            outcome = owner.push(action)
        else:
            offset = owner.offsets_mm.get(k, 0.0)
            path = _shifted(np.asarray(action.path_mm, dtype=float), offset)
            # an injected release fault lets go at once, off the point, as a hasty arm would
            outcome = owner.carry_along(action.block, path, turn_deg=action.turn_deg, settle=not offset)
        if k in owner.arrangements:
            owner.arrange(owner.arrangements[k])
        owner.world.settle(owner.settle_s)
        return outcome


class PhysicalWorld(PersonSide):
    """The pymunk block world seen by a camera and acted on by the NAO arms or a plain hand.

    ``robot``: the NAO arms (None: the world's own hand follows paths exactly); ``camera``:
    the robot's camera (default: the world camera with the full perturbation mix seeded by
    ``random_state``); ``offsets_mm``: action index -> release offset along x (mm);
    ``arrange``: action index -> the scene a person leaves during that action; ``glitch_after``:
    action indices after which the camera's first frame is blank; ``helps``, ``person_blunders``:
    the scripted person; ``settle_s``: longest wait after each action.
    """

    kind = "physical"

    def __init__(self, world: BlockWorld, *, robot: NaoRobot | None = None, camera: Camera | None = None,
                 offsets_mm: Mapping[int, float] | None = None, arrange: Mapping[int, Scene] | None = None,
                 glitch_after: set[int] | None = None, random_state: int = 0, helps: bool = True,
                 person_blunders: int = 0, settle_s: float = 3.0,
                 location_x_mm: Mapping[str, float] | None = None) -> None:
        self.world = world
        self.robot = robot
        self.camera = camera or Camera(random_state=random_state)
        self.sensor = CameraSensor(world, self.camera, glitch_after=glitch_after)
        self.body = ArmBody(self)
        self.offsets_mm = dict(offsets_mm or {})
        self.arrangements = dict(arrange or {})
        self.helps = helps
        self.person_blunders = person_blunders
        self.settle_s = settle_s
        self.location_x_mm = dict(location_x_mm or LOCATION_X_MM)
        self.person: Demonstrator = Demonstrator(world, random_state=random_state, placement_sd_mm=0.5)
        self.home = self.truth()
        self.home_x_mm = {b: world.block(b).pose().x_mm for b in self.home}
        self.actions = 0
        self.executions: list[dict[str, Any]] = []
        self.corrections: list[dict[str, Any]] = []

    # ------------------------------------------------------------------ the clock and the truth
    @property
    def time_s(self) -> float:
        return float(self.world.time_s)

    def wait(self, seconds: float) -> None:
        self.world.step(max(1, int(round(seconds / self.world.dt_s))))

    def truth(self) -> dict[str, ObjectState]:
        """The world's true scene: for scoring code and the scripted person only."""
        return true_scene(self.world)

    # ------------------------------------------------------------------ the body
    #: An arm "reaches" a point when its IK puts the hand within this distance of it, mm.
    REACH_MM = 1.0
    #: An arm holds a block at its place this long before it lets go, s (a block set down fast bounces
    #: in the grip, and let go mid-bounce it lands off-centre: plan-run nao_stack3, 8 mm).
    SETTLE_S = 0.3

    def reach_error_mm(self, side: ArmSide, point_mm: NDArray[np.float64]) -> float:
        """How far the ``side`` arm's hand stays from ``point_mm`` at best (IK within the joint limits), mm."""
        assert self.robot is not None
        robot = self.robot
        return float(robot.solvers[side].solve(robot.placement.to_torso(point_mm), robot.joints[side]).error_mm)

    def choose_arm(self, start_mm: NDArray[np.float64], end_mm: NDArray[np.float64]) -> ArmSide:
        """The arm that reaches both ends of a carry best (smallest worse IK error); ties to the start's side."""
        assert self.robot is not None
        first = self.robot.placement.side_for(float(start_mm[0]))
        scores: dict[ArmSide, tuple[float, bool]] = {}
        for side in self.robot.solvers:
            scores[side] = (max(self.reach_error_mm(side, p) for p in (start_mm, end_mm)), side != first)
        return min(scores, key=lambda s: scores[s])

    def _handover_index(self, path: NDArray[np.float64]) -> int | None:
        """Where a carry no single arm can do is handed over: the highest path point within 5 mm of the
        midline, when the path crosses it and the arms reach their ends; None otherwise."""
        assert self.robot is not None
        placement = self.robot.placement
        mid = placement.midline_x_mm
        if (path[0, 0] - mid) * (path[-1, 0] - mid) >= 0:
            return None
        near = np.flatnonzero(np.abs(path[:, 0] - mid) <= max(5.0, float(np.min(np.abs(path[:, 0] - mid)))))
        k = int(near[np.argmax(path[near, 1])])
        first, second = placement.side_for(float(path[0, 0])), placement.side_for(float(path[-1, 0]))
        legs = ((first, path[0]), (first, path[k]), (second, path[k]), (second, path[-1]))
        if any(self.reach_error_mm(side, p) > self.REACH_MM for side, p in legs):
            return None
        return k

    def carry_along(self, block: str, path: NDArray[np.float64], *, turn_deg: float = 0.0,
                    settle: bool = True) -> Outcome:
        """Reach the path's start, grasp whatever block is there, follow the path (turning the wrist by
        ``turn_deg`` over it), release (a NAO arm first holds the block at its place for
        :attr:`SETTLE_S` when ``settle``), withdraw."""
        if self.robot is None:
            return self._carry_with_hand(block, path, turn_deg)
        return self._carry_with_arm(block, path, turn_deg, settle_s=self.SETTLE_S if settle else 0.0)

    def _carry_with_hand(self, block: str, path: NDArray[np.float64], turn_deg: float) -> Outcome:
        world = self.world
        reach = reach_trajectory(world.hand.position_mm, path[0], dt_s=world.dt_s, random_state=0)
        world.run_hand(reach.positions_mm)
        if not world.grasp(block):
            return Outcome(False, f"the hand's grasp of {block!r} at {np.round(path[0], 1).tolist()} found no block",
                           {"arm": "hand"})
        if turn_deg:
            start, shares = world.hand.angle_rad, turn_shares(path)
            for (x, y), share in zip(path, shares, strict=True):
                world.hand.move_to(float(x), float(y), start + np.deg2rad(turn_deg) * float(share))
                world.step()
        else:
            world.run_hand(path)
        world.release()
        end = np.asarray(world.hand.position_mm, dtype=float)
        world.run_hand(np.linspace(end, end + (0.0, 80.0), max(2, int(0.3 / world.dt_s))))
        return Outcome(True, detail={"arm": "hand"})

    def _carry_with_arm(self, block: str, path: NDArray[np.float64], turn_deg: float,
                        settle_s: float) -> Outcome:
        world, robot = self.world, self.robot
        assert robot is not None
        side = self.choose_arm(path[0], path[-1])
        if max(self.reach_error_mm(side, p) for p in (path[0], path[-1])) > self.REACH_MM:
            k = self._handover_index(path)
            if k is not None:
                return self._hand_over(block, path, k, settle_s)
        self._park("right" if side == "left" else "left")
        hand = robot.attach(world, side)
        reach = reach_trajectory(hand.position_mm, path[0], dt_s=world.dt_s, random_state=0)
        robot.execute(world, reach.positions_mm, side=side)
        turns = np.deg2rad(turn_deg) * turn_shares(path) if turn_deg else 0.0
        carried = robot.execute(world, path, side=side, grasp=block, release=True, turn_rad=turns,
                                settle_s=settle_s)
        error = np.asarray(carried.error_mm, dtype=float)
        detail = {"arm": side, "max_error_mm": float(error.max()) if error.size else 0.0,
                  **({"wrist_turn_deg": round(float(turn_deg), 1)} if turn_deg else {}),
                  "final_error_mm": [float(v) for v in carried.final_error_mm],
                  "grasp_failed": bool(carried.grasp_failed)}
        self.executions.append({"block": block, "side": side, **detail})
        if carried.grasp_failed:
            return Outcome(False, f"the {side} arm's grasp of {block!r} at {np.round(path[0], 1).tolist()} "
                           "found no block", detail)
        end = np.asarray(hand.position_mm, dtype=float)
        robot.execute(world, np.linspace(end, end + (0.0, 60.0), max(2, int(0.3 / world.dt_s))), side=side)
        return Outcome(True, detail=detail)

    def _park(self, side: ArmSide) -> None:
        """Bring the ``side`` arm's hand back to its rest point if it is elsewhere (an idle hand left
        over a tower would hide the top block from the camera)."""
        world, robot = self.world, self.robot
        assert robot is not None
        hand = world.hands.get(robot.hand_name(side))
        if hand is None or hand.held is not None:
            return
        rest = np.asarray(robot.rest_mm[side], dtype=float)
        if float(np.hypot(*(np.asarray(hand.position_mm, dtype=float) - rest))) <= 5.0:
            return
        robot.execute(world, reach_trajectory(hand.position_mm, rest, dt_s=world.dt_s,
                                              random_state=0).positions_mm, side=side)

    def _hand_over(self, block: str, path: NDArray[np.float64], k: int, settle_s: float) -> Outcome:
        """The first arm carries ``block`` along ``path[:k + 1]``, hands it to the second at ``path[k]``,
        which carries it along ``path[k:]`` and lets go (see the module docstring)."""
        world, robot = self.world, self.robot
        assert robot is not None
        first = robot.placement.side_for(float(path[0, 0]))
        second: ArmSide = "right" if first == "left" else "left"
        giver, taker = robot.attach(world, first), robot.attach(world, second)
        robot.execute(world, reach_trajectory(giver.position_mm, path[0], dt_s=world.dt_s,
                                              random_state=0).positions_mm, side=first)
        leg1 = robot.execute(world, path[: k + 1], side=first, grasp=block)
        if leg1.grasp_failed:
            return Outcome(False, f"the {first} arm's grasp of {block!r} at {np.round(path[0], 1).tolist()} "
                           "found no block", {"arm": f"{first} -> {second}", "grasp_failed": True})
        robot.execute(world, reach_trajectory(taker.position_mm, path[k] + (0.0, 0.0), dt_s=world.dt_s,
                                              random_state=0).positions_mm, side=second)
        world.release(giver)
        taken = world.grasp(block, taker)
        withdraw = np.asarray(giver.position_mm, dtype=float)
        robot.execute(world, np.linspace(withdraw, withdraw + (0.0, 60.0), max(2, int(0.3 / world.dt_s))), side=first)
        self._park(first)  # an idle arm left over the midline would hide the blocks from the camera
        if not taken:
            return Outcome(False, f"the hand-over of {block!r} at {np.round(path[k], 1).tolist()} failed: the "
                           f"{second} hand could not grip it", {"arm": f"{first} -> {second}"})
        leg2 = robot.execute(world, path[k:], side=second, release=True, settle_s=settle_s)
        errors = np.concatenate([np.asarray(leg1.error_mm, float), np.asarray(leg2.error_mm, float)])
        detail = {"arm": f"{first} -> {second}", "handover_mm": [round(float(v), 1) for v in path[k]],
                  "max_error_mm": float(errors.max()) if errors.size else 0.0,
                  "final_error_mm": [float(v) for v in leg2.final_error_mm], "grasp_failed": False}
        self.executions.append({"block": block, "side": f"{first} -> {second}", **detail})
        end = np.asarray(taker.position_mm, dtype=float)
        robot.execute(world, np.linspace(end, end + (0.0, 60.0), max(2, int(0.3 / world.dt_s))), side=second)
        return Outcome(True, detail=detail)

    def push(self, action: Action) -> Outcome:
        """A learned tap: the hand (the arm that reaches the push's line, or the plain hand) comes down
        beside the block, turns solid and follows ``action.path_mm``, the line its contact side must
        follow (planned from the percept, :func:`~petri_imitation.task.targets.push_path`), backs
        off, and withdraws."""
        world = self.world
        if action.path_mm is None or len(action.path_mm) < 2:
            return Outcome(False, f"a push of {action.block!r} needs a planned path", {"arm": "push"})
        line = np.asarray(action.path_mm, dtype=float)
        side = 1.0 if line[0, 0] > line[-1, 0] else -1.0
        centre_line = line + (side * world.hand.radius_mm, 0.0)  # the hand's centre, its side on the line
        back = np.linspace(centre_line[-1], centre_line[-1] + (side * 12.0, 0.0), max(2, int(0.1 / world.dt_s)))
        above = centre_line[0] + (0.0, 40.0)
        if self.robot is None:
            hand = world.hand
            world.run_hand(reach_trajectory(hand.position_mm, above, dt_s=world.dt_s, random_state=0).positions_mm)
            world.run_hand(np.linspace(above, centre_line[0], max(2, int(0.3 / world.dt_s))))
            hand.solid = True
            world.run_hand(centre_line)
            world.run_hand(back)
            hand.solid = False
            world.run_hand(np.linspace(back[-1], back[-1] + (0.0, 80.0), max(2, int(0.3 / world.dt_s))))
            return Outcome(True, detail={"arm": "hand", "kind": "push"})
        arm = self.choose_arm(centre_line[0], centre_line[-1])
        self._park("right" if arm == "left" else "left")
        hand = self.robot.attach(world, arm)
        self.robot.execute(world, reach_trajectory(hand.position_mm, above, dt_s=world.dt_s,
                                                   random_state=0).positions_mm, side=arm)
        self.robot.execute(world, np.linspace(above, centre_line[0], max(2, int(0.3 / world.dt_s))), side=arm)
        hand.solid = True
        pushed = self.robot.execute(world, np.vstack([centre_line, back[1:]]), side=arm)
        hand.solid = False
        end = np.asarray(hand.position_mm, dtype=float)
        self.robot.execute(world, np.linspace(end, end + (0.0, 60.0), max(2, int(0.3 / world.dt_s))), side=arm)
        error = np.asarray(pushed.error_mm, dtype=float)
        return Outcome(True, detail={"arm": arm, "kind": "push",
                                     "max_error_mm": float(error.max()) if error.size else 0.0})

    # ------------------------------------------------------------------ the person (see PersonSide)
    def _told(self, state: ObjectState, there: ObjectState) -> str:
        return there.location  # the 2D person knows the layout's names only

    def _block_x_mm(self, block: str) -> float | None:
        return self.world.block(block).pose().x_mm if block in self.world.blocks else None

    def _fell(self, block: str) -> bool:
        return self.world.block(block).pose().y_mm < 0

    def correct(self, target: Mapping[str, ObjectState]) -> dict[str, Any]:
        """The person corrects the error towards ``target``: taps misaligned blocks, places the others.

        Raises LookupError when the person does not help or a block has left the table. With
        ``person_blunders`` left, the person instead puts the first wrong block on the table at L.
        """
        truth, off_spot = self._before_correcting(target)
        target = self.in_world_terms(target)
        if self.person_blunders > 0:
            self.person_blunders -= 1
            wrong = sorted(b for b in target if truth[b] != target[b] or b in off_spot)
            self.person.place(Placement(wrong[0], "L"))
            record: dict[str, Any] = {"kind": "place", "blocks": wrong[:1], "blunder": True}
            self.corrections.append(record)
            return record
        same_support = [b for b in sorted(truth) if target.get(b, truth[b]).support == truth[b].support]
        with EpisodeRecorder(self.world, self.camera, max_frames=20_000) as film:  # the robot watches
            tapped = [b for b in same_support if not truth[b].aligned and self.person.tap(b)]
            self.arrange(target)
            self.world.settle(self.settle_s)
            for _ in range(4):  # a few still frames after the correction
                self.wait(1.0 / self.camera.fps)
        return self._corrected(truth, target, off_spot, tapped, frames_of(film.episode))  # what the camera saw
