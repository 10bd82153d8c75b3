"""Perception: camera frames to block features, tracks, still frames and object states.

:class:`CameraPerceiver` is the robot's perception front end (the ``Perception`` protocol of
:mod:`petri_imitation.embodiment`): it calibrates itself from the table's ruler and learns the
blocks, the positions and the object states from demonstration frames alone.

:class:`SelfOrganizingMap` (thesis 3.3) maps per-block features to learned object states
without labels; :mod:`.features` segments the frame by colour; :mod:`.tracking` follows
the moving block; :mod:`.stillness` finds the frames where everything rests.
"""

from __future__ import annotations

from .calibrate import calibrate_from_ruler
from .calibration import LinearCalibration, as_calibration
from .discovery import discover_colours
from .errors import VisionError
from .features import BlockFeatures, ColourModel, SegmentationParams, colour_model, extract_features
from .learned_states import StateMap
from .perceiver import CameraPerceiver, StillnessSettings
from .positions import learn_positions
from .som import SelfOrganizingMap
from .stillness import still_frames, still_segments
from .tracking import Track, track_block, track_moving_block

__all__ = [
    "CameraPerceiver",
    "StateMap",
    "StillnessSettings",
    "calibrate_from_ruler",
    "discover_colours",
    "learn_positions",
    "SelfOrganizingMap",
    "BlockFeatures",
    "ColourModel",
    "SegmentationParams",
    "LinearCalibration",
    "Track",
    "VisionError",
    "as_calibration",
    "colour_model",
    "extract_features",
    "still_frames",
    "still_segments",
    "track_block",
    "track_moving_block",
]
