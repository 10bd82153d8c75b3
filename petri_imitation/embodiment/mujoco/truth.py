"""The true object state of every block of the 3D scene, for scoring code and the scripted person only.

The rules are the 2D world's (:mod:`petri_imitation.world.truth`, ``docs/world.md``), read on the
blocks' outlines projected onto the table's plane (:meth:`.physics.MujocoSim.corners_mm`): location
the named position nearest the centre's x; support the blocks whose top lies within 2.5 mm of the
block's lowest corner and that overlap it along x; offset from the supports' mean x; the tilt in the
camera's plane folded by the block's symmetry; aligned when the offset is within 6 mm, the tilt within
5 degrees, and the block does not lean on the table and a block at once. A block turned out of the
plane (toppled towards the camera) counts as tilted.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ...states import TABLE, ObjectState
from ...world.layout import LOCATION_X_MM
from ...world.truth import ANGLE_TOLERANCE_DEG, CONTACT_TOLERANCE_MM, OFFSET_TOLERANCE_MM
from .physics import MujocoSim

__all__ = ["true_scene_3d", "true_offsets_mm"]


def _folded_deg(sim: MujocoSim, name: str) -> float:
    spec = sim.block(name)
    period = 90.0 if spec.width_mm == spec.height_mm else 180.0
    angle = math.degrees(sim.pose_mm(name)[2])
    folded = (angle + period / 2) % period - period / 2
    out_of_plane = math.degrees(math.acos(min(1.0, abs(float(sim.rotation(name)[1, 1])))))
    return folded if abs(folded) >= out_of_plane else math.copysign(out_of_plane, folded or 1.0)


def _supports(sim: MujocoSim, name: str) -> list[str]:
    corners = sim.corners_mm(name)
    bottom, left, right = corners[:, 1].min(), corners[:, 0].min(), corners[:, 0].max()
    found = []
    for other in sim.block_names:
        if other == name or sim.centre_m(other)[2] >= sim.centre_m(name)[2]:
            continue
        oc = sim.corners_mm(other)
        overlap = min(right, oc[:, 0].max()) - max(left, oc[:, 0].min())
        if overlap > 0.5 and abs(oc[:, 1].max() - bottom) <= CONTACT_TOLERANCE_MM:
            found.append(other)
    return found


def _offset_mm(sim: MujocoSim, name: str, supports: list[str]) -> float:
    return sim.pose_mm(name)[0] - float(np.mean([sim.pose_mm(s)[0] for s in supports])) if supports else 0.0


def true_offsets_mm(sim: MujocoSim) -> dict[str, float]:
    """Each block's offset from the centre of what carries it (0 on the table), mm."""
    return {name: _offset_mm(sim, name, _supports(sim, name)) for name in sim.block_names}


def true_scene_3d(sim: MujocoSim, location_x_mm: Mapping[str, float] = LOCATION_X_MM) -> dict[str, ObjectState]:
    """Each block's true state (see the module docstring)."""
    scene = {}
    for name in sim.block_names:
        supports = _supports(sim, name)
        bottom = float(sim.corners_mm(name)[:, 1].min())
        on_ground = abs(bottom) <= CONTACT_TOLERANCE_MM or sim.fell(name)
        aligned = (abs(_offset_mm(sim, name, supports)) <= OFFSET_TOLERANCE_MM
                   and abs(_folded_deg(sim, name)) <= ANGLE_TOLERANCE_DEG)
        if supports and on_ground:
            aligned = False
        x = sim.pose_mm(name)[0]
        location = min(location_x_mm, key=lambda n: abs(location_x_mm[n] - x))
        support = "+".join(sorted(supports)) if supports else TABLE
        scene[name] = ObjectState(name, location, support, aligned)
    return scene
