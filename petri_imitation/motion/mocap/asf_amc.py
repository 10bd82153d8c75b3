"""CMU ASF (skeleton) and AMC (motion) files.

An AMC file is ``:FULLY-SPECIFIED`` / ``:DEGREES`` headers, then frames: a frame number on
its own line followed by one line per bone, ``name v1 v2 ...`` (degrees for rotations,
skeleton length units for the root translation). The ASF file names each bone's degrees of
freedom, so a value ``rhumerus rz`` can be looked up by name.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import MotionError

__all__ = ["AMCMotion", "ASFSkeleton", "read_amc", "read_asf", "amc_channels"]

#: The degrees of freedom an ASF bone may name: rotations, translations and length.
ASF_DOFS = ("rx", "ry", "rz", "tx", "ty", "tz", "l")


@dataclass
class AMCMotion:
    """Per-bone values: ``bones[name]`` has shape (frames, dofs of that bone); ``frame_rate`` in Hz (CMU: 120)."""

    bones: dict[str, np.ndarray]
    n_frames: int
    frame_rate: float = 120.0


@dataclass
class ASFSkeleton:
    """Bone names with their DoF names (``"rx"``, ``"ty"``, ...), lengths, directions; root DoF order."""

    root_order: list[str]
    dofs: dict[str, list[str]] = field(default_factory=dict)
    lengths: dict[str, float] = field(default_factory=dict)
    directions: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    length_unit: float = 1.0


def _parse_values(path: Path, number: int, key: str, parts: list[str], count: int | None = None) -> list[float]:
    """The finite numbers after ``key`` on line ``number`` (exactly ``count`` of them when given)."""
    try:
        values = [float(v) for v in parts]
    except ValueError:
        raise MotionError(f"{path}:{number}: expected numbers after {key!r}, got {' '.join(parts)!r}") from None
    if count is not None and len(values) != count:
        raise MotionError(f"{path}:{number}: {key!r} needs {count} number(s), got {len(values)}")
    if not all(np.isfinite(values)):
        raise MotionError(f"{path}:{number}: {key!r} holds a value that is not finite: {' '.join(parts)!r}")
    return values


def read_amc(path: str | Path, frame_rate: float = 120.0) -> AMCMotion:
    """Read an AMC file into per-bone arrays; every frame must list the same bones. ``frame_rate``: Hz, > 0."""
    path = Path(path)
    if not (isinstance(frame_rate, (int, float)) and np.isfinite(frame_rate) and frame_rate > 0):
        raise MotionError(f"read_amc({path}): frame_rate must be a positive number of Hz, not {frame_rate!r}")
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as exc:
        raise MotionError(f"cannot read AMC file {path}: {exc.strerror}") from None
    rows: dict[str, list[list[float]]] = {}
    frames = 0
    for number, raw in enumerate(lines, start=1):
        line = raw.strip()
        if not line or line.startswith(("#", ":")):
            continue
        parts = line.split()
        if len(parts) == 1 and parts[0].isdigit():
            frames += 1
            continue
        if frames == 0:
            raise MotionError(f"{path}:{number}: bone values before the first frame number")
        rows.setdefault(parts[0], []).append(_parse_values(path, number, parts[0], parts[1:]))
    if frames == 0:
        raise MotionError(f"{path}: no frames found (not an AMC file?)")
    bones: dict[str, np.ndarray] = {}
    for name, values in rows.items():
        if len(values) != frames or len({len(v) for v in values}) != 1:
            raise MotionError(f"{path}: bone {name!r} appears in {len(values)} of {frames} frames or changes size")
        bones[name] = np.asarray(values, dtype=np.float64)
    return AMCMotion(bones, frames, frame_rate)


def read_asf(path: str | Path) -> ASFSkeleton:
    """Read the parts of an ASF file the channels need: root order, bone DoFs, lengths, directions."""
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as exc:
        raise MotionError(f"cannot read ASF file {path}: {exc.strerror}") from None
    skeleton = ASFSkeleton(root_order=[])
    section, bone = "", ""
    for number, raw in enumerate(lines, start=1):
        parts = raw.split()
        if not parts or parts[0].startswith("#"):
            continue
        if parts[0].startswith(":"):
            section = parts[0]
            continue
        key = parts[0].lower()
        if section == ":units" and key == "length":
            skeleton.length_unit = _parse_values(path, number, ":units length", parts[1:], 1)[0]
        elif section == ":root" and key == "order":
            skeleton.root_order = [p.lower() for p in parts[1:]]
        elif section == ":bonedata":
            bone = _bone_line(skeleton, path, number, parts, bone)
    if not skeleton.root_order:
        raise MotionError(f"{path}: no ':root order' line (not an ASF file?)")
    return skeleton


def _bone_line(skeleton: ASFSkeleton, path: Path, number: int, parts: list[str], bone: str) -> str:
    key = parts[0].lower()
    if key == "name":
        if len(parts) != 2:
            raise MotionError(f"{path}:{number}: 'name' needs one bone name, got {' '.join(parts[1:])!r}")
        bone = parts[1]
        skeleton.dofs.setdefault(bone, [])
    elif key == "dof" and bone:
        dofs = [p.lower() for p in parts[1:]]
        unknown = [d for d in dofs if d not in ASF_DOFS]
        if not dofs or unknown:
            raise MotionError(f"{path}:{number}: 'dof' needs degrees of freedom among {' '.join(ASF_DOFS)}, "
                              f"got {' '.join(parts[1:])!r}")
        skeleton.dofs[bone] = dofs
    elif key == "axis" and bone:
        _parse_values(path, number, "axis", parts[1:4], 3)
        if len(parts) != 5 or sorted(parts[4].upper()) != ["X", "Y", "Z"]:
            raise MotionError(f"{path}:{number}: 'axis' needs three angles and an order such as XYZ, "
                              f"got {' '.join(parts[1:])!r}")
    elif key == "length" and bone:
        skeleton.lengths[bone] = _parse_values(path, number, "length", parts[1:], 1)[0]
    elif key == "direction" and bone:
        values = _parse_values(path, number, "direction", parts[1:], 3)
        skeleton.directions[bone] = (values[0], values[1], values[2])
    return bone


def amc_channels(
    motion: AMCMotion, channels: list[str], skeleton: ASFSkeleton | None = None
) -> np.ndarray:
    """Columns ``"bone.dof"`` (e.g. ``"rhumerus.rz"``) of ``motion`` as shape (frames, len(channels)).

    DoF positions come from ``skeleton`` when given, else from the CMU skeleton's (root
    ``tx ty tz rx ry rz``; clavicles ``ry rz``; wrists ``ry``; other two-DoF bones ``rx rz``).
    """
    if not channels:
        raise MotionError("amc_channels: no channel asked for (give names like 'rhumerus.rz')")
    columns = []
    for channel in channels:
        bone, _, dof = channel.partition(".")
        if bone not in motion.bones:
            raise MotionError(f"channel {channel!r}: bone {bone!r} is not in the motion")
        order = _dof_order(bone, motion.bones[bone].shape[1], skeleton)
        if dof not in order:
            raise MotionError(f"channel {channel!r}: bone {bone!r} has DoFs {order}")
        columns.append(motion.bones[bone][:, order.index(dof)])
    return np.stack(columns, axis=1)


def _dof_order(bone: str, width: int, skeleton: ASFSkeleton | None) -> list[str]:
    if bone == "root":
        return skeleton.root_order if skeleton else ["tx", "ty", "tz", "rx", "ry", "rz"]
    if skeleton and bone in skeleton.dofs:
        return skeleton.dofs[bone]
    if width == 2:
        return ["ry", "rz"] if bone.endswith("clavicle") else ["rx", "rz"]
    defaults = {1: ["ry"] if bone.endswith("wrist") else ["rx"], 3: ["rx", "ry", "rz"]}
    return defaults.get(width, [f"d{i}" for i in range(width)])
