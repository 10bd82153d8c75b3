"""A minimal URDF reader: one serial chain of revolute and fixed joints, and its forward kinematics.

Enough to build an arm from a URDF file (``<joint>`` origins ``xyz``/``rpy``, axes, limits) and
compute where its tip lies for given joint angles. It checks the package's hand-written arm
model (:mod:`petri_imitation.robot.kinematics`) against the robot's own description. Lengths
in the file are metres; this module returns mm.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from lxml import etree
from numpy.typing import ArrayLike, NDArray

from petri_imitation.robot.errors import UrdfError

__all__ = ["UrdfJoint", "UrdfChain", "load_chain"]

_MOVING = ("revolute", "continuous", "prismatic")


@dataclass(frozen=True)
class UrdfJoint:
    """One joint of a URDF: its parent-to-joint transform (mm), axis and limits (rad, rad/s)."""

    name: str
    kind: str
    parent: str
    child: str
    xyz_mm: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float
    upper: float
    velocity: float

    @property
    def moves(self) -> bool:
        return self.kind in _MOVING


@dataclass(frozen=True)
class UrdfChain:
    """The joints from ``base`` to ``tip`` in order; the moving ones take angles, the rest are fixed."""

    base: str
    tip: str
    joints: tuple[UrdfJoint, ...]

    @property
    def moving(self) -> tuple[UrdfJoint, ...]:
        return tuple(j for j in self.joints if j.moves)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.moving)

    @property
    def lower(self) -> NDArray[np.float64]:
        return np.array([j.lower for j in self.moving])

    @property
    def upper(self) -> NDArray[np.float64]:
        return np.array([j.upper for j in self.moving])

    @property
    def max_velocity(self) -> NDArray[np.float64]:
        return np.array([j.velocity for j in self.moving])

    def tip_position(self, q: ArrayLike) -> NDArray[np.float64]:
        """The tip's origin in the base frame, mm, shape (3,), for angles ``q`` of the moving joints."""
        angles = np.asarray(q, dtype=float)
        if angles.shape != (len(self.moving),):
            raise UrdfError(
                f"chain {self.base}->{self.tip} has {len(self.moving)} moving joints, got shape {angles.shape}"
            )
        transform = np.eye(4)
        values = iter(angles)
        for joint in self.joints:
            transform = transform @ _origin(joint)
            if joint.moves:
                transform = transform @ _motion(joint, next(values))
        return transform[:3, 3]


def load_chain(path: str | os.PathLike[str], base: str, tip: str, *, treat_as_fixed: Sequence[str] = ()) -> UrdfChain:
    """Read the chain of joints from link ``base`` to link ``tip`` from the URDF file at ``path``.

    Joints named in ``treat_as_fixed`` (e.g. a gripper's open/close joint before the hand frame)
    are kept at angle 0. Raises :class:`UrdfError` naming the file and the missing link or joint.
    """
    source = Path(path)
    try:
        parser = etree.XMLParser(resolve_entities=False, no_network=True, remove_comments=True)
        root = etree.parse(str(source), parser).getroot()
    except (OSError, etree.XMLSyntaxError) as exc:
        raise UrdfError(f"{source}: cannot read URDF: {exc}") from exc
    by_child: dict[str, UrdfJoint] = {}
    joint_lines: dict[str, object] = {}  # line numbers (lxml-stubs types sourceline loosely)
    for element in root.findall("joint"):  # direct children only: gazebo plugins nest <joint> too
        joint = _read_joint(element, source, treat_as_fixed)
        by_child[joint.child] = joint
        joint_lines[joint.name] = element.sourceline
    chain: list[UrdfJoint] = []
    link, visited = tip, {tip}
    while link != base:
        if link not in by_child:
            raise UrdfError(f"{source}: no joint leads to link {link!r} on the way from {tip!r} to {base!r}")
        joint = by_child[link]
        if joint.kind not in _MOVING and joint.kind != "fixed":  # floating, planar or a typo: not a chain joint
            raise UrdfError(f"{source}: joint {joint.name!r} (line {joint_lines[joint.name]}) has type "
                            f"{joint.kind!r}; a chain takes {', '.join(_MOVING)} or fixed joints")
        chain.append(joint)
        link = joint.parent
        if link in visited:  # a joint cycle (or a joint whose parent is its child) never reaches the base
            raise UrdfError(f"{source}: joint {joint.name!r} (line {joint_lines[joint.name]}) closes a cycle "
                            f"at link {link!r} on the way from {tip!r} to {base!r}")
        visited.add(link)
    return UrdfChain(base=base, tip=tip, joints=tuple(reversed(chain)))


def _read_joint(element: etree._Element, source: Path, treat_as_fixed: Sequence[str]) -> UrdfJoint:
    name = element.get("name", "")
    where = f"{source}: joint {name!r} (line {element.sourceline})"
    parent, child = element.find("parent"), element.find("child")
    if parent is None or child is None:
        raise UrdfError(f"{where} lacks <parent> or <child>")
    kind = "fixed" if name in treat_as_fixed else element.get("type", "")
    origin = element.find("origin")
    axis = element.find("axis")
    limit = element.find("limit")
    attrs: Mapping[str, str] = {} if limit is None else {str(k): str(v) for k, v in limit.attrib.items()}
    xyz = _triple(origin, "xyz", where)
    direction = _triple(axis, "xyz", where, default=(1.0, 0.0, 0.0))
    if kind in _MOVING and not np.linalg.norm(direction) > 0.0:  # fixed joints often carry axis 0 0 0
        raise UrdfError(f"{where}: <axis xyz={axis.get('xyz') if axis is not None else None!r}> is the zero vector")
    lower, upper = _limit(attrs, "lower", "-inf", where), _limit(attrs, "upper", "inf", where)
    if lower > upper:
        raise UrdfError(f"{where}: <limit> lower={lower} is above upper={upper}")
    return UrdfJoint(
        name=name,
        kind=kind,
        parent=parent.get("link", ""),
        child=child.get("link", ""),
        xyz_mm=(xyz[0] * 1000.0, xyz[1] * 1000.0, xyz[2] * 1000.0),
        rpy=_triple(origin, "rpy", where),
        axis=direction,
        lower=lower,
        upper=upper,
        velocity=_limit(attrs, "velocity", "inf", where),
    )


def _limit(attrs: Mapping[str, str], name: str, default: str, where: str) -> float:
    """One ``<limit>`` attribute as a number (infinite limits allowed, NaN not); UrdfError naming it."""
    text = attrs.get(name, default)
    try:
        value = float(text)
    except ValueError:
        raise UrdfError(f"{where}: <limit {name}={text!r}> is not a number") from None
    if np.isnan(value):
        raise UrdfError(f"{where}: <limit {name}={text!r}> is not a number")
    return value


def _triple(
    element: etree._Element | None, attribute: str, where: str, default: tuple[float, float, float] = (0.0, 0.0, 0.0)
) -> tuple[float, float, float]:
    text = None if element is None else element.get(attribute)
    if text is None:
        return default
    try:
        values = [float(v) for v in text.split()]
    except ValueError as exc:
        raise UrdfError(f"{where}: {attribute}={text!r} is not three finite numbers") from exc
    if len(values) != 3 or not all(np.isfinite(values)):
        raise UrdfError(f"{where}: {attribute}={text!r} is not three finite numbers")
    return values[0], values[1], values[2]


def _origin(joint: UrdfJoint) -> NDArray[np.float64]:
    """The homogeneous transform of a joint's ``<origin>``: translate, then roll-pitch-yaw (fixed axes x, y, z)."""
    roll, pitch, yaw = joint.rpy
    transform = np.eye(4)
    transform[:3, :3] = (
        _axis_angle((0.0, 0.0, 1.0), yaw) @ _axis_angle((0.0, 1.0, 0.0), pitch) @ _axis_angle((1.0, 0.0, 0.0), roll)
    )
    transform[:3, 3] = joint.xyz_mm
    return transform


def _motion(joint: UrdfJoint, value: float) -> NDArray[np.float64]:
    """The joint's own motion: a rotation about (or, prismatic, a shift along, m -> mm) its axis."""
    transform = np.eye(4)
    if joint.kind == "prismatic":
        transform[:3, 3] = np.asarray(joint.axis) * value * 1000.0
    else:
        transform[:3, :3] = _axis_angle(joint.axis, value)
    return transform


def _axis_angle(axis: Sequence[float], angle: float) -> NDArray[np.float64]:
    """Rodrigues' rotation matrix about a (normalised) ``axis`` by ``angle`` rad, shape (3, 3)."""
    u = np.asarray(axis, dtype=float)
    u = u / np.linalg.norm(u)
    k = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)
