"""A hand that grips: a weld between the hand's grip body and the block while the hand is closed.

Each hand has a grip body (a MuJoCo mocap body: the person's hand itself, or the point a NAO arm's
simulated fingertips are at, moved there and turned as the simulated hand turns every control step,
:mod:`.arm`); :meth:`Grip.turn_to` turns it in the camera's plane (a wrist), and a held block with it;
:meth:`Grip.orient` turns it about every axis (a NAO hand with ``grip="full"``, :mod:`.physics`).
:meth:`Grip.grasp` closes the hand on a block whose centre lies within ``tolerance_mm`` of the grip point: the weld
``grip_<hand>_<block>`` is switched on with the block's *current* pose relative to the grip body
(no snap), so the block keeps the pose it had when taken. The weld is soft (``solref`` 10 ms,
damping ratio 1): a held block still collides with the table and the other blocks, pushes them,
is pushed back, lags the hand a little, and whatever pose physics gives it when the hand opens is
the pose it is let go in, to slide, tilt or fall. :meth:`Grip.release` switches the weld off.
The empty hand passes through blocks unless :attr:`Grip.solid` (its fingertip sphere collides:
a tap).

This weld is the one simplification of the grasp, documented in ``docs/world3d.md``: the NAO's
fingers are not simulated, so a grip cannot slip.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from .physics import MujocoSim

__all__ = ["Grip"]


def _quat_conj(q: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([q[0], -q[1], -q[2], -q[3]])


def _quat_mul(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


class Grip:
    """One hand's grip in a :class:`~.physics.MujocoSim` (see the module docstring).

    ``name``: the hand (``person``, ``nao_left``, ``nao_right``); ``kind``: ``"human"`` or ``"robot"``;
    ``tolerance_mm``: how far the block's centre may be from the grip point (in the table's plane).
    """

    def __init__(self, sim: MujocoSim, name: str, kind: str, tolerance_mm: float = 8.0) -> None:
        self.sim, self.name, self.kind = sim, name, kind
        self.tolerance_mm = float(tolerance_mm)
        model = sim.model
        body = sim.mj.mj_name2id(model, sim.mj.mjtObj.mjOBJ_BODY, f"grip_{name}")
        self.body_id = int(body)
        self.mocap_id = int(model.body_mocapid[body])
        self.tip_geom = int(sim.mj.mj_name2id(model, sim.mj.mjtObj.mjOBJ_GEOM, f"tip_{name}"))
        self.welds = {b: int(sim.mj.mj_name2id(model, sim.mj.mjtObj.mjOBJ_EQUALITY, f"grip_{name}_{b}"))
                      for b in sim.block_names}
        self.held: str | None = None
        self.solid = False

    # ---- where it is
    @property
    def point_m(self) -> NDArray[np.float64]:
        """The grip point in the world, metres, shape (3,)."""
        return np.array(self.sim.data.mocap_pos[self.mocap_id], dtype=float)

    @property
    def position_mm(self) -> tuple[float, float]:
        """The grip point in the table's plane (x, y), mm."""
        p = self.point_m
        return float(p[0] * 1000), float(p[2] * 1000)

    def place_m(self, point_m: NDArray[np.float64], angle_rad: float | None = None) -> None:
        """Put the grip body at ``point_m`` (metres, shape (3,)), turned to ``angle_rad`` in the camera's plane
        (None: as it is) for the next physics step."""
        self.sim.data.mocap_pos[self.mocap_id] = point_m
        if angle_rad is not None:
            self.turn_to(angle_rad)

    @property
    def angle_rad(self) -> float:
        """The grip body's angle in the camera's plane, rad, counter-clockwise."""
        w, _, y, _ = (float(v) for v in self.sim.data.mocap_quat[self.mocap_id])
        return -2.0 * math.atan2(y, w)

    def turn_to(self, angle_rad: float, vertical_rad: float = 0.0) -> None:
        """Turn the grip body to ``angle_rad`` in the camera's plane (counter-clockwise; the person's wrist), then by
        ``vertical_rad`` about the vertical (positive: its right side away from the camera)."""
        half = -angle_rad / 2  # a turn about -Y is counter-clockwise as the camera sees it
        quat = np.array([np.cos(half), 0.0, np.sin(half), 0.0])
        if vertical_rad:
            quat = _quat_mul(np.array([np.cos(vertical_rad / 2), 0.0, 0.0, np.sin(vertical_rad / 2)]), quat)
        self.sim.data.mocap_quat[self.mocap_id] = quat

    def orient(self, rotation: NDArray[np.float64]) -> None:
        """Turn the grip body to the whole ``rotation`` (3, 3, world) for the next physics step: a held block
        turns with it about every axis (a NAO hand's rotation since it closed, :meth:`.arm.ArmDrive.hand_motion`)."""
        quat = np.empty(4)
        self.sim.mj.mju_mat2Quat(quat, np.asarray(rotation, dtype=float).reshape(9))
        self.sim.data.mocap_quat[self.mocap_id] = quat

    def move_to(self, x_mm: float, y_mm: float, depth_mm: float = 0.0) -> None:
        """Put the grip point at (x, y) in the plane ``depth_mm`` behind the blocks' plane (the person's hand)."""
        self.place_m(np.array([x_mm / 1000, depth_mm / 1000, y_mm / 1000]))

    # ---- solid fingertip
    @property
    def solid(self) -> bool:
        """True when the empty hand's fingertip pushes blocks."""
        return bool(self.sim.model.geom_contype[self.tip_geom])

    @solid.setter
    def solid(self, value: bool) -> None:
        self.sim.model.geom_contype[self.tip_geom] = 1 if value else 0
        self.sim.model.geom_conaffinity[self.tip_geom] = 1 if value else 0

    # ---- grasp and release
    def grasp(self, block: str) -> bool:
        """Close on ``block``: True when its centre is within the tolerance and no hand holds it already."""
        sim = self.sim
        if self.held is not None or sim.holder(block) is not None:
            return False
        body = sim.block_body[block]
        centre = np.array(sim.data.xpos[body], dtype=float)
        grip = self.point_m
        if np.hypot(*(centre[[0, 2]] - grip[[0, 2]])) * 1000 > self.tolerance_mm or abs(centre[1] - grip[1]) > 0.03:
            return False
        grip_quat = np.array(sim.data.mocap_quat[self.mocap_id], dtype=float)
        rot = np.empty(9)
        sim.mj.mju_quat2Mat(rot, grip_quat)
        rel_pos = rot.reshape(3, 3).T @ (centre - grip)
        rel_quat = _quat_mul(_quat_conj(grip_quat), np.array(sim.data.xquat[body], dtype=float))
        weld = self.welds[block]
        sim.model.eq_data[weld, 0:3] = 0.0
        sim.model.eq_data[weld, 3:6] = rel_pos
        sim.model.eq_data[weld, 6:10] = rel_quat
        sim.data.eq_active[weld] = 1
        self.held = block
        return True

    def release(self) -> str | None:
        """Open the hand; the block it held (None when empty)."""
        held, self.held = self.held, None
        if held is not None:
            self.sim.data.eq_active[self.welds[held]] = 0
        return held
