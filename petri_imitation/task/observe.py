"""From a watched demonstration to its observation: scene - motion - scene - ...

A :class:`Recording` is what the robot perceived of a demonstration, frame by frame: each
block's centre (mm) and each block's object state, from its percepts
(:meth:`Recording.from_percepts`: a block hidden in a frame keeps its last seen position, a
block whose state cannot be read keeps its last read state).

Rules:

- a frame is *moving* when some block moved faster than ``speed_mm_s`` since the last
  frame, or when some block was out of sight in it (its position only carried over); runs
  of moving frames separated by fewer than ``min_still`` still frames are one motion
  (hysteresis);
- the moved block is the one displaced by more than ``occlusion_mm`` between the still
  frames before and after the motion; other blocks' apparent motions below that are put
  down to occlusion and their states carried over unchanged; a motion with no such block
  is dropped (jitter), one with two is refused (one object moves at a time);
- the scene of a still run is the most frequent scene among its frames;
- the motion's trajectory is the moved block's centre from the last still frame before to
  the first still frame after, every frame (shape (T, 2), mm).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..embodiment.protocols import Percept
from ..states import ObjectState, scene_key
from .errors import TaskError
from .events import Motion, Observation

__all__ = ["Recording", "observe", "motion_segments"]


@dataclass
class Recording:
    """What was perceived of one demonstration: ``times_s`` (T,), each block's centre and state per frame."""

    blocks: tuple[str, ...]
    times_s: list[float] = field(default_factory=list)
    positions: list[dict[str, tuple[float, float]]] = field(default_factory=list)
    scenes: list[dict[str, ObjectState]] = field(default_factory=list)
    name: str = "demonstration"
    gaps: list[bool] = field(default_factory=list)
    """Per frame (when recorded from percepts): some block was not seen, its position carried over."""
    tilts: list[dict[str, float]] = field(default_factory=list)
    """Per frame (when recorded from percepts): each block's last perceived tilt, degrees."""

    def positions_mm(self, block: str) -> np.ndarray:
        """The centre of ``block`` in every frame, shape (T, 2)."""
        return np.array([frame[block] for frame in self.positions], dtype=float)

    def tilt_deg(self, block: str, frame: int) -> float | None:
        """The tilt of ``block`` as last perceived at ``frame`` (degrees), None when never perceived."""
        if not self.tilts:
            return None
        return self.tilts[frame].get(block)

    @property
    def dt_s(self) -> float:
        """Seconds between frames."""
        return float(np.median(np.diff(self.times_s))) if len(self.times_s) > 1 else 0.0

    @classmethod
    def from_percepts(cls, percepts: Sequence[Percept], *, name: str = "demonstration") -> Recording:
        """The recording of a sequence of percepts, from the first frame where every block was seen and read.

        TaskError when no frame shows every block with its state (a blank camera, say).
        """
        blocks = tuple(sorted({b for p in percepts for b in p.blocks}))
        rec = cls(blocks, name=name)
        last_xy: dict[str, tuple[float, float]] = {}
        last_state: dict[str, ObjectState] = {}
        last_tilt: dict[str, float] = {}
        for percept in percepts:
            for block, view in percept.blocks.items():
                if view.centre_mm is not None:
                    last_xy[block] = (float(view.centre_mm[0]), float(view.centre_mm[1]))
                if view.tilt_deg is not None:
                    last_tilt[block] = float(view.tilt_deg)
                if view.state is not None and view.state.block == block and view.state.location != "?":
                    last_state[block] = view.state
            if len(last_xy) < len(blocks) or len(last_state) < len(blocks):
                continue
            rec.times_s.append(float(percept.time_s))
            rec.positions.append(dict(last_xy))
            rec.scenes.append(dict(last_state))
            rec.tilts.append(dict(last_tilt))
            rec.gaps.append(any(view.centre_mm is None for view in percept.blocks.values())
                            or len(percept.blocks) < len(blocks))
        if not blocks or len(rec.times_s) < 2:
            raise TaskError(f"{name}: the camera never saw every block with its state "
                            f"({len(percepts)} frames, blocks seen: {', '.join(blocks) or 'none'})")
        return rec


def motion_segments(recording: Recording, *, speed_mm_s: float = 15.0, min_still: int = 2) -> list[tuple[int, int]]:
    """``(first, last)`` frame indices of each motion: the still frame before and the still frame after."""
    if len(recording.times_s) < 2:
        raise TaskError(f"{recording.name}: a recording needs at least two frames")
    xy = np.stack([recording.positions_mm(b) for b in recording.blocks], axis=1)  # (T, B, 2)
    dt = np.diff(np.asarray(recording.times_s))
    speed = np.linalg.norm(np.diff(xy, axis=0), axis=2).max(axis=1) / dt  # (T-1,)
    moving = np.concatenate([[False], speed > speed_mm_s])
    if len(recording.gaps) == len(moving):
        moving |= np.asarray(recording.gaps, dtype=bool)  # a block out of sight: no evidence it stands still
    segments: list[list[int]] = []
    still_run = min_still
    for k, m in enumerate(moving):
        if m:
            if segments and still_run < min_still:
                segments[-1][1] = k
            else:
                segments.append([k, k])
            still_run = 0
        else:
            still_run += 1
    out = []
    for first, last in segments:
        before, after = max(0, first - 1), min(len(moving) - 1, last + 1)
        if moving[after] or after == last:
            raise TaskError(f"{recording.name}: the recording ends while something moves (frame {last})")
        out.append((before, after))
    return out


def _scene_of_run(recording: Recording, lo: int, hi: int) -> dict[str, ObjectState]:
    counts = Counter(scene_key(recording.scenes[k]) for k in range(lo, hi + 1))
    key = counts.most_common(1)[0][0]
    return {state.block: state for state in key}


def _still_runs(segments: list[tuple[int, int]], n_frames: int) -> list[tuple[int, int]]:
    bounds = [0] + [b for seg in segments for b in seg] + [n_frames - 1]
    return [(bounds[2 * k], bounds[2 * k + 1]) for k in range(len(segments) + 1)]


def observe(recording: Recording, *, speed_mm_s: float = 15.0, min_still: int = 2,
            occlusion_mm: float = 12.0) -> Observation:
    """The observation of a recorded demonstration (see the module docstring for the rules)."""
    segments = motion_segments(recording, speed_mm_s=speed_mm_s, min_still=min_still)
    runs = _still_runs(segments, len(recording.times_s))
    scenes = [_scene_of_run(recording, lo, hi) for lo, hi in runs]
    kept_scenes = [scenes[0]]
    motions: list[Motion] = []
    for k, (before, after) in enumerate(segments):
        moved = [b for b in recording.blocks
                 if np.linalg.norm(recording.positions_mm(b)[after] - recording.positions_mm(b)[before]) > occlusion_mm]
        if not moved:
            continue
        if len(moved) > 1:
            t = recording.times_s[before]
            raise TaskError(f"{recording.name}: blocks {moved} moved at once in motion {k} (t = {t:.2f} s); "
                            "one object moves at a time")
        block = moved[0]
        scene = dict(kept_scenes[-1])
        scene[block] = scenes[k + 1][block]  # the others' apparent changes are occlusion
        trajectory = recording.positions_mm(block)[before:after + 1]
        motions.append(Motion(block, trajectory, dt_s=recording.dt_s))
        kept_scenes.append(scene)
    return Observation(tuple(kept_scenes), tuple(motions), name=recording.name)
