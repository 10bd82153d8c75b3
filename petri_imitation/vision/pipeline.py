"""The robot's perception of camera frames: features, stillness, hidden blocks and object states.

:class:`Perception` implements :class:`petri_imitation.embodiment.Perception`: it turns camera
:class:`~petri_imitation.embodiment.Frame` s into :class:`~petri_imitation.embodiment.Percept` s
from the images alone:

- per-block colour features (:func:`~.features.extract_features`: HSV segmentation, morphology,
  contours, geometry in mm through the calibration);
- *still*: over the last ``window`` frames the same blocks are seen, none moved more than
  ``still_tolerance_mm`` and none changed its seen area by more than ``area_tolerance``
  (:mod:`.stillness`): judged from the frames, never from the physics;
- *hidden*: a known block not seen, or seen with less than ``min_visible`` of its usual area
  (its median area over the still frames seen so far), e.g. under the hand or behind a tilted
  block. A hidden block is still in the percept, in the state it was last read in but at an
  unknown location ``"?"`` and with no geometry (the thesis's tilted green block hid the blue
  one, so blue was perceived in another state);
- object states read by the SOM-based :class:`~.states.ObjectStateRecognizer` learned without
  labels from still frames (:meth:`learn`); with ``incremental`` (the default) it keeps
  learning from every still frame it perceives, so a situation never seen gets a unit of its
  own (thesis 5.1).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from ..embodiment.protocols import BlockView, Frame, Percept
from ..states import ObjectState
from .calibration import LinearCalibration, as_calibration
from .errors import VisionError
from .features import BlockFeatures, ColourModel, SegmentationParams, colour_model, extract_features
from .states import ObjectStateRecognizer
from .stillness import still_frames

__all__ = ["Perception", "default_colours"]


def default_colours() -> list[ColourModel]:
    """One :class:`ColourModel` per block of the world's layout."""
    from ..world.layout import BLOCKS

    return [colour_model(name, spec.rgb) for name, spec in BLOCKS.items()]


class Perception:
    """Camera frames -> per-block features -> percepts with object states (see the module docstring).

    ``calibration``: a :class:`LinearCalibration` or the world camera's calibration;
    ``colours``: the block colours to look for; ``params``: segmentation settings;
    ``recognizer``: the SOM-based state recognizer (fit it with :meth:`learn`); ``window``,
    ``still_tolerance_mm``, ``area_tolerance``: stillness; ``min_visible``: below this share of
    its usual area a block counts as hidden; ``incremental``: keep learning from still frames.
    ``frames_learned_`` counts the still frames learned from after :meth:`learn`.
    """

    def __init__(
        self,
        calibration: object,
        colours: Sequence[ColourModel] | None = None,
        params: SegmentationParams | None = None,
        recognizer: ObjectStateRecognizer | None = None,
        *,
        window: int = 3,
        still_tolerance_mm: float = 1.5,
        area_tolerance: float = 0.08,
        min_visible: float = 0.6,
        incremental: bool = True,
        random_state: int = 0,
    ) -> None:
        self.calibration: LinearCalibration = as_calibration(calibration)
        self.colours = list(colours) if colours is not None else default_colours()
        self.params = params or SegmentationParams()
        self.recognizer = recognizer or ObjectStateRecognizer(
            12, 12, colours={c.name: c.hue * 2.0 for c in self.colours}, random_state=random_state
        )
        self.window = window
        self.still_tolerance_mm = still_tolerance_mm
        self.area_tolerance = area_tolerance
        self.min_visible = min_visible
        self.incremental = incremental
        self.frames_learned_ = 0
        self._recent: deque[dict[str, BlockFeatures]] = deque(maxlen=window)
        self._areas: dict[str, list[float]] = {}
        self._last_state: dict[str, ObjectState] = {}

    # ------------------------------------------------------------------ single images
    def features(self, image: NDArray[np.uint8]) -> dict[str, BlockFeatures]:
        """The features of every block seen in ``image`` (RGB uint8, shape (H, W, 3))."""
        return extract_features(image, self.calibration, self.colours, self.params)

    def states(self, features: Mapping[str, BlockFeatures]) -> dict[str, ObjectState | None]:
        """Each seen block's learned state (None: no resting state)."""
        if not hasattr(self.recognizer, "som_"):
            raise VisionError("Perception.states: the recognizer has not learned yet; call learn with still frames")
        return self.recognizer.predict(features)

    # ------------------------------------------------------------------ learning
    def still_features(self, images: Sequence[NDArray[np.uint8]]) -> list[dict[str, BlockFeatures]]:
        """The features of the still frames among ``images`` (consecutive frames of one recording)."""
        features = [self.features(image) for image in images]
        mask = still_frames(features, window=self.window, tolerance_mm=self.still_tolerance_mm,
                            area_tolerance=self.area_tolerance)
        return [features[i] for i in np.flatnonzero(mask)]

    def learn(self, scenes: Sequence[Mapping[str, BlockFeatures]]) -> Perception:
        """Fit the recognizer on the features of still frames (no labels); returns self."""
        frames = [dict(s) for s in scenes if s]
        if not frames:
            raise VisionError("Perception.learn: no still frame shows a block; is the camera blank or frozen?")
        self.recognizer.fit(frames)
        for scene in frames:
            self._note_areas(scene)
        return self

    def learn_frames(self, recordings: Sequence[Sequence[Frame]]) -> Perception:
        """Fit on the still frames of each recording (consecutive camera frames); returns self."""
        images = [[f.image for f in frames if f.image is not None] for frames in recordings]
        return self.learn([f for shots in images for f in self.still_features(shots)])

    @property
    def positions_mm(self) -> dict[str, float]:
        """x (mm) of each named position the recognized states use."""
        if not hasattr(self.recognizer, "locations_mm_"):
            raise VisionError("Perception.positions_mm: the recognizer has not learned yet")
        return dict(self.recognizer.locations_mm_)

    def _note_areas(self, scene: Mapping[str, BlockFeatures]) -> None:
        for name, block in scene.items():
            self._areas.setdefault(name, []).append(block.area_mm2)

    # ------------------------------------------------------------------ the protocol
    def reset(self) -> None:
        """Forget the recent frames (a new recording starts)."""
        self._recent.clear()

    def perceive(self, frame: Frame) -> Percept:
        """What ``frame`` shows, in the light of the frames before it (see the module docstring)."""
        if frame.image is None:
            raise VisionError(f"frame {frame.index} has no image: a camera perception reads camera frames")
        seen = self.features(frame.image)
        self._recent.append(seen)
        still = len(self._recent) == self.window and bool(
            still_frames(list(self._recent), window=self.window, tolerance_mm=self.still_tolerance_mm,
                         area_tolerance=self.area_tolerance)[-1])
        if still and self.incremental and seen and hasattr(self.recognizer, "som_"):
            self.recognizer.partial_fit([seen])
            self.frames_learned_ += 1
        if still:
            self._note_areas(seen)
        visible = {name: self._visible(name, block) for name, block in seen.items()}
        shown = {n: b for n, b in seen.items() if visible[n] >= self.min_visible}
        read = self.states(shown) if shown and hasattr(self.recognizer, "som_") else {}
        states = {n: s for n, s in read.items() if s is not None and s.block == n}  # a unit of another block: unread
        blocks = {name: BlockView(name, states.get(name), block.centroid_mm,
                                  (block.right_mm - block.left_mm, block.top_mm - block.bottom_mm), block.top_mm,
                                  visible[name])
                  for name, block in shown.items()}
        if still:
            self._last_state.update({n: v.state for n, v in blocks.items() if v.state is not None})
        hidden = tuple(sorted(set(self._areas) - set(blocks)))
        for name in hidden:
            last = self._last_state.get(name)
            if last is not None:
                blocks[name] = BlockView(name, ObjectState(name, "?", last.support, last.aligned), visible=0.0)
        return Percept(blocks, hidden, still, frame.time_s, frame.index, source="camera")

    def _visible(self, name: str, block: BlockFeatures) -> float:
        areas = self._areas.get(name)
        if not areas:
            return 1.0
        return float(min(1.0, block.area_mm2 / float(np.median(areas[-200:]))))
