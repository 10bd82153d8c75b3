"""Recording an episode: camera frames at the camera's rate with the world's truth beside each.

>>> from petri_imitation.world import Camera, Demonstrator, EpisodeRecorder, task_world
>>> world = task_world("two_blocks")
>>> with EpisodeRecorder(world, Camera(random_state=1)) as recorder:
...     _ = Demonstrator(world, random_state=1).perform("two_blocks")
>>> episode = recorder.episode
>>> episode.scenes[-1]["blue"].describe()
'blue block on red at C'

The recorder is a world observer (:class:`FrameRecorder`, shared with the 3D world's recorder): after
every world step it takes a frame when the next frame time (``k / camera.fps``) has come. With each
frame it keeps the time, every hand's position, the block each hand holds, the true state of every
block (:mod:`.truth`), the block poses, and whether the world is still. :func:`save_episode` writes
PNG frames, a GIF and a JSON index, each file atomically.
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field
from pathlib import Path
from types import TracebackType
from typing import Any, Generic, Protocol, Self, TypeVar

import numpy as np
from numpy.typing import NDArray
from PIL import Image

from ..files import write_bytes_atomic, write_json_atomic
from ..states import ObjectState
from .camera import Camera, Frame
from .errors import WorldError
from .physics import BlockPose, BlockWorld
from .truth import TrueState, true_states

__all__ = ["Episode", "EpisodeRecorder", "FrameRecorder", "save_episode", "save_gif"]


@dataclass
class Episode:
    """A recorded episode; every list has one entry per frame.

    ``hands_mm``: hand name -> positions shape (F, 2); ``held``: per frame, hand name -> block
    or None; ``truth``: per frame, block -> :class:`TrueState`; ``still``: the world was at rest.
    """

    fps: float
    frames: list[Frame] = field(default_factory=list)
    times_s: list[float] = field(default_factory=list)
    hand_positions: list[dict[str, tuple[float, float]]] = field(default_factory=list)
    held: list[dict[str, str | None]] = field(default_factory=list)
    truth: list[dict[str, TrueState]] = field(default_factory=list)
    poses: list[dict[str, BlockPose]] = field(default_factory=list)
    still: list[bool] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.frames)

    def slice(self, start: int | None = None, stop: int | None = None, step: int | None = None) -> Episode:
        """The frames ``start:stop:step`` of this episode, as an episode."""
        cut = slice(start, stop, step)
        return Episode(
            self.fps / (step or 1),
            self.frames[cut],
            self.times_s[cut],
            self.hand_positions[cut],
            self.held[cut],
            self.truth[cut],
            self.poses[cut],
            self.still[cut],
        )

    @property
    def scenes(self) -> list[dict[str, ObjectState]]:
        """The true symbolic scene of each frame."""
        return [{name: t.state for name, t in truth.items()} for truth in self.truth]

    def hands_mm(self) -> dict[str, NDArray[np.float64]]:
        """Each hand's positions, shape (F, 2), by hand name."""
        names = self.hand_positions[0] if self.hand_positions else {}
        return {name: np.array([p[name] for p in self.hand_positions], dtype=float) for name in names}

    def block_track_mm(self, name: str) -> NDArray[np.float64]:
        """Block ``name``'s true centre per frame, shape (F, 2)."""
        return np.array([[p[name].x_mm, p[name].y_mm] for p in self.poses], dtype=float)


class Filmed(Protocol):
    """A world a recorder can film: its clock (s) and the observers it calls after every step."""

    @property
    def time_s(self) -> float: ...

    @property
    def observers(self) -> list[Any]: ...


class Rated(Protocol):
    """A camera as a recorder sees it: the frames a second it films at."""

    @property
    def fps(self) -> float: ...


W = TypeVar("W", bound=Filmed)
C = TypeVar("C", bound=Rated)


class FrameRecorder(Generic[W, C]):
    """An observer of ``world`` that takes a frame every ``1 / camera.fps`` seconds of world time while attached
    (a context manager), the truth beside each for scoring only: what a frame keeps is the subclass's
    :meth:`capture` (the 2D :class:`EpisodeRecorder`, the 3D
    :class:`~petri_imitation.embodiment.mujoco.film.Recorder`).

    The first frame is taken when recording starts (:meth:`start`, or entering the ``with``); after every
    world step a frame is taken when the next frame time has come. ``max_frames`` bounds the recording
    (:class:`WorldError` when exceeded: a film cut short without a word would be read as the whole).
    """

    def __init__(self, world: W, camera: C, *, max_frames: int = 5000) -> None:
        if int(max_frames) < 1:
            raise WorldError(f"max_frames = {max_frames!r} must be at least 1")
        self.world = world
        self.camera = camera
        self.max_frames = int(max_frames)
        self._next_time = 0.0
        self._started = False

    def start(self) -> Self:
        """Attach to the world and take the first frame (once; later calls do nothing)."""
        if not self._started:
            self._started = True
            self._next_time = self.world.time_s
            self.world.observers.append(self)
            self(self.world)
        return self

    def detach(self) -> None:
        """Stop filming (the frames taken are kept)."""
        if self in self.world.observers:
            self.world.observers.remove(self)

    def __enter__(self) -> Self:
        return self.start()

    def __exit__(
        self, kind: type[BaseException] | None, value: BaseException | None, trace: TracebackType | None
    ) -> None:
        self.detach()

    def __call__(self, world: W) -> None:
        if world.time_s + 1e-9 < self._next_time:
            return
        if self.frame_count() >= self.max_frames:
            raise WorldError(f"the recording reached max_frames = {self.max_frames}")
        self._next_time += 1.0 / self.camera.fps
        self.capture()

    def frame_count(self) -> int:
        """The frames taken so far."""
        raise NotImplementedError

    def capture(self) -> object:
        """Take one frame now, with the truth beside it; returns the frame."""
        raise NotImplementedError


class EpisodeRecorder(FrameRecorder[BlockWorld, Camera]):
    """Records an :class:`Episode` of ``world`` through ``camera`` while attached (a context manager; see
    :class:`FrameRecorder`: a frame every ``1 / camera.fps`` s, :class:`WorldError` past ``max_frames``)."""

    def __init__(self, world: BlockWorld, camera: Camera, *, max_frames: int = 5000) -> None:
        super().__init__(world, camera, max_frames=max_frames)
        self.episode = Episode(camera.fps)

    def frame_count(self) -> int:
        return len(self.episode)

    def stop(self) -> Episode:
        """Stop recording; the episode."""
        self.detach()
        return self.episode

    def capture(self) -> Frame:
        """Take one frame now, with the truth beside it."""
        world, ep = self.world, self.episode
        frame = self.camera.render(world, index=len(ep))
        ep.frames.append(frame)
        ep.times_s.append(world.time_s)
        ep.hand_positions.append({name: hand.position_mm for name, hand in world.hands.items()})
        ep.held.append({name: hand.held for name, hand in world.hands.items()})
        ep.truth.append(true_states(world))
        ep.poses.append(world.poses())
        ep.still.append(world.is_stable())
        return frame


def _png(image: NDArray[np.uint8]) -> bytes:
    buffer = io.BytesIO()
    Image.fromarray(image).save(buffer, format="PNG")
    return buffer.getvalue()


def save_gif(episode: Episode, path: str | Path, *, every: int = 1, scale: float = 1.0, colours: int = 64) -> Path:
    """Write the episode as an animated GIF at the camera's frame rate (every ``every``-th frame).

    ``scale`` resizes frames; ``colours`` bounds the palette (fewer colours, smaller file).
    """
    if len(episode) == 0:
        raise WorldError("the episode has no frames to write")
    if every < 1 or not (0 < scale <= 4) or not (2 <= colours <= 256):
        raise WorldError(f"every ({every}) must be >= 1, scale ({scale}) in (0, 4], colours ({colours}) in [2, 256]")
    images = []
    for frame in episode.frames[::every]:
        image = Image.fromarray(frame.image)
        if scale != 1.0:
            image = image.resize((round(image.width * scale), round(image.height * scale)), Image.Resampling.BILINEAR)
        images.append(image.quantize(colours, method=Image.Quantize.FASTOCTREE))
    buffer = io.BytesIO()
    duration_ms = int(round(1000.0 * every / episode.fps))
    images[0].save(buffer, format="GIF", save_all=True, append_images=images[1:], duration=duration_ms, loop=0)
    return write_bytes_atomic(path, buffer.getvalue())


def _index(episode: Episode) -> dict[str, object]:
    return {
        "fps": episode.fps,
        "frames": [
            {
                "file": f"frame_{k:04d}.png",
                "time_s": round(episode.times_s[k], 6),
                "perturbations": frame.perturbations,
                "cast_channel": frame.cast_channel,
                "occluded": list(frame.occluded),
                "hands_mm": episode.hand_positions[k],
                "held": episode.held[k],
                "still": episode.still[k],
                "true": {name: t.state.place_id() for name, t in episode.truth[k].items()},
                "offset_mm": {name: round(t.offset_mm, 3) for name, t in episode.truth[k].items()},
            }
            for k, frame in enumerate(episode.frames)
        ],
    }


def save_episode(episode: Episode, folder: str | Path, *, gif: bool = True, pngs: bool = True) -> list[Path]:
    """Write ``frame_NNNN.png`` files, ``episode.gif`` and ``episode.json`` into ``folder``; returns the paths."""
    target = Path(folder)
    written = []
    if pngs:
        for k, frame in enumerate(episode.frames):
            written.append(write_bytes_atomic(target / f"frame_{k:04d}.png", _png(frame.image)))
    if gif:
        written.append(save_gif(episode, target / "episode.gif"))
    written.append(write_json_atomic(target / "episode.json", _index(episode)))
    return written
