"""A NAO arm in the MuJoCo scene, driven through the package's IK within its joint and speed limits.

:class:`ArmDrive` aims the arm's fingertip point (the URDF's ``{l,r}_gripper``) at a point of the
table's plane: the point in the NAO's torso frame (:meth:`.scene.NaoStance.torso_point_mm`) goes to
the package's IK (:class:`petri_imitation.robot.ik.IKSolver` on :class:`~petri_imitation.robot.kinematics.NaoArm`,
warm-started from the last solution), and every control step the commanded angles move toward the
solution no faster than the joints' velocity limits (:meth:`NaoArm.limit_step`); MuJoCo's position
servos (``kp`` 400 N m/rad, critically damped) then drive the simulated joints, whose ranges are the
URDF's. The arm's grip body (:mod:`.hand`) is moved to the simulated fingertip point every step and
turned by the simulated hand's turn in the camera's plane since it closed (:meth:`ArmDrive.hand_turn`,
from the wrist's real orientation at the simulated joint angles), so a held block goes where the arm really is and turns
as the wrist really turns, lag and all. Only the in-plane part of the hand's orientation is passed to
the block (its turns towards the camera and about the vertical are not): the one simplification of
the wrist, documented in ``docs/world3d.md``.

While a block is held, :meth:`ArmDrive.aim` also asks for a hand turn (:attr:`ArmDrive.keep`, rad): none
(the orientation the hand had when it closed), or the action's wrist turn. The fingertip point comes first;
the angle is sought in the freedom the five joints have left (a task-priority damped least-squares
step on the arm's own kinematics, the MJCF arm built from the URDF: :meth:`ArmDrive.solve_pose`),
within the joint ranges. Near where it closed, the hand keeps its angle (within 0.1 degrees on the
3-block task's short carries); where the arm passes high and far from the shoulder (the NAO's left hand
taking green from x = 165 mm to the centre, 80-115 mm along and 105-130 mm up) the joint ranges leave no
pose with that angle and green swings to about 35 degrees, and back to level before the centre.

With a rigid grip (:attr:`ArmDrive.hold_yaw`, the world's ``grip="full"``) the held wrist also keeps the
block square: its turn about the vertical (:meth:`ArmDrive.yaw_terms`) and its tip towards the camera
(:meth:`ArmDrive.roll_terms`). Red and blue rest within about 2 degrees of square, but at the centre
the joint ranges leave green's carry no pose with the hand level and square, so green is set down turned
about the vertical: the thesis's wrist limit (section 6.2.2), by kinematics (``docs/world3d.md``). A carry
that turns a block about the vertical on purpose (:attr:`ArmDrive.keep_yaw`, :attr:`ArmDrive.squaring`)
closes the hand in a posture that leaves the wrist room to turn (:meth:`ArmDrive.squaring_grasp`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ...robot.ik import IKSolver
from ...robot.kinematics import ArmSide, NaoArm

if TYPE_CHECKING:
    from .physics import MujocoSim

__all__ = ["ArmDrive", "in_plane_rad"]

#: The held-pose IK: iterations per control step, damping (mm), the hand angle's weight (mm a radian).
_POSE_ITERATIONS = 6
_POINT_DAMPING_MM = 0.5
_ANGLE_WEIGHT_MM = 10.0
#: While a block is turned about the vertical (a squaring carry), the weight (mm a radian) of its tips (in the
#: camera's plane and towards it): a block let go a little tipped lands flat on a flat support, one let go turned
#: stays turned.
_TIP_WEIGHT_MM = 3.0
#: In a squaring carry, the weight (mm a radian) of the turn about the vertical.
_SQUARING_WEIGHT_MM = 40.0
#: How far a block may be let go tipped (rad, in the camera's plane and towards it together) before it counts against
#: a posture (:meth:`ArmDrive.squaring_grasp`): a block landing tipped twists as it lands.
_TIP_FREE_RAD = float(np.radians(5.0))
#: A held pose's solution is used only when it reaches the point this well (mm) and moves no joint further
#: than this from the last goal (rad); else the point alone is solved for (the hand's angle goes where it may).
_POSE_TOLERANCE_MM = 1.0
_POSE_MAX_JUMP_RAD = 0.25
#: The largest joint step of one IK iteration, rad.
_MAX_STEP_RAD = 0.08


def in_plane_rad(rotation: NDArray[np.float64]) -> float:
    """The angle of ``rotation`` (3, 3) in the camera's plane, rad, counter-clockwise as the camera sees it:
    the turn of the rotated x axis (along the row) towards up."""
    return float(np.arctan2(rotation[2, 0], rotation[0, 0]))


def _wrap(angle_rad: float) -> float:
    return float((angle_rad + np.pi) % (2 * np.pi) - np.pi)


class ArmDrive:
    """One NAO arm (``side``: the NAO's own left or right) of ``sim`` (see the module docstring)."""

    def __init__(self, sim: MujocoSim, side: ArmSide, *, random_state: int = 0) -> None:
        self.sim, self.side = sim, side
        self.arm = NaoArm(side)
        self.solver = IKSolver(self.arm, random_state=random_state)
        mj, model = sim.mj, sim.model
        names = list(self.arm.joint_names)  # the URDF's names (LShoulderPitch, ...)
        self.qpos_addr = np.array([model.jnt_qposadr[mj.mj_name2id(model, mj.mjtObj.mjOBJ_JOINT, n)] for n in names])
        self.actuators = np.array([mj.mj_name2id(model, mj.mjtObj.mjOBJ_ACTUATOR, n) for n in names])
        self.site = int(mj.mj_name2id(model, mj.mjtObj.mjOBJ_SITE, f"gripper_{side}"))
        self.goal = self.arm.middle.copy()
        self.command = self.goal.copy()
        self.limit_hits = 0
        self.dofs = np.array([model.jnt_dofadr[mj.mj_name2id(model, mj.mjtObj.mjOBJ_JOINT, n)] for n in names])
        self.lower, self.upper = self.arm.lower, self.arm.upper
        self.keep: float | None = None  # the held block's turn to hold (rad, from :attr:`grasped`), None: point only
        self.grasped: NDArray[np.float64] | None = None  # the hand's rotation (3, 3) when it closed, None: open
        self.hold_yaw = False  # while :attr:`keep` is set, also keep the hand's turn about the vertical (a rigid grip)
        self.keep_yaw = 0.0  # that turn since the hand closed (rad, :meth:`yaw_terms`): 0 keeps it, else turns it
        self.squaring = False  # a carry that turns its block about the vertical: the turn weighs more
        self.turning = False  # while it turns: the block's tips weigh less (_TIP_WEIGHT_MM)
        self._plan = mj.MjData(model)  # the arm's own kinematics, for planning (no physics is stepped in it)
        self._jacp, self._jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))

    def torso_point(self, x_mm: float, y_mm: float) -> NDArray[np.float64]:
        return self.sim.stance.torso_point_mm(x_mm, y_mm)

    def solve(self, x_mm: float, y_mm: float, *, restarts: int | None = 0) -> tuple[NDArray[np.float64], float]:
        """Joint angles for the fingertip at (x, y) of the plane, warm-started from the goal, and the IK's error (mm).
        With ``restarts=0`` only the warm start is tried; when it misses, a full round of restarts follows."""
        target = self.torso_point(x_mm, y_mm)
        result = self.solver.solve(target, self.goal, restarts=restarts)
        if result.error_mm > self.solver.tolerance_mm * 4 and restarts == 0:
            result = self.solver.solve(target, self.goal)
        return np.asarray(result.q, dtype=float), float(result.error_mm)

    def reach_error_mm(self, x_mm: float, y_mm: float) -> float:
        """How close the IK gets the fingertip to (x, y) at best, mm (0 when reachable)."""
        return float(self.solver.solve(self.torso_point(x_mm, y_mm), self.goal).error_mm)

    def aim(self, x_mm: float, y_mm: float) -> float:
        """Make (x, y) the arm's goal (and, while :attr:`keep` is set, that hand orientation as near as the
        joints allow); the IK's position error there, mm."""
        if self.keep is not None:
            q, error, _ = self.solve_pose(x_mm, y_mm, self.keep, self.goal,
                                          yaw_rad=self.keep_yaw if self.hold_yaw else None,
                                          tip_weight_mm=_TIP_WEIGHT_MM if self.turning else
                                          _SQUARING_WEIGHT_MM if self.squaring else _ANGLE_WEIGHT_MM,
                                          yaw_weight_mm=_SQUARING_WEIGHT_MM if self.squaring else _ANGLE_WEIGHT_MM)
            if error > _POSE_TOLERANCE_MM or float(np.abs(q - self.goal).max()) > _POSE_MAX_JUMP_RAD:
                q, error = self.solve(x_mm, y_mm)
        else:
            q, error = self.solve(x_mm, y_mm)
        self.goal = q
        return error

    # ---- the arm's own kinematics (the MJCF arm from the URDF)
    def kinematics(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], float,
                                                          NDArray[np.float64], NDArray[np.float64]]:
        """At joint angles ``q``: the fingertip point (world, mm, (3,)), the hand's turn since it closed in the
        camera's plane (rad, :meth:`turn_of`), and their Jacobians over the arm's joints (mm/rad (3, 5),
        rad/rad (5,))."""
        mj, model, plan = self.sim.mj, self.sim.model, self._plan
        plan.qpos[self.qpos_addr] = q
        mj.mj_kinematics(model, plan)
        mj.mj_comPos(model, plan)
        mj.mj_jacSite(model, plan, self._jacp, self._jacr, self.site)
        point = np.array(plan.site_xpos[self.site], dtype=float) * 1000
        rotation = np.array(plan.site_xmat[self.site], dtype=float).reshape(3, 3)
        turn = self._turn(rotation)
        # d(turn)/dt from the hand's angular velocity w (world): dM/dt = [w]x M for M = R R0^T, and the turn is
        # atan2(M[2,0], M[0,0]) (where the block's x axis, along the row when taken, now points)
        m = rotation @ self.grasped.T if self.grasped is not None else rotation
        a, b = m[2, 0], m[0, 0]
        jr = self._jacr[:, self.dofs]
        da = jr[0] * m[1, 0] - jr[1] * m[0, 0]
        db = jr[1] * m[2, 0] - jr[2] * m[1, 0]
        ja = (b * da - a * db) / max(a * a + b * b, 1e-9)
        return point, turn, self._jacp[:, self.dofs] * 1000, ja

    def pose_rotation(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """The hand's orientation (3, 3, world) at joint angles ``q``, by the arm's own kinematics."""
        self.kinematics(q)
        return np.array(self._plan.site_xmat[self.site], dtype=float).reshape(3, 3)

    def _turn(self, rotation: NDArray[np.float64]) -> float:
        return in_plane_rad(rotation @ self.grasped.T) if self.grasped is not None else in_plane_rad(rotation)

    def hand_rotation(self) -> NDArray[np.float64]:
        """The simulated hand's orientation in the world, shape (3, 3)."""
        return np.array(self.sim.data.site_xmat[self.site], dtype=float).reshape(3, 3)

    def hand_motion(self) -> NDArray[np.float64]:
        """The simulated hand's whole rotation since it closed, (3, 3) in the world (the identity while open): what a
        block held rigidly in the fingers has turned by, about every axis."""
        if self.grasped is None:
            return np.eye(3)
        return np.asarray(self.hand_rotation() @ self.grasped.T, dtype=float)

    def hand_turn(self) -> float:
        """How far the simulated hand has turned in the camera's plane since it closed, rad (0 while open):
        the in-plane angle of its rotation since then, where a block taken upright now points."""
        return self._turn(self.hand_rotation()) if self.grasped is not None else 0.0

    def yaw_terms(self) -> tuple[float, NDArray[np.float64]]:
        """After :meth:`kinematics`: the hand's turn about the vertical since it closed (rad, the turn of a block
        taken along the row towards the back) and its Jacobian over the arm's joints (rad/rad, (5,))."""
        rotation = np.array(self._plan.site_xmat[self.site], dtype=float).reshape(3, 3)
        m = rotation @ self.grasped.T if self.grasped is not None else rotation
        mx, my, mz = m[0, 0], m[1, 0], m[2, 0]
        jr = self._jacr[:, self.dofs]
        dmx, dmy = jr[1] * mz - jr[2] * my, jr[2] * mx - jr[0] * mz  # d(M e_x) = w x (M e_x)
        return float(np.arctan2(my, mx)), (mx * dmy - my * dmx) / max(mx * mx + my * my, 1e-9)

    def roll_terms(self) -> tuple[float, NDArray[np.float64]]:
        """After :meth:`kinematics`: how far the hand has tipped a block taken upright towards or away from the
        camera since it closed (rad: its up axis leaning away from the camera) and its Jacobian over the joints."""
        rotation = np.array(self._plan.site_xmat[self.site], dtype=float).reshape(3, 3)
        m = rotation @ self.grasped.T if self.grasped is not None else rotation
        uy, uz = m[1, 2], m[2, 2]
        jr = self._jacr[:, self.dofs]
        ux = m[0, 2]
        duy, duz = jr[2] * ux - jr[0] * uz, jr[0] * uy - jr[1] * ux  # d(M e_z) = w x (M e_z)
        return float(np.arctan2(uy, uz)), (uz * duy - uy * duz) / max(uy * uy + uz * uz, 1e-9)

    def squaring_grasp(self, path: NDArray[np.float64], yaw_rad: NDArray[np.float64],
                       candidates: int = 12) -> tuple[float, NDArray[np.float64] | None]:
        """A posture to close the hand in at the start of ``path`` ((T, 2) mm) from which the arm, following the path
        with the held wrist, best turns the block by ``yaw_rad`` ((T,) rad, the turn asked at each point) about the
        vertical, keeping it level and upright; and how far it would miss at the end (rad: the turn's miss, plus any
        tip beyond 5 degrees; inf with no posture). The arm's five joints reach a point in many postures, and a
        wrist closed near one end of its range cannot turn on that way (a person turns their hand the other way
        first). Postures are sought from the current goal and ``candidates`` seeded starts (the package's IK on the
        point), and each is followed along every fourth path point by the arm's own kinematics (nothing is moved)."""
        target = self.torso_point(float(path[0, 0]), float(path[0, 1]))
        rng = np.random.default_rng(0)
        seeds = [self.goal] + [self.lower + rng.random(len(self.lower)) * (self.upper - self.lower)
                               for _ in range(candidates)]
        best: tuple[float, NDArray[np.float64] | None] = (float("inf"), None)
        grasped, points = self.grasped, list(range(0, len(path), 4)) + [len(path) - 1]
        try:
            for seed in seeds:
                result = self.solver.solve(target, seed, restarts=0)
                if result.error_mm > _POSE_TOLERANCE_MM:
                    continue
                q_grasp = np.asarray(result.q, dtype=float)
                self.grasped = self.pose_rotation(q_grasp)
                q = q_grasp
                for k in points:
                    turning = yaw_rad[k] != yaw_rad[-1]
                    q = self.solve_pose(float(path[k, 0]), float(path[k, 1]), 0.0, q, yaw_rad=float(yaw_rad[k]),
                                        tip_weight_mm=_TIP_WEIGHT_MM if turning else _SQUARING_WEIGHT_MM,
                                        yaw_weight_mm=_SQUARING_WEIGHT_MM)[0]
                q, _, angle_error = self.solve_pose(float(path[-1, 0]), float(path[-1, 1]), 0.0, q, iterations=60,
                                                    yaw_rad=float(yaw_rad[-1]), tip_weight_mm=_SQUARING_WEIGHT_MM,
                                                    yaw_weight_mm=_SQUARING_WEIGHT_MM)
                self.kinematics(q)
                tips = float(np.hypot(angle_error, self.roll_terms()[0]))
                miss = abs(_wrap(float(yaw_rad[-1]) - self.yaw_terms()[0])) + max(0.0, tips - _TIP_FREE_RAD)
                if miss < best[0]:
                    best = (miss, q_grasp)
        finally:
            self.grasped = grasped
        return best

    def solve_pose(self, x_mm: float, y_mm: float, angle_rad: float, seed: NDArray[np.float64],
                   iterations: int = _POSE_ITERATIONS, *, yaw_rad: float | None = None,
                   tip_weight_mm: float = _ANGLE_WEIGHT_MM,
                   yaw_weight_mm: float = _ANGLE_WEIGHT_MM) -> tuple[NDArray[np.float64], float, float]:
        """Joint angles (5,) from ``seed`` that put the fingertips at (x, y) of the plane and turn the hand to
        ``angle_rad`` in the camera's plane (and, with ``yaw_rad``, to that turn about the vertical,
        :meth:`yaw_terms`, the block kept from tipping towards the camera, :meth:`roll_terms`) as near as the joint
        ranges allow; (q, position error mm, in-plane angle error rad).
        Damped least squares on the point and the angles together (each angle weighted ``_ANGLE_WEIGHT_MM`` mm a
        radian, so that where all cannot be had the point wins), then two steps on the point alone; each
        iteration moves a joint at most 0.08 rad."""
        target = np.array([x_mm, 0.0, y_mm])
        q = np.clip(np.asarray(seed, dtype=float), self.lower, self.upper)
        for k in range(iterations + 2):
            point, angle, jp, ja = self.kinematics(q)
            e_p, e_a = target - point, _wrap(angle_rad - angle)
            if k < iterations:
                tip = _ANGLE_WEIGHT_MM if yaw_rad is None else tip_weight_mm
                jac, err = np.vstack([jp, tip * ja]), np.append(e_p, tip * e_a)
                if yaw_rad is not None:  # the turn about the vertical, the block kept upright (no tip to the camera)
                    (yaw, jy), (roll, jroll) = self.yaw_terms(), self.roll_terms()
                    jac = np.vstack([jac, yaw_weight_mm * jy, _TIP_WEIGHT_MM * jroll])
                    err = np.append(err, [yaw_weight_mm * _wrap(yaw_rad - yaw), -_TIP_WEIGHT_MM * roll])
            else:
                jac, err = jp, e_p
            push = jac.T @ err
            free = ~(((q <= self.lower + 1e-6) & (push < 0)) | ((q >= self.upper - 1e-6) & (push > 0)))
            jac = jac * free
            dq = jac.T @ np.linalg.solve(jac @ jac.T + _POINT_DAMPING_MM ** 2 * np.eye(len(err)), err)
            dq *= min(1.0, _MAX_STEP_RAD / max(float(np.abs(dq).max()), 1e-12))
            q = np.clip(q + dq, self.lower, self.upper)
        point, angle, _, _ = self.kinematics(q)
        return q, float(np.linalg.norm(target - point)), _wrap(angle_rad - angle)

    def hold(self, q: NDArray[np.float64]) -> None:
        """Put the arm at angles ``q`` at once (the start of a scene), commanded and simulated."""
        self.goal = self.arm.clip(q)
        self.command = self.goal.copy()
        self.sim.data.qpos[self.qpos_addr] = self.command
        self.sim.data.ctrl[self.actuators] = self.command

    def control(self, dt_s: float) -> None:
        """One control step: command toward the goal within the velocity limits."""
        self.command, hit = self.arm.limit_step(self.command, self.goal, dt_s)
        self.limit_hits += int(hit.any())
        self.sim.data.ctrl[self.actuators] = self.command

    def fingertip_m(self) -> NDArray[np.float64]:
        """The simulated fingertip point in the world, metres, shape (3,)."""
        return np.array(self.sim.data.site_xpos[self.site], dtype=float)

    def fingertip_mm(self) -> NDArray[np.float64]:
        """The simulated fingertip point in the table's plane (x, y), mm, shape (2,)."""
        p = self.fingertip_m()
        return np.array([p[0] * 1000, p[2] * 1000])
