"""Execute a planned hand trajectory with the NAO arm in the block world, step by step through IK.

Each world step the follower takes the planned point for the current time (world mm), maps it into
the torso frame (:class:`~petri_imitation.robot.placement.TablePlacement`), solves IK warm-started
from the arm's current joints, cuts each joint's change to its velocity limit times the step, and
computes where the hand really is by forward kinematics. That point, projected back onto the world
plane, is where the world's robot hand is driven (:meth:`Hand.move_to`), so a block it holds goes
where the arm can put it, not where the plan said: a target out of reach or a lagging joint becomes
an off-centre placement that the physics then settles (or topples).

Phases of one execution: *lead-in* (hold the first planned point until the hand is there, the arm
stops moving, or ``max_wait_s`` passes; then grasp), *run* (follow the plan by its own clock),
*arrival* (hold the last point the same way; then release). The world's robot hands are named
``robot_left`` and ``robot_right`` and are added on first use at the arm's rest posture.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from petri_imitation.robot.errors import ExecutionError
from petri_imitation.robot.ik import IKSolver
from petri_imitation.robot.kinematics import ArmSide, NaoArm
from petri_imitation.robot.placement import DEFAULT_PLACEMENT, TablePlacement

__all__ = ["Execution", "NaoRobot", "TrajectoryFollower"]

_STILL_RAD = 1e-6
_WORLD_API = ("dt_s", "time_s", "hands", "controllers", "add_hand", "grasp", "release", "step")
_RESEARCH_EVERY = 10
_PHASES = ("lead_in", "run", "arrival")


class _WorldLike(Protocol):
    """What the executor needs of :class:`petri_imitation.world.physics.BlockWorld`."""

    dt_s: float
    time_s: float
    hands: dict[str, Any]
    controllers: list[Any]

    def add_hand(self, name: str, x_mm: float, y_mm: float, kind: str = ...) -> Any: ...

    def grasp(self, name: str, hand: Any = ...) -> bool: ...

    def release(self, hand: Any = ...) -> str | None: ...

    def step(self, steps: int = ...) -> None: ...


@dataclass(frozen=True)
class Execution:
    """What the arm did, one row per world step.

    ``times_s`` (T,): world time at the end of each step; ``phase`` (T,): ``"lead_in"``, ``"run"``
    or ``"arrival"``; ``planned_mm`` / ``achieved_mm`` (T, 2): the plan's point and the hand's
    point in the world; ``joints`` (T, 5) rad; ``reached`` (T,): IK reached the planned point;
    ``velocity_limited`` (T,): a joint's step was cut to its velocity limit; ``at_joint_limit``
    (T,): a joint sat at an end of its range; ``off_plane_mm`` (T,): the hand's distance from the
    world plane (dropped by the projection). ``grasped``: the block gripped at the start (None when
    none was asked or the grasp failed); ``grasp_failed``: a grasp was asked and failed;
    ``released``: the block let go at the end.
    """

    side: ArmSide
    times_s: NDArray[np.float64]
    phase: tuple[str, ...]
    planned_mm: NDArray[np.float64]
    achieved_mm: NDArray[np.float64]
    joints: NDArray[np.float64]
    reached: NDArray[np.bool_]
    velocity_limited: NDArray[np.bool_]
    at_joint_limit: NDArray[np.bool_]
    off_plane_mm: NDArray[np.float64]
    grasped: str | None
    grasp_failed: bool
    released: str | None

    @property
    def error_mm(self) -> NDArray[np.float64]:
        """Distance from planned to achieved point in the world plane, shape (T,)."""
        return np.asarray(np.linalg.norm(self.achieved_mm - self.planned_mm, axis=1))

    @property
    def final_error_mm(self) -> tuple[float, float]:
        """Achieved minus planned end point (dx, dy) mm: the placement's offset caused by the arm."""
        dx, dy = self.achieved_mm[-1] - self.planned_mm[-1]
        return float(dx), float(dy)

    def limit_hits(self) -> dict[str, int]:
        """Steps with an unreached IK target, a velocity-limited joint, a joint at its range end."""
        return {
            "unreached": int(np.sum(~self.reached)),
            "velocity_limited": int(np.sum(self.velocity_limited)),
            "at_joint_limit": int(np.sum(self.at_joint_limit)),
        }

    def summary(self) -> dict[str, object]:
        """A JSON-ready digest: side, steps, errors (mm), limit hits, grasp and release."""
        run = np.array([p == "run" for p in self.phase])
        error = self.error_mm
        return {
            "side": self.side,
            "steps": len(self.times_s),
            "max_run_error_mm": float(error[run].max()) if run.any() else 0.0,
            "mean_run_error_mm": float(error[run].mean()) if run.any() else 0.0,
            "final_error_mm": list(self.final_error_mm),
            "limit_hits": self.limit_hits(),
            "grasped": self.grasped,
            "grasp_failed": self.grasp_failed,
            "released": self.released,
        }


@dataclass
class _Record:
    times: list[float] = field(default_factory=list)
    phase: list[str] = field(default_factory=list)
    planned: list[NDArray[np.float64]] = field(default_factory=list)
    achieved: list[NDArray[np.float64]] = field(default_factory=list)
    joints: list[NDArray[np.float64]] = field(default_factory=list)
    reached: list[bool] = field(default_factory=list)
    velocity: list[bool] = field(default_factory=list)
    at_limit: list[bool] = field(default_factory=list)
    off_plane: list[float] = field(default_factory=list)


class NaoRobot:
    """The NAO's two arms before the block world's table.

    ``placement``: where the table's plane lies (default :data:`DEFAULT_PLACEMENT`);
    ``rest_mm``: each arm's rest point in world coordinates relative to the midline (its hand is
    put there when first added to a world); ``ik_options``: keyword arguments of :class:`IKSolver`
    (``random_state`` seeds its restarts). :attr:`joints` holds each arm's current angles (rad).
    """

    def __init__(
        self,
        placement: TablePlacement = DEFAULT_PLACEMENT,
        *,
        rest_mm: dict[str, tuple[float, float]] | None = None,
        **ik_options: Any,
    ) -> None:
        self.placement = placement
        self.arms: dict[ArmSide, NaoArm] = {"left": NaoArm("left"), "right": NaoArm("right")}
        self.solvers = {side: IKSolver(arm, **ik_options) for side, arm in self.arms.items()}
        rest = rest_mm or {"left": (-120.0, 160.0), "right": (120.0, 160.0)}
        self.rest_mm = {side: (placement.midline_x_mm + x, y) for side, (x, y) in rest.items()}
        """Each arm's rest point in the world plane, mm."""
        self.joints: dict[ArmSide, NDArray[np.float64]] = {}
        for side in self.arms:
            x, y = rest[side]
            target = placement.to_torso([placement.midline_x_mm + x, y])
            self.joints[side] = self.solvers[side].solve(target).q

    @staticmethod
    def hand_name(side: ArmSide) -> str:
        return f"robot_{side}"

    def hand_world_mm(self, side: ArmSide) -> NDArray[np.float64]:
        """Where the ``side`` arm's hand is in the world plane now (mm, shape (2,))."""
        return self.placement.to_world(self.arms[side].forward(self.joints[side]))

    def attach(self, world: _WorldLike, side: ArmSide) -> Any:
        """The world's hand for the ``side`` arm, added at the arm's hand point on first use."""
        name = self.hand_name(side)
        if name not in world.hands:
            x, y = self.hand_world_mm(side)
            world.add_hand(name, float(x), float(y), kind="robot")
        return world.hands[name]

    def follower(
        self,
        world: _WorldLike,
        trajectory: ArrayLike | Any,
        *,
        times_s: ArrayLike | None = None,
        side: ArmSide | None = None,
        grasp: str | None = None,
        release: bool = False,
        arrive_mm: float = 1.0,
        max_wait_s: float = 1.0,
        turn_rad: float | ArrayLike = 0.0,
        settle_s: float = 0.0,
    ) -> TrajectoryFollower:
        """A world controller that executes ``trajectory`` (shape (T, 2) mm, or an object with
        ``positions_mm`` and ``times_s``); ``times_s`` defaults to one sample per world step.

        ``side`` defaults to the arm on the side of the trajectory's start. ``grasp`` names a block to
        grip once the hand is at the start; ``release`` lets go at the end. ``turn_rad``: the wrist
        turns the hand (and a block it holds) counter-clockwise in the world plane: a number, the
        whole turn, done evenly with the plan's clock; or shape (T,), the turn done at each sample of
        the trajectory. At most the wrist's yaw range either way. ``settle_s``: with ``release``, the
        hand holds the last point this long once there before it lets go (a block set down fast
        bounces in the grip; let go mid-bounce, it lands off-centre).
        """
        missing = [name for name in _WORLD_API if not hasattr(world, name)]
        if missing:
            api = ", ".join(missing)
            raise ExecutionError(f"{type(world).__name__} lacks the block world's {api}: not a BlockWorld?")
        planned, times = _plan(trajectory, times_s, world.dt_s)
        chosen: ArmSide = side or self.placement.side_for(float(planned[0, 0]))
        if chosen not in self.arms:
            raise ExecutionError(f"arm side must be 'left' or 'right', not {chosen!r}")
        if not (arrive_mm > 0 and max_wait_s >= 0 and 0 <= settle_s <= max_wait_s):
            raise ExecutionError(f"arrive_mm ({arrive_mm}) must be > 0, max_wait_s ({max_wait_s}) >= 0 and "
                                 f"settle_s ({settle_s}) between 0 and max_wait_s")
        turns = _turn_profile(turn_rad, len(planned))
        wrist = self.arms[chosen]
        reach = float(wrist.upper[-1] - wrist.lower[-1])  # the WristYaw joint's whole range
        if not np.all(np.isfinite(turns)) or float(np.max(np.abs(turns))) > reach:
            raise ExecutionError(f"a wrist turn of {float(np.max(np.abs(turns))):.3f} rad is beyond the {chosen} "
                                 f"WristYaw's range ({reach:.3f} rad)")
        return TrajectoryFollower(self, chosen, planned, times, grasp, release, arrive_mm, max_wait_s, turns,
                                  settle_s=settle_s if release else 0.0)

    def execute(self, world: _WorldLike, trajectory: ArrayLike | Any, **options: Any) -> Execution:
        """Run :meth:`follower` as a controller of ``world``, stepping the world until it is done.

        Other controllers of the world (a human's hand, say) keep running meanwhile.
        """
        follower = self.follower(world, trajectory, **options)
        world.controllers.append(follower)
        limit = follower.max_steps(world.dt_s)
        for _ in range(limit):
            if follower.done:
                break
            world.step()
        if not follower.done:
            raise ExecutionError(f"execution did not finish within {limit} world steps")
        return follower.result()


def _turn_profile(turn_rad: float | ArrayLike, samples: int) -> NDArray[np.float64]:
    """The wrist turn done at each of ``samples`` plan samples (rad), from a whole turn or a profile."""
    turns = np.asarray(turn_rad, dtype=float)
    if turns.ndim == 0:
        return np.linspace(0.0, float(turns), samples) if samples > 1 else np.full(1, float(turns))
    if turns.shape != (samples,):
        raise ExecutionError(f"a wrist turn profile must have one value per plan sample ({samples}), "
                             f"got shape {turns.shape}")
    return turns


class TrajectoryFollower:
    """A per-step world controller (``world.controllers``) that drives one arm along a plan.

    Made by :meth:`NaoRobot.follower`; call :meth:`result` once :attr:`done`.
    """

    def __init__(
        self,
        robot: NaoRobot,
        side: ArmSide,
        planned_mm: NDArray[np.float64],
        times_s: NDArray[np.float64],
        grasp: str | None,
        release: bool,
        arrive_mm: float,
        max_wait_s: float,
        turns_rad: NDArray[np.float64] | None = None,
        *,
        settle_s: float = 0.0,
    ) -> None:
        self.robot = robot
        self.settle_s = float(settle_s)
        self._arrived_s: float | None = None
        self.turns_rad = turns_rad if turns_rad is not None else np.zeros(len(planned_mm))
        self._turns = bool(np.any(self.turns_rad))  # looked at once, not at every world step
        self._start_angle: float | None = None
        self.side = side
        self.planned_mm = planned_mm
        self.times_s = times_s
        self.grasp = grasp
        self.release = release
        self.arrive_mm = arrive_mm
        self.max_wait_s = max_wait_s
        self.done = False
        self._phase = 0
        self._phase_start_s: float | None = None
        self._record = _Record()
        self._grasped: str | None = None
        self._grasp_failed = False
        self._released: str | None = None
        self._still = False
        self._unreached = 0

    def max_steps(self, dt_s: float) -> int:
        """An upper bound of the world steps the execution takes (both waits at their longest)."""
        return int(math.ceil((self.times_s[-1] + 2 * self.max_wait_s) / dt_s)) + 4

    def __call__(self, world: _WorldLike) -> bool:
        """Set the arm's hand target for this world step; False (remove me) when finished."""
        hand = self.robot.attach(world, self.side)
        if self._phase_start_s is None:
            self._phase_start_s = world.time_s
        if self._phase == 1 and world.time_s + world.dt_s - self._phase_start_s > self.times_s[-1] + 1e-9:
            self._phase, self._phase_start_s = 2, world.time_s  # the plan's clock has run out
        if self._phase != 1 and self._waited_enough(world):
            self._advance(world, hand)
        if self.done:
            return False
        target = self._target(world.time_s, world.dt_s)
        self._drive(world, hand, target)
        return True

    def _waited_enough(self, world: _WorldLike) -> bool:
        assert self._phase_start_s is not None
        here = self.robot.hand_world_mm(self.side)
        goal = self.planned_mm[0 if self._phase == 0 else -1]
        arrived = float(np.linalg.norm(here - goal)) <= self.arrive_mm or self._still
        timed_out = world.time_s - self._phase_start_s >= self.max_wait_s - 1e-9
        if self._phase == 2 and self.settle_s > 0 and arrived and not timed_out:
            if self._arrived_s is None:
                self._arrived_s = world.time_s
            return world.time_s - self._arrived_s >= self.settle_s - 1e-9
        return arrived or timed_out

    def _advance(self, world: _WorldLike, hand: Any) -> None:
        """Leave the lead-in (grasp, start the clock) or the arrival (release, finish)."""
        if self._phase == 0:
            if self.grasp is not None:
                ok = world.grasp(self.grasp, hand)
                self._grasped = self.grasp if ok else None
                self._grasp_failed = not ok
            self._phase, self._phase_start_s, self._still = 1, world.time_s, False
            return
        if self.release:
            self._released = world.release(hand)
        self.done = True

    def _target(self, now_s: float, dt_s: float) -> NDArray[np.float64]:
        """The planned point for the end of the step that starts at ``now_s``."""
        assert self._phase_start_s is not None
        if self._phase == 0:
            return self.planned_mm[0]
        if self._phase == 2:
            return self.planned_mm[-1]
        elapsed = now_s + dt_s - self._phase_start_s
        x = np.interp(elapsed, self.times_s, self.planned_mm[:, 0])
        y = np.interp(elapsed, self.times_s, self.planned_mm[:, 1])
        return np.array([x, y])

    def _drive(self, world: _WorldLike, hand: Any, target_mm: NDArray[np.float64]) -> None:
        """IK to the target, clamp to velocity limits, FK, and move the world's hand there."""
        robot, side = self.robot, self.side
        arm, solver = robot.arms[side], robot.solvers[side]
        q_now = robot.joints[side]
        # out of reach for a while: track the closest point from the warm start, with a full search now and then
        restarts = 0 if self._unreached % _RESEARCH_EVERY else None
        solution = solver.solve(robot.placement.to_torso(target_mm), seed=q_now, restarts=restarts)
        self._unreached = 0 if solution.reached else self._unreached + 1
        q_next, clamped = arm.limit_step(q_now, solution.q, world.dt_s)
        self._still = bool(np.max(np.abs(q_next - q_now)) < _STILL_RAD) and self._phase != 1
        robot.joints[side] = q_next
        hand_torso = arm.forward(q_next)
        achieved = robot.placement.to_world(hand_torso)
        hand.move_to(float(achieved[0]), float(achieved[1]), self._wrist_angle(world, hand))
        record = self._record
        record.times.append(world.time_s + world.dt_s)
        record.phase.append(_PHASES[self._phase])
        record.planned.append(np.asarray(target_mm, dtype=float))
        record.achieved.append(achieved)
        record.joints.append(q_next)
        record.reached.append(solution.reached)
        record.velocity.append(bool(clamped.any()))
        record.at_limit.append(bool(np.any((q_next <= arm.lower + 1e-6) | (q_next >= arm.upper - 1e-6))))
        record.off_plane.append(float(robot.placement.off_plane_mm(hand_torso)))

    def _wrist_angle(self, world: _WorldLike, hand: Any) -> float | None:
        """The hand's angle for this step: turned by ``turn_rad`` in proportion to the plan's clock."""
        if not self._turns:
            return None
        if self._start_angle is None:
            self._start_angle = float(hand.angle_rad)
        if self._phase == 0:
            return self._start_angle
        if self._phase == 2:
            return self._start_angle + float(self.turns_rad[-1])
        assert self._phase_start_s is not None
        elapsed = world.time_s + world.dt_s - self._phase_start_s
        return self._start_angle + float(np.interp(elapsed, self.times_s, self.turns_rad))

    def result(self) -> Execution:
        """The record of this execution (available once :attr:`done`)."""
        if not self.done:
            raise ExecutionError("the execution has not finished: step the world until follower.done")
        r = self._record
        if not r.times:
            raise ExecutionError("the execution finished without a single step")
        return Execution(
            side=self.side,
            times_s=np.array(r.times),
            phase=tuple(r.phase),
            planned_mm=np.array(r.planned),
            achieved_mm=np.array(r.achieved),
            joints=np.array(r.joints),
            reached=np.array(r.reached, dtype=bool),
            velocity_limited=np.array(r.velocity, dtype=bool),
            at_joint_limit=np.array(r.at_limit, dtype=bool),
            off_plane_mm=np.array(r.off_plane),
            grasped=self._grasped,
            grasp_failed=self._grasp_failed,
            released=self._released,
        )


def _plan(
    trajectory: ArrayLike | Any, times_s: ArrayLike | None, dt_s: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The planned points (T, 2) mm and their times (T,) s, checked."""
    if hasattr(trajectory, "positions_mm"):
        points = np.asarray(trajectory.positions_mm, dtype=float)
        if times_s is None and hasattr(trajectory, "times_s"):
            times_s = trajectory.times_s
    else:
        points = np.asarray(trajectory, dtype=float)
    if points.ndim != 2 or points.shape[1] != 2 or len(points) < 1:
        raise ExecutionError(f"a hand trajectory must have shape (T, 2) mm with T >= 1, got {points.shape}")
    if not np.all(np.isfinite(points)):
        raise ExecutionError("the hand trajectory holds a non-finite point")
    times = np.arange(len(points)) * dt_s if times_s is None else np.asarray(times_s, dtype=float)
    if times.shape != (len(points),) or np.any(np.diff(times) <= 0) or not np.all(np.isfinite(times)):
        raise ExecutionError(f"times_s must be {len(points)} increasing finite times (s), got shape {times.shape}")
    return points, times - times[0]
