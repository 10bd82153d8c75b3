"""One object that turns camera images into block features and object states.

:class:`Perception` holds the colour models (default: the world's blocks), the calibration
and the segmentation settings; :meth:`Perception.features` reads one image, and, once a
:class:`~.states.ObjectStateRecognizer` has learned from still frames, :meth:`Perception.states`
reads the object states.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from ..states import ObjectState
from .calibration import LinearCalibration, as_calibration
from .errors import VisionError
from .features import BlockFeatures, ColourModel, SegmentationParams, colour_model, extract_features
from .states import ObjectStateRecognizer

__all__ = ["Perception", "default_colours"]


def default_colours() -> list[ColourModel]:
    """One :class:`ColourModel` per block of the world's layout."""
    from ..world.layout import BLOCKS

    return [colour_model(name, spec.rgb) for name, spec in BLOCKS.items()]


class Perception:
    """Camera image -> per-block features -> object states.

    ``calibration``: a :class:`LinearCalibration` or the world camera's calibration;
    ``colours``: the block colours to look for; ``params``: segmentation settings;
    ``recognizer``: the SOM-based state recognizer (fit it with :meth:`learn`).
    """

    def __init__(
        self,
        calibration: object,
        colours: Sequence[ColourModel] | None = None,
        params: SegmentationParams | None = None,
        recognizer: ObjectStateRecognizer | None = None,
    ) -> None:
        self.calibration: LinearCalibration = as_calibration(calibration)
        self.colours = list(colours) if colours is not None else default_colours()
        self.params = params or SegmentationParams()
        self.recognizer = recognizer or ObjectStateRecognizer(
            colours={c.name: c.hue * 2.0 for c in self.colours}, random_state=0
        )

    def features(self, image: NDArray[np.uint8]) -> dict[str, BlockFeatures]:
        """The features of every block seen in ``image`` (RGB uint8, shape (H, W, 3))."""
        return extract_features(image, self.calibration, self.colours, self.params)

    def learn(self, scenes: Sequence[Mapping[str, BlockFeatures]]) -> Perception:
        """Fit the recognizer on the features of still frames (no labels)."""
        self.recognizer.fit(scenes)
        return self

    def states(self, features: Mapping[str, BlockFeatures]) -> dict[str, ObjectState | None]:
        """Each seen block's learned state (None: no resting state)."""
        if not hasattr(self.recognizer, "som_"):
            raise VisionError("Perception.states: the recognizer has not learned yet; call learn with still frames")
        return self.recognizer.predict(features)
