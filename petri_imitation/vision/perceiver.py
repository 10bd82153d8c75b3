"""The robot's perception front end: camera frames in, percepts out, everything learned from the frames.

:class:`CameraPerceiver` implements :class:`petri_imitation.embodiment.protocols.Perception`.
It knows no block, colour, position or state in advance; it learns them, without labels,
from the frames of demonstrations (:meth:`CameraPerceiver.fit`):

1. **calibration** (:meth:`~CameraPerceiver.calibrate`, :mod:`.calibrate`): pixels <-> mm
   from the table's edge and the ruler marks on its front;
2. **blocks** (:mod:`.discovery`): the hues that block-sized, strongly coloured regions share,
   named by a colour vocabulary;
3. **measuring** each frame (:func:`.features.extract_features`): per block its centre,
   edges, area, tilt, hue, and what it rests on (the table, or the blocks whose top its
   bottom meets) with its offset from their centre;
4. **stillness** (:class:`StillnessSettings`): a frame is still when over the last
   ``window`` frames the same blocks are seen, no block's centre moved more than
   ``tolerance_mm`` (2 mm) nor its area changed by more than ``area_tolerance`` (15%: a dark,
   noisy frame shrinks a block's mask by up to 8%), and the flattened, blurred grey image,
   shrunk by ``downscale``, changed by more than ``motion_level`` grey levels in at most
   ``motion_cells`` cells between consecutive frames (a moving hand breaks it);
5. **positions** (:mod:`.positions`): where blocks rest in still frames;
6. **object states** (:mod:`.learned_states`): a self-organising map of continuous features
   of the resting blocks of still frames.

:meth:`~CameraPerceiver.perceive` then reads each frame: a block not seen, or seen with less
than ``hidden_below`` of its usual area, is *hidden* (not in ``blocks``); a block seen with less
than ``readable_above`` of it, or not resting on anything (e.g. held in the air), has state
None. In still frames the perceiver goes on learning (``learn_online``): a resting block in a
situation never seen gets a unit of its own, and a block resting farther than the position
radius from every position makes a new position (thesis 5.1).

The perceiver never reads the simulator: only pixels.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np
from numpy.typing import NDArray

from ..embodiment.protocols import BlockView, Frame, Percept
from ..states import ObjectState
from ..world.camera import RulerMarks
from .calibrate import CalibrationSettings, calibrate_from_ruler
from .calibration import LinearCalibration
from .discovery import DiscoverySettings, discover_colours
from .errors import VisionError
from .faces import EndFaces, FaceModel, FaceSample, end_faces, learn_face_model, turn_from_end_faces
from .features import (
    BlockFeatures,
    ColourModel,
    SegmentationParams,
    block_masks,
    extract_features,
    flattened,
    normalise_illumination,
)
from .learned_states import StateMap, StateScales, is_resting, state_vector, support_of
from .positions import PositionSettings, add_position, learn_positions, nearest_position
from .stillness import still_frames

__all__ = ["CameraPerceiver", "StillnessSettings", "Observation"]

Image = NDArray[np.uint8]


@dataclass(frozen=True)
class StillnessSettings:
    """When a frame counts as still (see the module docstring)."""

    window: int = 3
    tolerance_mm: float = 2.0
    area_tolerance: float = 0.15
    motion_level: float = 45.0
    motion_cells: int = 2
    downscale: int = 4


@dataclass(frozen=True)
class Observation:
    """What one image shows: ``features`` per seen block; ``motion``: the shrunk, flattened grey image."""

    features: Mapping[str, BlockFeatures]
    motion: NDArray[np.int16] = field(repr=False)


def _as_image(item: object) -> Image:
    image = getattr(item, "image", item)
    if image is None:
        raise VisionError("CameraPerceiver needs camera frames; this frame has no image (a symbolic world?)")
    if not isinstance(image, np.ndarray) or image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise VisionError(f"a camera image must be RGB uint8 of shape (H, W, 3), got {getattr(image, 'shape', None)}")
    return image


class CameraPerceiver:
    """Camera frames to percepts, learned from demonstrations without labels (see the module docstring).

    Parameters: ``ruler``, the known pattern on the table's front; the settings of each step;
    ``som_rows`` x ``som_cols`` units and ``som_epochs``; ``novelty`` (scaled feature units);
    ``offset_tolerance_mm`` and ``angle_tolerance_deg`` for misalignment; ``hidden_below`` and
    ``readable_above`` (fractions of a block's usual area); ``learn_online``;
    ``max_discovery_frames`` (frames, evenly spread, used to find the colours); ``random_state``.

    Learned attributes: ``calibration_`` (:class:`LinearCalibration`), ``colours_`` (one
    :class:`ColourModel` per block), ``blocks_`` (names), ``hues_`` (name -> hue in degrees),
    ``positions_`` (name -> x in mm, left to right), ``usual_area_mm2_`` and ``usual_size_mm_``
    (per block), ``states_`` (:class:`StateMap`), ``n_frames_`` and ``n_still_`` (frames fitted
    on, and how many were still), ``n_samples_`` (resting blocks the map learned from).
    """

    def __init__(
        self,
        *,
        ruler: RulerMarks | None = None,
        calibration_settings: CalibrationSettings | None = None,
        discovery: DiscoverySettings | None = None,
        segmentation: SegmentationParams | None = None,
        stillness: StillnessSettings | None = None,
        positions: PositionSettings | None = None,
        scales: StateScales | None = None,
        som_rows: int = 8,
        som_cols: int = 8,
        som_epochs: int = 20,
        novelty: float = 2.5,
        offset_tolerance_mm: float = 6.0,
        angle_tolerance_deg: float = 5.0,
        hidden_below: float = 0.5,
        readable_above: float = 0.85,
        learn_online: bool = True,
        max_discovery_frames: int = 40,
        random_state: int = 0,
        read_turn: bool = False,
    ) -> None:
        self.ruler = ruler
        self.calibration_settings = calibration_settings
        self.discovery = discovery
        self.segmentation = segmentation
        self.stillness = stillness
        self.positions = positions
        self.scales = scales
        self.som_rows = som_rows
        self.som_cols = som_cols
        self.som_epochs = som_epochs
        self.novelty = novelty
        self.offset_tolerance_mm = offset_tolerance_mm
        self.angle_tolerance_deg = angle_tolerance_deg
        self.hidden_below = hidden_below
        self.readable_above = readable_above
        self.learn_online = learn_online
        self.max_discovery_frames = max_discovery_frames
        self.random_state = random_state
        self.read_turn = read_turn
        self._history: deque[Observation] = deque()
        self._flat: Image | None = None
        self._masks: dict[str, NDArray[np.uint8]] | None = None
        self._linear: NDArray[np.float32] | None = None

    # ---- settings with defaults ----------------------------------------------------------

    @property
    def _still_settings(self) -> StillnessSettings:
        return self.stillness or StillnessSettings()

    @property
    def _position_settings(self) -> PositionSettings:
        return self.positions or PositionSettings()

    @property
    def _segmentation(self) -> SegmentationParams:
        return self.segmentation or SegmentationParams(normalise=False)

    # ---- learning ------------------------------------------------------------------------

    def calibrate(self, image: Image) -> CameraPerceiver:
        """Make ``calibration_`` from one image (or a Frame) of the table and its ruler."""
        self.calibration_: LinearCalibration = calibrate_from_ruler(
            _as_image(image), self.ruler or RulerMarks(), self.calibration_settings or CalibrationSettings()
        )
        return self

    def fit(self, images: Sequence[Image] | Sequence[Frame]) -> CameraPerceiver:
        """Learn blocks, positions and object states from demonstration frames, in order (no labels).

        ``images``: RGB images or :class:`Frame` s; several demonstrations may follow each other
        (the jump between them is not still). Calibrates first unless :meth:`calibrate` ran.
        """
        frames = [_as_image(item) for item in images]
        if not frames:
            raise VisionError("CameraPerceiver.fit needs at least one frame")
        if not hasattr(self, "calibration_"):
            try:
                self.calibrate(np.median(np.stack(frames[:5]), axis=0).astype(np.uint8))
            except VisionError as exc:
                raise VisionError(f"the robot cannot calibrate its camera from the first frames ({exc}): is the "
                                  "camera blank or covered?") from None
        flat = [normalise_illumination(image) for image in frames]
        self._discover(flat)
        observations = [self._measure(image) for image in flat]
        still = self._still_flags(observations)
        self._learn_sizes(observations, still)
        samples = self._samples(observations, still)
        if not samples:
            raise VisionError(
                f"CameraPerceiver.fit: no block is seen resting in a still frame in {len(frames)} frames; "
                "nothing to learn object states from"
            )
        xs = [obs.features[name].x_mm for obs, name in samples]
        self.positions_ = learn_positions(xs, self._position_settings)
        vectors = np.array([state_vector(obs.features[name], obs.features, self._scales) for obs, name in samples])
        supports = [support_of(obs.features[name]) for obs, name in samples]
        self.states_ = StateMap(
            self.som_rows,
            self.som_cols,
            epochs=self.som_epochs,
            novelty=self.novelty,
            scales=self._scales,
            offset_tolerance_mm=self.offset_tolerance_mm,
            angle_tolerance_deg=self.angle_tolerance_deg,
            random_state=self.random_state,
        ).fit(vectors, supports)
        self.n_frames_, self.n_still_, self.n_samples_ = len(frames), int(np.sum(still)), len(samples)
        self.reset()
        return self

    def learn_frames(self, recordings: Sequence[Sequence[Frame]]) -> CameraPerceiver:
        """:meth:`fit` on the frames of several demonstrations, one after the other; returns self."""
        return self.fit([frame for frames in recordings for frame in frames])

    @property
    def positions_mm(self) -> dict[str, float]:
        """x (mm) of each named position the perceived states use (:attr:`positions_`)."""
        self._check_fitted("positions_mm")
        return dict(self.positions_)

    @property
    def _scales(self) -> StateScales:
        return self.scales or StateScales()

    def _discover(self, flat: Sequence[Image]) -> None:
        settings = self.discovery or DiscoverySettings()
        picks = np.unique(np.linspace(0, len(flat) - 1, min(len(flat), self.max_discovery_frames)).round().astype(int))
        hsv = [self._hsv(flat[k]) for k in picks]
        colours = discover_colours(hsv, self.calibration_, settings)
        if not colours:
            raise VisionError(f"CameraPerceiver.fit: no coloured block found in {len(flat)} frames")
        self.colours_: list[ColourModel] = colours
        self.blocks_ = tuple(c.name for c in colours)
        self.hues_ = {c.name: c.hue * 2.0 for c in colours}

    def _hsv(self, flat: Image) -> Image:
        median = self._segmentation.median_px
        image = cv2.medianBlur(flat, median) if median > 1 else flat
        return np.asarray(cv2.cvtColor(image, cv2.COLOR_RGB2HSV), dtype=np.uint8)

    def _learn_sizes(self, observations: Sequence[Observation], still: NDArray[np.bool_]) -> None:
        areas: dict[str, list[float]] = {name: [] for name in self.blocks_}
        sizes: dict[str, list[tuple[float, float]]] = {name: [] for name in self.blocks_}
        for obs, calm in zip(observations, still, strict=True):
            for name, block in obs.features.items():
                if calm and is_resting(block):
                    areas[name].append(block.area_mm2)
                    sizes[name].append((block.right_mm - block.left_mm, block.top_mm - block.bottom_mm))
        fallback = [(name, obs.features[name]) for obs in observations for name in obs.features]
        self.usual_area_mm2_: dict[str, float] = {}
        self.usual_size_mm_: dict[str, tuple[float, float]] = {}
        for name in self.blocks_:
            if not areas[name]:  # never seen resting in a still frame: its largest sighting
                seen = [b for n, b in fallback if n == name]
                areas[name] = [max(b.area_mm2 for b in seen)] if seen else [1.0]
                sizes[name] = [(1.0, 1.0)]
            self.usual_area_mm2_[name] = float(np.median(areas[name]))
            w, h = np.median(np.array(sizes[name]), axis=0)
            self.usual_size_mm_[name] = (float(w), float(h))

    def _samples(self, observations: Sequence[Observation], still: NDArray[np.bool_]) -> list[tuple[Observation, str]]:
        return [
            (obs, name)
            for obs, calm in zip(observations, still, strict=True)
            if calm
            for name, block in obs.features.items()
            if is_resting(block) and self._visible(name, block) >= self.readable_above
        ]

    # ---- measuring -----------------------------------------------------------------------

    def _measure(self, flat: Image) -> Observation:
        features = extract_features(flat, self.calibration_, self.colours_, self._segmentation)
        k = self._still_settings.downscale
        h, w = flat.shape[:2]
        grey = cv2.GaussianBlur(cv2.cvtColor(flat, cv2.COLOR_RGB2GRAY), (5, 5), 0)
        small = cv2.resize(grey, (max(1, w // k), max(1, h // k)), interpolation=cv2.INTER_AREA)
        return Observation(features, np.asarray(small, dtype=np.int16))

    def observe(self, image: Image) -> Observation:
        """What one image (or Frame) shows: the features of every known block seen, and its motion image."""
        self._check_fitted("observe")
        self._linear = flattened(_as_image(image))
        self._flat = np.clip(self._linear, 0, 255).astype(np.uint8)  # normalise_illumination's image
        self._masks = None
        return self._measure(self._flat)

    def _quiet(self, window: Sequence[Observation]) -> bool:
        """Nothing moved over ``window``: the image (``motion``) and the blocks (:func:`.stillness.still_frames`)."""
        settings = self._still_settings
        for before, after in zip(window[:-1], window[1:], strict=True):
            if before.motion.shape != after.motion.shape:
                return False
            if int((np.abs(after.motion - before.motion) > settings.motion_level).sum()) > settings.motion_cells:
                return False
        if not any(obs.features for obs in window):
            return True  # nothing seen, nothing moved (a blank camera)
        blocks = [obs.features for obs in window]
        flags = still_frames(
            blocks, window=len(window), tolerance_mm=settings.tolerance_mm, area_tolerance=settings.area_tolerance
        )
        return bool(flags[-1])

    def _still_flags(self, observations: Sequence[Observation]) -> NDArray[np.bool_]:
        window = self._still_settings.window
        if window < 2:
            raise VisionError(f"StillnessSettings.window must be at least 2 frames, got {window}")
        flags = np.zeros(len(observations), dtype=bool)
        for end in range(window - 1, len(observations)):
            flags[end] = self._quiet(observations[end - window + 1 : end + 1])
        return flags

    def _visible(self, name: str, block: BlockFeatures) -> float:
        return float(min(1.0, block.area_mm2 / max(self.usual_area_mm2_.get(name, 1.0), 1e-9)))

    # ---- perceiving ----------------------------------------------------------------------

    def reset(self) -> CameraPerceiver:
        """Forget the frames seen so far (stillness starts afresh, e.g. for a new episode)."""
        self._history = deque(maxlen=self._still_settings.window)
        return self

    def _check_fitted(self, where: str) -> None:
        if not hasattr(self, "states_"):
            raise VisionError(
                f"CameraPerceiver.{where}: the perceiver has not learned yet; call fit with demonstration frames"
            )

    def perceive(self, frame: Frame) -> Percept:
        """What ``frame`` shows, in the light of the frames before it (see the module docstring)."""
        self._check_fitted("perceive")
        observation = self.observe(_as_image(frame))
        if self._history.maxlen != self._still_settings.window:
            self.reset()
        self._history.append(observation)
        window = list(self._history)
        still = len(window) == self._still_settings.window and self._quiet(window)
        views: dict[str, BlockView] = {}
        hidden = []
        self._units: dict[str, int] = {}
        for name in self.blocks_:
            block = observation.features.get(name)
            visible = self._visible(name, block) if block is not None else 0.0
            if block is None or visible < self.hidden_below:
                hidden.append(name)
                continue
            state = self._state(name, block, observation.features, visible, still)
            turn = self._turn(name, block) if self.read_turn and state is not None else None
            if turn is not None and abs(turn) > self.angle_tolerance_deg and state is not None:
                state = ObjectState(state.block, state.location, state.support, aligned=False)
            views[name] = BlockView(
                name,
                state,
                (block.x_mm, block.y_mm),
                self._size(name, block),
                block.top_mm,
                visible,
                float(block.angle_deg),
                turn,
            )
        return Percept(
            views, tuple(hidden), still, float(getattr(frame, "time_s", 0.0)), int(getattr(frame, "index", 0))
        )

    @property
    def last_units(self) -> dict[str, int]:
        """The SOM unit (index into ``states_.som_``) each block of the last percept was read as
        (blocks hidden or unreadable are left out)."""
        return dict(getattr(self, "_units", {}))

    def _state(
        self, name: str, block: BlockFeatures, frame: Mapping[str, BlockFeatures], visible: float, still: bool
    ) -> ObjectState | None:
        if not is_resting(block) or visible < self.readable_above:
            return None
        vector = state_vector(block, frame, self._scales)
        settings = self._position_settings
        if still and self.learn_online and nearest_position(self.positions_, block.x_mm, settings) is None:
            self.positions_ = add_position(self.positions_, block.x_mm, settings)
        location = nearest_position(self.positions_, block.x_mm, settings) or "?"
        seen = ObjectState(block.block, location, support_of(block))
        if still and self.learn_online:
            unit: int | None = self.states_.learn(vector, seen, self.hues_, self.positions_)
        else:
            unit = self.states_.read(vector, seen, self.hues_, self.positions_)
        if unit is None:
            return None
        self._units[name] = int(unit)
        return self.states_.state_of(unit, self.hues_, self.positions_, settings)

    def learn_turn(self, frames: Sequence[Image] | Sequence[Frame], every: int = 3) -> CameraPerceiver:
        """Switch the 3D-specific step on (``read_turn``) and learn what it needs (``face_model_``,
        :class:`~.faces.FaceModel`) from ``frames`` (demonstrations, in which the person sets blocks down square):
        how much darker an end face is lit than a front face, and where the camera stands, from the slivers of end
        face that square blocks off the camera's axis show (:func:`~.faces.learn_face_model`), over the resting
        blocks of every ``every``-th still frame. Learns nothing else; VisionError when the frames do not show it."""
        self._check_fitted("learn_turn")
        images = [_as_image(item) for item in frames]
        observations = [self.observe(image) for image in images]
        still = self._still_flags(observations)
        samples = []
        for k in range(0, len(images), max(1, int(every))):
            if not still[k]:
                continue
            self.observe(images[k])
            for name, block in observations[k].features.items():
                if name not in self.usual_size_mm_ or not is_resting(block) or \
                        self._visible(name, block) < self.readable_above or abs(block.angle_deg) > 1.0:
                    continue
                faces = self._end_faces(name)
                if faces is not None:
                    samples.append(FaceSample(name, faces, block.left_mm, block.right_mm,
                                              self.usual_size_mm_[name][1], self.calibration_.mm_per_px_x))
        self.face_model_: FaceModel = learn_face_model(samples)
        self.read_turn = True
        self._flat = None
        return self

    def _end_faces(self, name: str) -> EndFaces | None:
        """:func:`~.faces.end_faces` of block ``name`` in the last image observed."""
        assert self._flat is not None
        if self._masks is None:
            self._masks = block_masks(self._flat, self.colours_, self._segmentation)
        others = np.zeros_like(self._masks[name])
        for other, mask in self._masks.items():
            if other != name:
                others |= mask
        return end_faces(self._linear if self._linear is not None else self._flat, self._masks[name], others)

    def _turn(self, name: str, block: BlockFeatures) -> float | None:
        """The 3D-specific step (``read_turn``, :mod:`.faces`): the block's turn about the vertical, degrees; None when
        it is tilted in the camera's plane (the faces' step is then not a turn's) or its end faces cannot be read."""
        if self._flat is None or abs(block.angle_deg) > self.angle_tolerance_deg:
            return None
        if not hasattr(self, "face_model_"):
            raise VisionError("CameraPerceiver: read_turn needs what learn_turn learns from demonstration frames")
        faces = self._end_faces(name)
        if faces is None:
            return None
        turn = turn_from_end_faces(faces, left_mm=block.left_mm, right_mm=block.right_mm,
                                   mm_per_px=self.calibration_.mm_per_px_x, depth_mm=self.usual_size_mm_[name][1],
                                   model=self.face_model_)
        return round(turn, 1)

    def _size(self, name: str, block: BlockFeatures) -> tuple[float, float]:
        """(width, height) in mm as if upright: the bounding box turned back by the tilt."""
        width, height = block.right_mm - block.left_mm, block.top_mm - block.bottom_mm
        angle = np.deg2rad(block.angle_deg)
        c, s = abs(np.cos(angle)), abs(np.sin(angle))
        det = c * c - s * s
        if det < 0.5:
            return self.usual_size_mm_[name]
        return (float((width * c - height * s) / det), float((height * c - width * s) / det))
