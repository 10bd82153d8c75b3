"""A NAO arm in the MuJoCo scene, driven through the package's IK within its joint and speed limits.

:class:`ArmDrive` aims the arm's fingertip point (the URDF's ``{l,r}_gripper``) at a point of the
table's plane: the point in the NAO's torso frame (:meth:`.scene.NaoStance.torso_point_mm`) goes to
the package's IK (:class:`petri_imitation.robot.ik.IKSolver` on :class:`~petri_imitation.robot.kinematics.NaoArm`,
warm-started from the last solution), and every control step the commanded angles move toward the
solution no faster than the joints' velocity limits (:meth:`NaoArm.limit_step`); MuJoCo's position
servos (``kp`` 400 N m/rad, critically damped) then drive the simulated joints, whose ranges are the
URDF's. The arm's grip body (:mod:`.hand`) is moved to the simulated fingertip point *and takes the
simulated hand's orientation* every step, so a held block goes where the arm really is and turns as
the wrist really turns, lag and all.

While a block is held, :meth:`ArmDrive.aim` also asks for an orientation of the hand (:attr:`ArmDrive.keep`,
a rotation matrix in the world): the one it had when it closed, turned in the camera's plane by the
action's wrist turn. The fingertip point comes first; the hand's orientation is sought in what freedom
is left (a task-priority damped least-squares step on the arm's own kinematics, the MJCF arm built
from the URDF, :meth:`ArmDrive.solve_pose`), within the joint ranges. Five joints cannot hold a point
and a full orientation everywhere: where the arm must reach far, the joint limits leave the hand
turned, and the block with it; that is the tilt of the thesis's section 6.2.2, by the arm's
kinematics and physics, not scripted.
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

#: Task-priority IK: iterations per control step, damping (mm and rad), the orientation's gain.
_POSE_ITERATIONS = 6
_DAMPING = 0.05
_ORIENT_GAIN = 1.0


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
        self.keep: float | None = None  # the hand's in-plane angle to hold (rad), None: position only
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
            q, error, _ = self.solve_pose(x_mm, y_mm, self.keep, self.goal)
        else:
            q, error = self.solve(x_mm, y_mm)
        self.goal = q
        return error

    # ---- the arm's own kinematics (the MJCF arm from the URDF)
    def kinematics(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], float,
                                                          NDArray[np.float64], NDArray[np.float64]]:
        """At joint angles ``q``: the fingertip point (world, mm, (3,)), the hand's in-plane angle (rad,
        :func:`in_plane_rad`), and their Jacobians over the arm's joints (mm/rad (3, 5), rad/rad (5,))."""
        mj, model, plan = self.sim.mj, self.sim.model, self._plan
        plan.qpos[self.qpos_addr] = q
        mj.mj_kinematics(model, plan)
        mj.mj_comPos(model, plan)
        mj.mj_jacSite(model, plan, self._jacp, self._jacr, self.site)
        point = np.array(plan.site_xpos[self.site], dtype=float) * 1000
        rotation = np.array(plan.site_xmat[self.site], dtype=float).reshape(3, 3)
        # a turn about world -Y is counter-clockwise in the camera's plane
        return point, in_plane_rad(rotation), self._jacp[:, self.dofs] * 1000, -self._jacr[1, self.dofs]

    def hand_rotation(self) -> NDArray[np.float64]:
        """The simulated hand's orientation in the world, shape (3, 3)."""
        return np.array(self.sim.data.site_xmat[self.site], dtype=float).reshape(3, 3)

    def hand_angle(self) -> float:
        """The simulated hand's angle in the camera's plane, rad (:func:`in_plane_rad`)."""
        return in_plane_rad(self.hand_rotation())

    def solve_pose(self, x_mm: float, y_mm: float, angle_rad: float, seed: NDArray[np.float64],
                   iterations: int = _POSE_ITERATIONS) -> tuple[NDArray[np.float64], float, float]:
        """Joint angles (5,) from ``seed`` that put the fingertips at (x, y) of the plane and turn the hand to
        ``angle_rad`` in the camera's plane as near as the remaining freedom and the joint ranges allow;
        (q, position error mm, angle error rad). Task priority: the point's step first, the angle's in the
        point's null space; each iteration's step is at most 0.08 rad a joint."""
        target = np.array([x_mm, 0.0, y_mm])
        q = np.clip(np.asarray(seed, dtype=float), self.lower, self.upper)
        eye = np.eye(len(q))
        for _ in range(iterations):
            point, angle, jp, ja = self.kinematics(q)
            e_p, e_a = target - point, _wrap(angle_rad - angle)
            push = jp.T @ e_p + ja * e_a
            free = ~(((q <= self.lower + 1e-6) & (push < 0)) | ((q >= self.upper - 1e-6) & (push > 0)))
            jp, ja = jp * free, ja * free
            jp_pinv = jp.T @ np.linalg.inv(jp @ jp.T + (_DAMPING * 10) ** 2 * np.eye(3))
            dq1 = jp_pinv @ e_p
            jan = ja @ (eye - jp_pinv @ jp)
            dq2 = jan * (_ORIENT_GAIN * e_a - float(ja @ dq1)) / (float(jan @ jan) + _DAMPING ** 2)
            dq = dq1 + dq2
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
