"""Filming the 3D scene: the camera's frames at its fps while the simulation runs, with the truth beside them.

:class:`Recorder` is an observer of a :class:`~.physics.MujocoSim`: at every ``1 / fps`` seconds of world
time it takes a frame (:class:`~petri_imitation.embodiment.protocols.Frame`, the image and time only: what
the robot gets) and, for scoring only, the true scene then (:func:`.truth.true_scene_3d`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import TracebackType

import numpy as np
from numpy.typing import NDArray

from ...states import ObjectState
from ..protocols import Frame
from .camera import MujocoCamera
from .physics import MujocoSim
from .truth import true_scene_3d

__all__ = ["Film", "Recorder"]


@dataclass
class Film:
    """What a recorder took: ``frames`` (what the robot may see), ``truth`` (the true scene of each, for
    scoring only), ``fps``."""

    fps: float
    frames: list[Frame] = field(default_factory=list)
    truth: list[dict[str, ObjectState]] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.frames)

    @property
    def images(self) -> list[NDArray[np.uint8]]:
        return [f.image for f in self.frames if f.image is not None]

    @property
    def times_s(self) -> list[float]:
        return [f.time_s for f in self.frames]


class Recorder:
    """Films ``sim`` with ``camera`` while it runs (a context manager; see the module docstring)."""

    def __init__(self, sim: MujocoSim, camera: MujocoCamera, *, max_frames: int = 5000) -> None:
        self.sim, self.camera, self.max_frames = sim, camera, int(max_frames)
        self.film = Film(camera.fps)
        self._next = sim.time_s

    def __enter__(self) -> Recorder:
        self.capture()
        self._next = self.sim.time_s + 1.0 / self.camera.fps
        self.sim.observers.append(self)
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 trace: TracebackType | None) -> None:
        if self in self.sim.observers:
            self.sim.observers.remove(self)

    def __call__(self, sim: MujocoSim) -> None:
        if sim.time_s + 1e-9 < self._next or len(self.film) >= self.max_frames:
            return
        self._next += 1.0 / self.camera.fps
        self.capture()

    def capture(self) -> Frame:
        shot = self.camera.render(index=len(self.film))
        frame = Frame(shot.index, shot.time_s, image=shot.image)
        self.film.frames.append(frame)
        self.film.truth.append(true_scene_3d(self.sim))
        return frame
