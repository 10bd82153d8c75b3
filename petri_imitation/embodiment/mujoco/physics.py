"""The MuJoCo simulation of the table scene, stepped at a fixed control rate, read in the table's plane (mm).

:class:`MujocoSim` builds the scene (:func:`.scene.build_mjcf`), holds the hands' grips (:mod:`.hand`)
and the NAO's arm drives (:mod:`.arm`), and advances time in control steps of ``control_dt_s``
(1/120 s, the executor's path rate), each ``substeps`` MuJoCo steps. Every control step first calls
the ``controllers`` (a person's script, say; one returning False is removed), then the arms' control,
moves each NAO grip body to its arm's simulated fingertips (turned as its hand has turned since it
closed: with :attr:`MujocoSim.grip` ``"plane"``, the default, only in the camera's plane; with ``"full"``,
about every axis, :meth:`.arm.ArmDrive.hand_motion`), steps the physics, and calls the ``observers`` (a camera
recorder). Blocks are read as the protocols want them: centre (x, y) mm, the tilt in the camera's plane (rad,
counter-clockwise as the camera sees it), and the outline's corners projected onto the plane.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping

import numpy as np
from numpy.typing import NDArray

from ...robot.kinematics import ArmSide
from ...world.errors import WorldError
from ...world.layout import BLOCK_DEPTH_MM, BlockSpec
from ...world.physics import SteppedWorld
from .arm import ArmDrive
from .gl import load_mujoco
from .hand import Grip
from .scene import ARM_SIDES, FLOOR_Z_MM, NaoStance, SceneSpec, build_mjcf

__all__ = ["MujocoSim", "REST_SPEED_MM_S"]

REST_SPEED_MM_S = 2.0
_REST_SPIN_RAD_S = 0.02


class MujocoSim(SteppedWorld):
    """The scene of ``spec`` in MuJoCo (see the module docstring); ``random_state`` seeds the IK restarts.
    :meth:`~petri_imitation.world.physics.SteppedWorld.settle` is the 2D world's."""

    def __init__(self, spec: SceneSpec, *, control_dt_s: float = 1 / 120, random_state: int = 0) -> None:
        self.mj = load_mujoco()
        self.spec = spec
        self.model = self.mj.MjModel.from_xml_string(build_mjcf(spec))
        self.data = self.mj.MjData(self.model)
        self.substeps = max(1, int(round(control_dt_s / self.model.opt.timestep)))
        self.dt_s = self.substeps * float(self.model.opt.timestep)
        self.specs: dict[str, BlockSpec] = dict(spec.blocks)
        self.block_names = tuple(spec.x_mm)
        self.block_body = {b: int(self.mj.mj_name2id(self.model, self.mj.mjtObj.mjOBJ_BODY, b))
                           for b in self.block_names}
        self.block_dof = {b: int(self.model.jnt_dofadr[self.model.body_jntadr[body]])
                          for b, body in self.block_body.items()}
        self.stance: NaoStance = spec.stance
        self.hands: dict[str, Grip] = {"person": Grip(self, "person", "human")}
        self.arms: dict[ArmSide, ArmDrive] = {}
        if spec.urdf is not None:
            for side in ARM_SIDES:
                self.arms[side] = ArmDrive(self, side, random_state=random_state)
                self.hands[f"nao_{side}"] = Grip(self, f"nao_{side}", "robot")
        self.controllers: list[Callable[[MujocoSim], bool]] = []
        self.observers: list[Callable[[MujocoSim], None]] = []
        self.steps = 0
        self.grip: str = "plane"  # what of a NAO hand's rotation its held block follows (see the module docstring)
        self.mj.mj_forward(self.model, self.data)

    # ---- time
    @property
    def time_s(self) -> float:
        return float(self.data.time)

    def step(self, steps: int = 1) -> None:
        """Advance ``steps`` control steps (see the module docstring)."""
        for _ in range(steps):
            self.controllers[:] = [c for c in list(self.controllers) if c(self)]
            for side, drive in self.arms.items():
                drive.control(self.dt_s)
                grip = self.hands[f"nao_{side}"]
                if self.grip == "full":
                    grip.place_m(drive.fingertip_m())
                    grip.orient(drive.hand_motion())
                else:
                    grip.place_m(drive.fingertip_m(), drive.hand_turn())
            self.mj.mj_step(self.model, self.data, nstep=self.substeps)
            self.steps += 1
            for observer in self.observers:
                observer(self)

    def run_hand(self, positions_mm: Iterable[NDArray[np.float64]], hand: str = "person") -> None:
        """Move the person's hand through ``positions_mm`` (x, y), one per control step."""
        grip = self.hands[hand]
        for x, y in positions_mm:
            grip.move_to(float(x), float(y))
            self.step()

    def is_stable(self) -> bool:
        """Every block at rest: speed under 2 mm/s and spin under 0.02 rad/s."""
        for b in self.block_names:
            v = self.data.qvel[self.block_dof[b]: self.block_dof[b] + 6]
            if np.linalg.norm(v[:3]) * 1000 >= REST_SPEED_MM_S or np.linalg.norm(v[3:]) >= _REST_SPIN_RAD_S:
                return False
        return True

    # ---- hands
    def holder(self, block: str) -> Grip | None:
        """The hand holding ``block``, if any."""
        return next((h for h in self.hands.values() if h.held == block), None)

    # ---- blocks, read in the table's plane
    def block(self, name: str) -> BlockSpec:
        try:
            return self.specs[name]
        except KeyError:
            raise WorldError(f"no block {name!r} in the scene; present: {', '.join(self.block_names)}") from None

    def centre_m(self, name: str) -> NDArray[np.float64]:
        """The block's centre in the world, metres, shape (3,)."""
        return np.array(self.data.xpos[self.block_body[name]], dtype=float)

    def rotation(self, name: str) -> NDArray[np.float64]:
        """The block's rotation matrix, shape (3, 3)."""
        return np.array(self.data.xmat[self.block_body[name]], dtype=float).reshape(3, 3)

    def pose_mm(self, name: str) -> tuple[float, float, float]:
        """(x mm, y mm, angle rad): centre in the plane and the tilt the camera sees (counter-clockwise)."""
        c, r = self.centre_m(name), self.rotation(name)
        return float(c[0] * 1000), float(c[2] * 1000), float(math.atan2(r[2, 0], r[0, 0]))

    def corners_mm(self, name: str) -> NDArray[np.float64]:
        """The block's 8 corners projected onto the plane, (x, y) mm, shape (8, 2)."""
        spec = self.block(name)
        half = np.array([spec.width_mm, BLOCK_DEPTH_MM, spec.height_mm]) / 2000
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
        points = self.centre_m(name) + (signs * half) @ self.rotation(name).T
        return np.asarray(points[:, [0, 2]] * 1000, dtype=float)

    def top_mm(self, name: str) -> float:
        return float(self.corners_mm(name)[:, 1].max())

    def fell(self, name: str) -> bool:
        """The block lies on the floor (it fell off the table)."""
        return self.centre_m(name)[2] * 1000 < FLOOR_Z_MM + 60.0

    def set_block(self, name: str, x_mm: float, y_mm: float, angle_rad: float = 0.0) -> None:
        """Put block ``name`` at (x, y), turned by ``angle_rad`` in the plane, at rest (staging a scene)."""
        adr = int(self.model.jnt_qposadr[self.model.body_jntadr[self.block_body[name]]])
        half = -angle_rad / 2  # a turn about -Y is counter-clockwise as the camera sees it
        self.data.qpos[adr: adr + 7] = [x_mm / 1000, 0.0, y_mm / 1000, math.cos(half), 0.0, math.sin(half), 0.0]
        self.data.qvel[self.block_dof[name]: self.block_dof[name] + 6] = 0.0
        self.mj.mj_forward(self.model, self.data)

    def poses(self) -> Mapping[str, tuple[float, float, float]]:
        return {b: self.pose_mm(b) for b in self.block_names}
