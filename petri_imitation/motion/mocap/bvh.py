"""BVH motion files: the joint hierarchy (offsets, channels) and the per-frame channel values."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import MotionError

__all__ = ["BVHMotion", "read_bvh"]

#: The channel names a BVH joint may declare (compared without case).
BVH_CHANNELS = frozenset(f"{axis}{kind}" for axis in "xyz" for kind in ("position", "rotation"))


@dataclass
class BVHMotion:
    """``joints`` in file order with ``parents`` (-1 for the root) and ``offsets`` (J, 3);
    ``channels`` as ``(joint, name)`` pairs, ``values`` shape (frames, channels); ``frame_time`` in s."""

    joints: list[str]
    parents: list[int]
    offsets: np.ndarray
    channels: list[tuple[str, str]]
    values: np.ndarray
    frame_time: float

    def channel(self, joint: str, name: str) -> np.ndarray:
        """Values of one channel, e.g. ``channel("Hips", "Yposition")``, shape (frames,)."""
        try:
            return np.asarray(self.values[:, self.channels.index((joint, name))])
        except ValueError:
            raise MotionError(f"BVH motion has no channel {name!r} on joint {joint!r}") from None


_Hierarchy = tuple[list[str], list[int], list[list[float]], list[tuple[str, str]], int]


class _HierarchyReader:
    """The HIERARCHY section line by line: joints, their parents, offsets and channels."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.joints: list[str] = []
        self.parents: list[int] = []
        self.offsets: list[list[float]] = []
        self.channels: list[tuple[str, str]] = []
        self.stack: list[int] = []
        self.current = -1

    def where(self, number: int) -> str:
        return f"{self.path}:{number}"

    def joint(self, number: int, key: str, parts: list[str]) -> None:
        if key != "ROOT" and not self.joints:
            raise MotionError(f"{self.where(number)}: {key} before the ROOT joint")
        name = " ".join(parts[1:]) if key != "END" else f"{self.joints[self.current]}_end"
        self.joints.append(name)
        self.parents.append(self.stack[-1] if self.stack else -1)
        self.offsets.append([0.0, 0.0, 0.0])
        self.current = len(self.joints) - 1

    def close(self, number: int) -> None:
        if not self.stack:
            raise MotionError(f"{self.where(number)}: unbalanced '}}' in the hierarchy")
        self.stack.pop()
        self.current = self.stack[-1] if self.stack else -1

    def offset(self, number: int, raw: str, parts: list[str]) -> None:
        if self.current < 0:
            raise MotionError(f"{self.where(number)}: OFFSET outside a joint")
        try:
            values = [float(v) for v in parts[1:]]
        except ValueError:
            raise MotionError(f"{self.where(number)}: bad OFFSET line {raw.strip()!r}") from None
        if len(values) != 3 or not all(np.isfinite(values)):
            raise MotionError(f"{self.where(number)}: OFFSET needs three finite numbers, got {raw.strip()!r}")
        self.offsets[self.current] = values

    def declare(self, number: int, raw: str, parts: list[str]) -> None:
        if self.current < 0:
            raise MotionError(f"{self.where(number)}: CHANNELS outside a joint (before ROOT?)")
        if len(parts) < 2 or not parts[1].isdigit() or int(parts[1]) != len(parts) - 2:
            raise MotionError(f"{self.where(number)}: CHANNELS count does not match the names that follow: "
                              f"{raw.strip()!r}")
        unknown = [c for c in parts[2:] if c.lower() not in BVH_CHANNELS]
        if unknown:
            raise MotionError(f"{self.where(number)}: unknown channel {unknown[0]!r} (a BVH channel is one of "
                              f"Xposition Yposition Zposition Xrotation Yrotation Zrotation)")
        self.channels.extend((self.joints[self.current], c) for c in parts[2:])

    def end(self, number: int) -> _Hierarchy:
        if self.stack:
            raise MotionError(f"{self.where(number)}: MOTION with {len(self.stack)} joint(s) still open "
                              "(a '}' is missing in the hierarchy)")
        if not self.joints:
            raise MotionError(f"{self.where(number)}: MOTION before any ROOT joint")
        return self.joints, self.parents, self.offsets, self.channels, number


def _hierarchy(path: Path, lines: list[str]) -> _Hierarchy:
    reader = _HierarchyReader(path)
    for number, raw in enumerate(lines, start=1):
        parts = raw.split()
        if not parts:
            continue
        key = parts[0].upper()
        if key == "MOTION":
            return reader.end(number)
        if key in ("ROOT", "JOINT", "END"):
            reader.joint(number, key, parts)
        elif key == "{":
            reader.stack.append(reader.current)
        elif key == "}":
            reader.close(number)
        elif key == "OFFSET":
            reader.offset(number, raw, parts)
        elif key == "CHANNELS":
            reader.declare(number, raw, parts)
    raise MotionError(f"{path}: no MOTION section")


def _frames(path: Path, lines: list[str], first: int, width: int) -> np.ndarray:
    """The frame lines from line index ``first`` on, shape (frames, width); MotionError naming a bad line."""
    rows = []
    for number, raw in enumerate(lines[first:], start=first + 1):
        if not raw.strip():
            continue
        try:
            row = [float(v) for v in raw.split()]
        except ValueError:
            raise MotionError(f"{path}:{number}: a frame value is not a number") from None
        if len(row) != width:
            raise MotionError(f"{path}:{number}: the frame holds {len(row)} values, the hierarchy declares {width}")
        if not all(np.isfinite(row)):
            raise MotionError(f"{path}:{number}: the frame holds a value that is not finite (nan or inf)")
        rows.append(row)
    return np.array(rows, dtype=np.float64).reshape(len(rows), width)


def read_bvh(path: str | Path) -> BVHMotion:
    """Read a BVH file; the number of values per frame must match the declared channels.

    Raises MotionError naming the file and line for a malformed hierarchy (an unclosed joint,
    CHANNELS outside a joint or with the wrong count, an OFFSET that is not three finite
    numbers), a frame time that is not a positive finite number of seconds, or a frame value
    that is not finite.
    """
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as exc:
        raise MotionError(f"cannot read BVH file {path}: {exc.strerror}") from None
    if not lines or lines[0].strip().upper() != "HIERARCHY":
        raise MotionError(f"{path}:1: a BVH file starts with HIERARCHY")
    joints, parents, offsets, channels, motion_line = _hierarchy(path, lines)
    header = {}
    for raw in lines[motion_line : motion_line + 2]:
        key, _, value = raw.partition(":")
        header[key.strip().lower()] = value.strip()
    try:
        n_frames, frame_time = int(header["frames"]), float(header["frame time"])
    except (KeyError, ValueError):
        raise MotionError(f"{path}:{motion_line + 1}: expected 'Frames:' and 'Frame Time:' lines") from None
    if not (np.isfinite(frame_time) and frame_time > 0.0):
        raise MotionError(f"{path}:{motion_line + 2}: Frame Time must be a positive number of seconds, "
                          f"got {header['frame time']!r}")
    values = _frames(path, lines, motion_line + 2, len(channels))
    if values.shape[0] != n_frames:
        raise MotionError(f"{path}: header says {n_frames} frames, the file holds {values.shape[0]}")
    return BVHMotion(joints, parents, np.asarray(offsets), channels, values, frame_time)
