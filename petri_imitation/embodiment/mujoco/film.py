"""Filming the 3D scene: the camera's frames at its fps while the simulation runs, with the truth beside them.

:class:`Recorder` is an observer of a :class:`~.physics.MujocoSim` on the 2D recorder's clock
(:class:`petri_imitation.world.episode.FrameRecorder`): at every ``1 / fps`` seconds of world time it takes a
frame (:class:`~petri_imitation.embodiment.protocols.Frame`, the image and time only: what the robot gets)
and, for scoring only, the true scene then (:func:`.truth.true_scene_3d`). A recording that reaches
``max_frames`` raises, as in 2D, rather than stop without a word.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ...states import ObjectState
from ...world.episode import FrameRecorder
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


class Recorder(FrameRecorder[MujocoSim, MujocoCamera]):
    """Films ``sim`` with ``camera`` while it runs (a context manager; the 2D recorder's clock,
    :class:`~petri_imitation.world.episode.FrameRecorder`: a frame every ``1 / camera.fps`` s,
    :class:`~petri_imitation.world.errors.WorldError` past ``max_frames``); the frames go to :attr:`film`."""

    def __init__(self, sim: MujocoSim, camera: MujocoCamera, *, max_frames: int = 5000) -> None:
        super().__init__(sim, camera, max_frames=max_frames)
        self.sim = sim
        self.film = Film(camera.fps)

    def frame_count(self) -> int:
        return len(self.film)

    def capture(self) -> Frame:
        shot = self.camera.render(index=len(self.film))
        frame = Frame(shot.index, shot.time_s, image=shot.image)
        self.film.frames.append(frame)
        self.film.truth.append(true_scene_3d(self.sim))
        return frame
