"""A NAO arm in the MuJoCo scene, driven through the package's IK within its joint and speed limits.

:class:`ArmDrive` aims the arm's fingertip point (the URDF's ``{l,r}_gripper``) at a point of the
table's plane: the point in the NAO's torso frame (:meth:`.scene.NaoStance.torso_point_mm`) goes to
the package's IK (:class:`petri_imitation.robot.ik.IKSolver` on :class:`~petri_imitation.robot.kinematics.NaoArm`,
warm-started from the last solution), and every control step the commanded angles move toward the
solution no faster than the joints' velocity limits (:meth:`NaoArm.limit_step`); MuJoCo's position
servos (``kp`` 400 N m/rad, critically damped) then drive the simulated joints, whose ranges are the
URDF's. The arm's grip body (:mod:`.hand`) is moved to the simulated fingertip point every step, so a
held block goes where the arm really is, lag and all.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ...robot.ik import IKSolver
from ...robot.kinematics import ArmSide, NaoArm

if TYPE_CHECKING:
    from .physics import MujocoSim

__all__ = ["ArmDrive"]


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
        """Make (x, y) the arm's goal; the IK's error there, mm."""
        q, error = self.solve(x_mm, y_mm)
        self.goal = q
        return error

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
