"""The 3D world as an embodiment: the MuJoCo scene, the NAO's arms, the fixed camera.

:class:`MujocoWorld` implements :class:`~petri_imitation.embodiment.protocols.Embodiment` as
:class:`~petri_imitation.embodiment.physical.PhysicalWorld` does for the 2D world:

- its **sensor** (:class:`MujocoSensor`) renders the fixed camera (320 x 240, seeded perturbations) at
  the world's time;
- its **body** (:class:`NaoBody`) carries a block along the action's path, planned from what the robot
  *perceived*: the arm that reaches both the path's ends (the NAO's right arm works on the camera's
  left) brings its fingertips to the path's start along a reach stroke, waits to arrive (1 mm, at most
  1 s), closes the hand (a grasp that finds no block's centre within 8 mm misses and the action fails),
  follows the path point by point, arrives, opens, and lifts the hand 60 mm; the world then settles.
  Every point goes through the IK and the joints' velocity limits (:mod:`.arm`), so the block goes where
  the simulated arm really puts it, turned as the simulated wrist turns it; with ``wrist="hold"`` the IK
  also keeps the held block's turn, or turns it by the action's ``turn_deg`` (a learned correction that
  sets a tilted block right), as far as the joint ranges allow; with ``grip="full"`` (the block follows the hand's
  whole rotation) it keeps the block square too, or turns it about the vertical by ``turn_vertical_deg`` (a
  block perceived turned set square), choosing the arm and the posture to close the hand in that leave the wrist
  room for it, the block lifted at least 30 mm, the turn begun once it is 10 mm clear and finished at the top,
  and carried on in place while the wrist's own joint angles say the turn fell short;
- its **clock** is the simulation (:meth:`MujocoWorld.wait` steps it).

``offsets_mm`` shifts an action's release point along x, and ``arrange`` has a person rearrange the blocks
during an action (faults for experiments, as in 2D); :meth:`MujocoWorld.correct` is the person correcting
an error while the robot's camera films it (the 3D person puts blocks right by hand; it does not tap). The
person's side (what counts as wrong, with the rule that a table block more than 11 mm off its spot is wrong,
and the order the person puts blocks right in) is the 2D world's, :class:`~..person_side.PersonSide`.
:meth:`MujocoWorld.truth` is the true scene (:mod:`.truth`), for scoring only. :func:`mujoco_world` stages
a world in a scene the way the 2D staging does (same positions, same seeded jitter).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...robot.kinematics import ArmSide
from ...states import ObjectState, Scene
from ...world.hand_motion import reach_trajectory, turn_shares
from ...world.layout import BLOCKS, LOCATION_X_MM, BlockSpec
from ...world.staging import staged_world
from ..person_side import PersonSide
from ..physical import _shifted
from ..protocols import Action, Frame, Outcome, Percept, Perception
from .arm import in_plane_rad
from .camera import MujocoCamera
from .film import Recorder
from .person import Person
from .physics import MujocoSim
from .scene import SceneSpec, default_urdf
from .truth import true_scene_3d

__all__ = ["MujocoSensor", "MujocoWorld", "NaoBody", "mujoco_world", "watch"]

#: How high a block is lifted before a turn about the vertical begins, mm.
CLEAR_MM = 10.0
#: How high above the higher end of its path a block is at least lifted to be turned about the vertical, mm: the
#: turn tips it (the wrist gives its tips for the turn), and a tipped 88 mm bar's low corner drops 10 mm and more.
SQUARING_LIFT_MM = 30.0
#: A squaring carry whose wrist, by the robot's own joint angles, turned short of the turn asked by more than this
#: (degrees) is followed by another (a fresh grasp where the block was let go), at most :data:`SQUARING_REPEATS` times:
#: the camera does not see a turn under about 10 degrees, so the robot checks its own wrist instead.
SQUARING_SHORT_DEG = 2.0
SQUARING_REPEATS = 2
#: NAO arm rest points (x, y) mm, by the NAO's side (its right arm on the camera's left).
REST_MM: dict[ArmSide, tuple[float, float]] = {"right": (-120.0, 160.0), "left": (120.0, 160.0)}


class MujocoSensor:
    """Frames of the world's camera at the world's time."""

    def __init__(self, camera: MujocoCamera) -> None:
        self.camera = camera

    def frame(self) -> Frame:
        shot = self.camera.render()
        return Frame(shot.index, shot.time_s, image=shot.image)


def watch(world: MujocoWorld, perception: Perception, frames: int) -> list[Percept]:
    """What ``perception`` perceives (from a fresh start) in ``frames`` camera frames of ``world``, one a frame
    period apart while the world runs on: its percepts, in order."""
    reset = getattr(perception, "reset", None)
    if callable(reset):
        reset()
    percepts = []
    for _ in range(frames):
        world.wait(1.0 / world.camera.fps)
        percepts.append(perception.perceive(world.sensor.frame()))
    return percepts


def _clear_shares(path: NDArray[np.float64], clear_mm: float = CLEAR_MM) -> NDArray[np.float64]:
    """How much of a turn about the vertical is done at each point of a carry, from 0 to 1: none until the block has
    risen ``clear_mm`` (so that it does not drag what it rested on round with it), then as it rises on (never going
    back); as :func:`~petri_imitation.world.hand_motion.turn_shares` when the carry rises no higher."""
    gained = np.maximum.accumulate(np.asarray(path, dtype=float)[:, 1] - float(path[0, 1]))
    if gained[-1] <= clear_mm * 1.5:
        return turn_shares(path)
    return np.asarray(np.clip((gained - clear_mm) / (gained.max() - clear_mm), 0.0, 1.0), dtype=float)


def _lifted(path: NDArray[np.float64], lift_mm: float = SQUARING_LIFT_MM) -> tuple[NDArray[np.float64], int]:
    """``path`` ((T, 2) mm) raised smoothly so that its highest point is at least ``lift_mm`` above its higher end (its
    ends kept), and the index of that highest point (where a turn about the vertical is finished)."""
    path = np.asarray(path, dtype=float)
    top = int(np.argmax(path[:, 1]))
    extra = max(0.0, max(float(path[0, 1]), float(path[-1, 1])) + lift_mm - float(path[top, 1]))
    if extra <= 0.0 or len(path) < 3:
        return path, top
    if top in (0, len(path) - 1):
        top = len(path) // 2
    s = np.concatenate([np.linspace(0.0, 1.0, top + 1), np.linspace(1.0, 0.0, len(path) - top)[1:]])
    raised = path.copy()
    raised[:, 1] += extra * s * s * (3.0 - 2.0 * s)  # smoothstep up to the top and down again
    return raised, top


def _tips_deg(motion: NDArray[np.float64]) -> float:
    """The larger of a held block's tips (degrees) under the hand's rotation ``motion`` (3, 3) since it closed: in the
    camera's plane, and towards or away from the camera."""
    return float(np.degrees(max(abs(in_plane_rad(motion)), abs(np.arctan2(motion[1, 2], motion[2, 2])))))


class NaoBody:
    """Carries blocks in a :class:`MujocoWorld` with the NAO's arms (see the module docstring)."""

    #: An arm "reaches" a point when the IK puts its fingertips within this distance of it, mm.
    REACH_MM = 1.0
    ARRIVE_MM = 1.0

    def __init__(self, owner: MujocoWorld) -> None:
        self.owner = owner

    def carry(self, action: Action) -> Outcome:
        owner = self.owner
        k, owner.actions = owner.actions, owner.actions + 1
        if action.path_mm is None or action.kind == "push":
            outcome = Outcome(False, "the 3D body cannot push yet (only carry)", {"arm": "none"})
        else:
            path = _shifted(np.asarray(action.path_mm, dtype=float), owner.offsets_mm.get(k, 0.0))
            outcome = self.carry_along(action.block, path, turn_deg=action.turn_deg,
                                       turn_vertical_deg=action.turn_vertical_deg)
        if k in owner.arrangements:
            owner.arrange(owner.arrangements[k])
        owner.sim.settle(owner.settle_s)
        return outcome

    def choose_arm(self, start: NDArray[np.float64], end: NDArray[np.float64]) -> tuple[ArmSide, float]:
        """The arm whose worse IK error over the path's two ends is smallest, and that error (mm)."""
        arms = self.owner.sim.arms
        scores = {side: max(d.reach_error_mm(*start), d.reach_error_mm(*end)) for side, d in arms.items()}
        side = min(scores, key=lambda s: scores[s])
        return side, scores[side]

    def choose_squaring_arm(self, path: NDArray[np.float64], vertical: NDArray[np.float64]) -> \
            tuple[ArmSide, float, NDArray[np.float64] | None]:
        """For a carry that turns its block by ``vertical`` ((T,) rad) about the vertical: of the arms that reach
        both ends of ``path``, the one that comes nearest the turn (:meth:`.arm.ArmDrive.squaring_grasp`); (the arm,
        its reach error mm, the posture to close the hand in)."""
        arms = self.owner.sim.arms
        scores = {side: max(d.reach_error_mm(*path[0]), d.reach_error_mm(*path[-1])) for side, d in arms.items()}
        reaching = [s for s in scores if scores[s] <= self.REACH_MM] or [min(scores, key=lambda s: scores[s])]
        found = {s: arms[s].squaring_grasp(path, vertical) for s in reaching}
        side = min(found, key=lambda s: found[s][0])
        return side, scores[side], found[side][1]

    def _turns_vertically(self) -> bool:
        """The held wrist of a rigid grip: it can turn a block about the vertical."""
        return self.owner.wrist == "hold" and self.owner.grip == "full"

    def _track(self, side: ArmSide, points: NDArray[np.float64], keep: list[float] | None = None,
               vertical: list[float] | None = None) -> list[float]:
        sim, drive = self.owner.sim, self.owner.sim.arms[side]
        errors = []
        for k, (x, y) in enumerate(points):
            if keep is not None:
                drive.keep = keep[k]
            if vertical is not None:
                drive.keep_yaw = vertical[k]
                drive.turning = vertical[k] != vertical[-1]  # once turned, level again before it comes down
            drive.aim(float(x), float(y))
            sim.step()
            errors.append(float(np.hypot(*(drive.fingertip_mm() - (x, y)))))
        return errors

    def _arrive(self, side: ArmSide, point: NDArray[np.float64], max_s: float = 1.0, *,
                turning: bool = False) -> float:
        """Wait (at most ``max_s``) for the fingertips to come within ``ARRIVE_MM`` of ``point``; ``turning``: also for
        the hand's turn about the vertical to come within a degree of the one asked (the pose solved again every
        step, as the held wrist turns on)."""
        sim, drive = self.owner.sim, self.owner.sim.arms[side]
        drive.aim(float(point[0]), float(point[1]))
        last = np.inf
        for k in range(int(max_s / sim.dt_s)):
            near = np.hypot(*(drive.fingertip_mm() - point)) <= self.ARRIVE_MM
            if turning:
                motion = drive.hand_motion()
                miss = abs(float(np.arctan2(motion[1, 0], motion[0, 0])) - drive.keep_yaw)
                if near and (miss < np.radians(1.0) or (k % 12 == 11 and miss > last - np.radians(0.2))):
                    break  # turned as asked, or no longer turning on
                last = miss if k % 12 == 11 else last
                drive.aim(float(point[0]), float(point[1]))
            elif near:
                break
            sim.step()
        return float(np.hypot(*(drive.fingertip_mm() - point)))

    def carry_along(self, block: str, path: NDArray[np.float64], *, turn_deg: float = 0.0,
                    turn_vertical_deg: float = 0.0, repeats: int = SQUARING_REPEATS) -> Outcome:
        """Reach the path's start, grasp whatever block is there, follow the path holding the hand's
        orientation (turned by ``turn_deg`` in the camera's plane as the block rises,
        :func:`~petri_imitation.world.hand_motion.turn_shares`, and, with a rigid grip and the held wrist, by
        ``turn_vertical_deg`` about the vertical) as far as the wrist allows, release, withdraw. A turn about the
        vertical that the wrist, by its joint angles, left short by over :data:`SQUARING_SHORT_DEG` is carried on
        in place by up to ``repeats`` more such carries."""
        outcome = self._carry_once(block, path, turn_deg=turn_deg, turn_vertical_deg=turn_vertical_deg)
        reached = outcome.detail.get("wrist_turn_vertical_deg")
        short = turn_vertical_deg - (float(reached) if isinstance(reached, int | float) else turn_vertical_deg)
        if not (outcome.ok and self._turns_vertically() and repeats > 0 and abs(short) > SQUARING_SHORT_DEG):
            return outcome
        end = np.asarray(path, dtype=float)[-1]
        return self.carry_along(block, np.tile(end, (len(path), 1)), turn_vertical_deg=short, repeats=repeats - 1)

    def _carry_once(self, block: str, path: NDArray[np.float64], *, turn_deg: float,
                    turn_vertical_deg: float) -> Outcome:
        """One carry of :meth:`carry_along` (no repeat)."""
        sim = self.owner.sim
        if block not in sim.block_names:
            return Outcome(False, f"no block {block!r} in the scene (present: {', '.join(sim.block_names)})",
                           {"arm": "none"})
        squaring = bool(turn_vertical_deg) and self._turns_vertically()
        top = len(path) - 1
        if squaring:  # lifted well clear, turned on the way up and finished at the top, let down holding that turn
            path, top = _lifted(path)
        shares = turn_shares(path) if turn_deg or turn_vertical_deg else np.zeros(len(path))
        vertical = np.radians(turn_vertical_deg) * (_clear_shares(path[:top + 1]) if squaring else _clear_shares(path))
        if squaring:
            vertical = np.concatenate([vertical, np.full(len(path) - top - 1, vertical[-1])])
        posture: NDArray[np.float64] | None = None
        if squaring:
            side, reach_error, posture = self.choose_squaring_arm(path, vertical)
        else:
            side, reach_error = self.choose_arm(path[0], path[-1])
        detail: dict[str, Any] = {"arm": side, "reach_error_mm": round(reach_error, 2)}
        if reach_error > self.REACH_MM:
            return Outcome(False, f"neither NAO arm reaches both ends of the carry of {block!r} "
                           f"({np.round(path[0], 1).tolist()} -> {np.round(path[-1], 1).tolist()})", detail)
        drive, grip = sim.arms[side], sim.hands[f"nao_{side}"]
        reach = reach_trajectory(drive.fingertip_mm(), path[0], dt_s=sim.dt_s, random_state=0)
        self._track(side, reach.positions_mm[1:])
        if posture is not None:  # close the hand in a posture that leaves the turn room
            drive.goal = posture
            sim.step(int(1.0 / sim.dt_s))
        drive.squaring = drive.turning = squaring
        self._arrive(side, path[0])
        drive.grasped = drive.hand_rotation()  # the robot's own wrist, as its joints say
        if not grip.grasp(block):
            drive.grasped, drive.squaring, drive.turning = None, False, False
            self.owner.executions.append({"block": block, "side": side, **detail, "grasp_failed": True})
            return Outcome(False, f"the NAO's {side} hand's grasp of {block!r} at {np.round(path[0], 1).tolist()} "
                           "found no block", {**detail, "grasp_failed": True})
        keep = [float(np.radians(turn_deg) * share) for share in shares]
        held = keep if self.owner.wrist == "hold" else None
        if squaring:
            errors = self._track(side, path[:top + 1], held[:top + 1] if held else None,
                                 [float(v) for v in vertical[:top + 1]])
            drive.turning = True
            self._arrive(side, path[top], 2.0, turning=True)  # the turn finished in the air, as far as it goes
            motion = drive.hand_motion()
            reached = float(np.arctan2(motion[1, 0], motion[0, 0]))  # kept (not fought for) on the way down
            errors += self._track(side, path[top + 1:], held[top + 1:] if held else None,
                                  [reached] * (len(path) - top - 1))
            drive.turning = False
            self._arrive(side, path[-1], 1.0)
        else:
            errors = self._track(side, path, held)
            self._arrive(side, path[-1], 1.0)
        final = drive.fingertip_mm() - path[-1]
        turned = float(np.degrees(drive.hand_turn()))  # how far the wrist really turned
        motion = drive.hand_motion()  # and about the vertical (what a rigid grip gives the block: grip="full")
        released_yaw = round(float(np.degrees(np.arctan2(motion[1, 0], motion[0, 0]))), 2)
        turned_vertical = round(float(np.degrees(np.arctan2(motion[1, 0], motion[0, 0]))), 2)
        tipped = round(_tips_deg(motion), 2)
        grip.release()
        drive.keep = drive.grasped = None
        drive.keep_yaw, drive.squaring, drive.turning = 0.0, False, False
        end = drive.fingertip_mm()
        self._track(side, np.linspace(end, end + (0.0, 60.0), max(2, int(0.3 / sim.dt_s))))
        detail.update({"max_error_mm": float(max(errors, default=0.0)),
                       "final_error_mm": [float(v) for v in final], "grasp_failed": False,
                       "wrist_turn_deg": round(turned, 2), "wrist_turn_asked_deg": round(float(turn_deg), 2),
                       "wrist_missed_deg": round(turned - float(turn_deg), 2),
                       **({"wrist_turn_vertical_deg": turned_vertical,
                           "wrist_turn_vertical_asked_deg": round(float(turn_vertical_deg), 2),
                           "released_tip_deg": tipped}
                          if turn_vertical_deg else {})})
        sim.settle(self.owner.settle_s)
        x, y, angle = sim.pose_mm(block)  # the world's own record (scoring only), not the robot's outcome
        rotation = sim.rotation(block)
        self.owner.executions.append({"block": block, "side": side, **detail,
                                      "placed_error_mm": [round(x - path[-1, 0], 2), round(y - path[-1, 1], 2)],
                                      "placed_angle_deg": round(float(np.degrees(angle)), 2),
                                      "placed_yaw_deg": round(float(np.degrees(np.arctan2(rotation[1, 0],
                                                                                          rotation[0, 0]))), 2),
                                      "released_yaw_deg": released_yaw})
        return Outcome(True, detail=detail)


class MujocoWorld(PersonSide):
    """The MuJoCo scene seen by its fixed camera and acted on by the NAO's arms (see the module docstring).

    ``sim``: the simulation; ``camera``: the robot's camera (default: perturbations at 0.5 seeded by
    ``random_state``); ``offsets_mm``: action index -> release offset along x (mm); ``settle_s``: the
    longest wait after each action; ``location_x_mm``: the named positions' x (the truth's names); ``wrist``:
    ``"hold"`` (a held block's turn is controlled: kept, or turned by the action's ``turn_deg``) or ``"free"``
    (the IK aims the fingertips only, and the hand, with the block, turns however the arm's pose turns it;
    ``turn_deg`` is not honoured); ``grip``: what of the NAO hand's rotation a held block follows, ``"plane"`` (its
    turn in the camera's plane only) or ``"full"`` (its whole rotation, as a block held rigidly in the fingers; a held
    wrist then keeps the block's turn about the vertical as well as in the camera's plane, as far as the joint
    ranges allow; the turn towards the camera is left free: a block let go on a flat support lands flat on it).
    """

    kind = "mujoco"

    def __init__(self, sim: MujocoSim, *, camera: MujocoCamera | None = None,
                 offsets_mm: Mapping[int, float] | None = None, arrange: Mapping[int, Scene] | None = None,
                 random_state: int = 0, settle_s: float = 3.0, helps: bool = True,
                 location_x_mm: Mapping[str, float] | None = None, wrist: str = "hold", grip: str = "plane") -> None:
        if wrist not in ("hold", "free"):
            raise ValueError(f"wrist must be 'hold' or 'free', not {wrist!r}")
        if grip not in ("plane", "full"):
            raise ValueError(f"grip must be 'plane' or 'full', not {grip!r}")
        self.wrist, self.grip = wrist, grip
        self.sim = sim
        sim.grip = grip
        self.arrangements = dict(arrange or {})
        self.helps = helps
        self.corrections: list[dict[str, Any]] = []
        self.camera = camera or MujocoCamera(sim, random_state=random_state)
        self.sensor = MujocoSensor(self.camera)
        self.body = NaoBody(self)
        self.offsets_mm = dict(offsets_mm or {})
        self.settle_s = float(settle_s)
        self.location_x_mm = dict(location_x_mm or LOCATION_X_MM)
        self.actions = 0
        self.executions: list[dict[str, Any]] = []
        for side, drive in sim.arms.items():
            drive.hold_yaw = grip == "full" and wrist == "hold"  # a rigid grip's held wrist keeps both turns
            q, _ = drive.solve(*REST_MM[side], restarts=None)
            drive.hold(q)
            sim.hands[f"nao_{side}"].place_m(drive.fingertip_m(), drive.hand_turn())
        sim.mj.mj_forward(sim.model, sim.data)
        self.person = Person(sim, random_state=random_state, placement_sd_mm=0.5, location_x_mm=self.location_x_mm)
        self.home = self.truth()
        self.home_x_mm = {b: sim.pose_mm(b)[0] for b in sim.block_names}

    # ------------------------------------------------------------------ the person (see PersonSide)
    def _told(self, state: ObjectState, there: ObjectState) -> str:
        return state.location  # the 3D person knows the robot's names too (location_x_mm)

    def _block_x_mm(self, block: str) -> float | None:
        return self.sim.pose_mm(block)[0] if block in self.sim.block_names else None

    def _fell(self, block: str) -> bool:
        return self.sim.fell(block)

    def correct(self, target: Mapping[str, ObjectState]) -> dict[str, Any]:
        """The person corrects the error towards ``target``, filmed by the robot's camera: each block not in its
        target state, or more than :attr:`SPOT_TOLERANCE_MM` off its spot on the table, is put there by hand (a
        misaligned block is picked up and set down centred: the 3D person does not tap). LookupError when the
        person does not help or a block has left the table."""
        truth, off_spot = self._before_correcting(target)
        with Recorder(self.sim, self.camera, max_frames=20_000) as film:  # the robot watches
            self.arrange(dict(target))
            self.sim.settle(self.settle_s)
            self.wait(4.0 / self.camera.fps)
        return self._corrected(truth, self.in_world_terms(target), off_spot, [], list(film.film.frames))

    @property
    def time_s(self) -> float:
        return self.sim.time_s

    def wait(self, seconds: float) -> None:
        self.sim.step(max(1, int(round(seconds / self.sim.dt_s))))

    def truth(self) -> dict[str, ObjectState]:
        """The world's true scene, positions named by the built-in layout: for scoring code only."""
        return true_scene_3d(self.sim)

    def close(self) -> None:
        """Free the camera's GL context (the world can still step, but no longer see)."""
        self.camera.close()

    def film(self, *, perturb: float = 0.0, random_state: int = 1, max_frames: int = 20_000) -> Recorder:
        """A second camera filming the world from now on (use as a context manager or ``__enter__``)."""
        return Recorder(self.sim, MujocoCamera(self.sim, perturb=perturb, random_state=random_state),
                        max_frames=max_frames)


def mujoco_world(scene: Mapping[str, ObjectState], home_x_mm: Mapping[str, float], *, seed: int,
                 jitter_mm: float = 3.0, perturb: float = 0.5, specs: Mapping[str, BlockSpec] | None = None,
                 camera_fault: str | None = None, positions_mm: Mapping[str, float] | None = None,
                 urdf: Path | None = None, with_nao: bool = True, fps: float = 6.0, **options: Any) -> MujocoWorld:
    """A fresh 3D world standing in ``scene``, set out as the 2D staging sets it (same positions, same seeded
    jitter), with the NAO (from ``urdf``, default :func:`.scene.default_urdf`) and a camera; ``options`` go to
    :class:`MujocoWorld`. ``positions_mm``: x of the scene's position names when not the built-in layout's."""
    own_names = any(s.location not in LOCATION_X_MM for s in scene.values())
    where = dict(positions_mm) if positions_mm and own_names else dict(LOCATION_X_MM)
    flat = staged_world(dict(scene), where, dict(home_x_mm), jitter_mm=jitter_mm, random_state=seed,
                        specs=dict(specs) if specs is not None else None)
    poses = {b: flat.block(b).pose() for b in scene}
    spec_map = dict(specs) if specs is not None else dict(BLOCKS)
    nao_urdf = (urdf or default_urdf()) if with_nao else None
    sim = MujocoSim(SceneSpec({b: spec_map[b] for b in scene}, {b: p.x_mm for b, p in poses.items()}, urdf=nao_urdf),
                    random_state=seed)
    for b, p in sorted(poses.items(), key=lambda item: item[1].y_mm):
        sim.set_block(b, p.x_mm, p.y_mm + 0.2, p.angle_rad)
    sim.settle(2.0)
    camera = MujocoCamera(sim, fps=fps, perturb=perturb, random_state=seed, fault=camera_fault)
    names = {**LOCATION_X_MM, **dict(positions_mm or {})}
    return MujocoWorld(sim, camera=camera, random_state=seed, location_x_mm=names, **options)
