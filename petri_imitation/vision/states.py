"""Object and object-state recognition with a self-organising map, without labels (thesis 5.1).

Each seen block becomes a feature vector of soft indicators (how near its hue is to each
block colour, whether its offset or tilt exceeds the tolerance, whether it stands on the
table, which blocks it rests on, how near it stands to each named position); the SOM
learns these vectors from still frames with no labels. Every unit then *is* a learned
object state: its weight vector, read back, says which block (the colour it is most
near), where (the named position it is most near), on what (table, or the blocks
whose support indicators it carries) and whether it is misaligned (its misalignment
indicators). Perceiving a block is finding its best-matching unit and reading that unit's
state, so equal situations land on the same unit and get the same readable description.

The tolerances match the world's own rules for its true states (the world layer's ``truth`` module:
6 mm off-centre, 5 degrees of tilt).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..states import LOCATIONS, TABLE, ObjectState
from .errors import VisionError
from .features import BlockFeatures
from .som import SelfOrganizingMap

__all__ = ["ObjectStateRecognizer", "feature_vector", "decode_state", "FeatureScales", "UNKNOWN"]

OFFSET_TOLERANCE_MM = 6.0
ANGLE_TOLERANCE_DEG = 5.0
UNKNOWN = "unknown"
"""Description of a unit or block whose state cannot be read (e.g. a block in the air)."""


class FeatureScales:
    """How the SOM's input is built from the measured features.

    Every part of the input is a soft indicator of height ``flag``: how near the block's hue
    is to each block colour (a softmax over squared hue differences, width ``hue_width_deg``),
    whether its offset and its tilt exceed the tolerance (logistic steps of widths
    ``offset_softness_mm`` and ``angle_softness_deg``), whether it stands on the table, which
    blocks it rests on, and how near its centre is to each named position (a softmax over
    squared distances, width ``location_width_mm``). One situation thus gives nearly one point
    and two situations lie at least about ``flag`` apart, so the map gives a situation one unit
    whatever the camera's perturbations.
    """

    def __init__(
        self,
        flag: float = 1.0,
        hue_width_deg: float = 15.0,
        location_width_mm: float = 2.0,
        offset_softness_mm: float = 0.3,
        angle_softness_deg: float = 0.3,
    ) -> None:
        self.flag, self.hue_width_deg, self.location_width_mm = flag, hue_width_deg, location_width_mm
        self.offset_softness_mm, self.angle_softness_deg = offset_softness_mm, angle_softness_deg


def _sigmoid(z: float) -> float:
    return float(0.5 * (1.0 + np.tanh(z / 2.0)))


def _softmax_near(gaps: NDArray[np.float64], width: float) -> NDArray[np.float64]:
    logits = -(gaps**2) / (2.0 * width**2)
    weights = np.exp(logits - logits.max())
    return weights / weights.sum()


def feature_vector(
    block: BlockFeatures,
    colours: Mapping[str, float],
    locations_mm: Mapping[str, float],
    scales: FeatureScales,
    *,
    offset_tolerance_mm: float = OFFSET_TOLERANCE_MM,
    angle_tolerance_deg: float = ANGLE_TOLERANCE_DEG,
) -> NDArray[np.float64]:
    """The SOM input of one block, shape (3 + 2 * len(colours) + len(locations_mm),).

    Layout: [near each colour..., off-centre, tilted, on table, resting on each colour...,
    near each named position...]; ``colours`` maps block name to hue in degrees.
    """
    hues = np.array(list(colours.values()), dtype=float)
    hue_gap = (block.hue_deg - hues + 180.0) % 360.0 - 180.0
    off = _sigmoid((abs(block.offset_mm) - offset_tolerance_mm) / scales.offset_softness_mm)
    tilt = _sigmoid((abs(block.angle_deg) - angle_tolerance_deg) / scales.angle_softness_deg)
    flags = [off, tilt, float(block.on_table)] + [float(name in block.support) for name in colours]
    xs = np.array(list(locations_mm.values()), dtype=float)
    near_colour = _softmax_near(hue_gap, scales.hue_width_deg)
    near_place = _softmax_near(block.x_mm - xs, scales.location_width_mm)
    return scales.flag * np.concatenate([near_colour, np.array(flags, dtype=float), near_place])


def decode_state(
    vector: NDArray[np.float64],
    colours: Mapping[str, float],
    locations_mm: Mapping[str, float],
    scales: FeatureScales,
) -> ObjectState | None:
    """The object state a feature vector (e.g. a SOM unit's weights) stands for; None in the air.

    ``colours`` (block name -> hue) and ``locations_mm`` (named position -> x) in the order
    used by :func:`feature_vector`.
    """
    names = list(colours)
    k = len(names)
    v = np.asarray(vector, dtype=float) / scales.flag
    block = names[int(np.argmax(v[:k]))]
    under = sorted(n for n, flag in zip(names, v[k + 3 : 2 * k + 3], strict=True) if flag > 0.5 and n != block)
    if v[k + 2] > 0.5:
        support = TABLE
    elif under:
        support = "+".join(under)
    else:
        return None
    location = list(locations_mm)[int(np.argmax(v[2 * k + 3 :]))]
    aligned = bool(v[k] <= 0.5 and v[k + 1] <= 0.5)
    return ObjectState(block, location, support, aligned)


def _recruit_units(som: SelfOrganizingMap, X: NDArray[np.float64], distance: float) -> int:
    """Give each situation the map represents worse than ``distance`` a unit of its own; returns how many.

    Like the growth step of a growing SOM, but within the fixed grid: the sample farthest from
    its best unit takes over the unused unit nearest on the grid to that best unit, until every
    sample lies within ``distance`` of a unit or no unused unit is left.
    """
    recruited = 0
    while True:
        gaps = som.transform(X)
        best = np.argmin(gaps, axis=1)
        error = gaps[np.arange(len(X)), best]
        worst = int(np.argmax(error))
        unused = np.setdiff1d(np.arange(len(som.weights_)), best)
        if error[worst] <= distance or len(unused) == 0:
            return recruited
        grid_gap = np.linalg.norm(som.grid_[unused] - som.grid_[best[worst]], axis=1)
        som.weights_[unused[int(np.argmin(grid_gap))]] = X[worst]
        recruited += 1


def _canonical_units(weights: NDArray[np.float64], tolerance: float) -> NDArray[np.intp]:
    """For each unit, the first representative unit whose weights lie within ``tolerance`` of its own.

    Distances are taken to the representatives themselves, never along chains of units, so
    the units that interpolate between two situations cannot merge them.
    """
    canonical = np.arange(len(weights))
    gaps = np.linalg.norm(weights[:, None, :] - weights[None, :, :], axis=2)
    representatives: list[int] = []
    for unit in range(len(weights)):
        near = np.flatnonzero(gaps[unit, representatives] < tolerance) if representatives else np.array([], int)
        if len(near):
            canonical[unit] = representatives[int(near[0])]
        else:
            representatives.append(unit)
    return canonical


class ObjectStateRecognizer:
    """Learn object states from per-block features with a SOM, then read them off new frames.

    Parameters
    ----------
    rows, cols, topology, training, epochs, final_sigma : the map (see :class:`SelfOrganizingMap`);
        a narrow final neighbourhood (0.3 units) lets each used unit settle on one situation.
    colours : block name -> hue in degrees (default: the world's blocks).
    locations_mm : named position -> x in mm (default: the world's layout).
    scales : :class:`FeatureScales` of the map's input.
    offset_tolerance_mm, angle_tolerance_deg : beyond these a learned state is misaligned.
    recruit_distance : after training, a sample farther than this (in ``flag`` units) from
        every unit takes over an unused unit, so rare situations are not absorbed by frequent
        neighbours.
    merge_tolerance : units whose weights lie closer than this (in ``flag`` units) are one
        learned state. A frequent situation draws many units (the map's magnification), which
        end with the same weights; they answer with the first of them, so one situation gets
        one unit.
    random_state : seed of the map.

    Attributes
    ----------
    som_ : the fitted :class:`SelfOrganizingMap`.
    unit_states_ : list, one :class:`ObjectState` (or None: not a resting state) per unit.
    canonical_units_ : shape (units,), the unit that answers for each unit (see ``merge_tolerance``).
    n_recruited_ : how many units were handed to poorly represented situations.
    """

    def __init__(
        self,
        rows: int = 20,
        cols: int = 20,
        topology: str = "hexagonal",
        *,
        training: str = "batch",
        epochs: int = 30,
        final_sigma: float = 0.3,
        colours: Mapping[str, float] | None = None,
        locations_mm: Mapping[str, float] | None = None,
        scales: FeatureScales | None = None,
        offset_tolerance_mm: float = OFFSET_TOLERANCE_MM,
        angle_tolerance_deg: float = ANGLE_TOLERANCE_DEG,
        merge_tolerance: float = 0.3,
        recruit_distance: float = 0.5,
        random_state: Any = None,
    ) -> None:
        self.rows, self.cols, self.topology = rows, cols, topology
        self.training, self.epochs, self.final_sigma = training, epochs, final_sigma
        self.colours, self.locations_mm, self.scales = colours, locations_mm, scales
        self.offset_tolerance_mm, self.angle_tolerance_deg = offset_tolerance_mm, angle_tolerance_deg
        self.merge_tolerance = merge_tolerance
        self.recruit_distance = recruit_distance
        self.random_state = random_state

    def fit(self, scenes: Sequence[Mapping[str, BlockFeatures]]) -> ObjectStateRecognizer:
        """Learn from the blocks of still frames (one mapping block -> features per frame); no labels.

        After the map is trained, situations it represents poorly get unused units of their
        own (see :func:`_recruit_units`).
        """
        self._resolve()
        X = self._matrix(scenes, "fit")
        som = SelfOrganizingMap(
            self.rows,
            self.cols,
            self.topology,
            training=self.training,
            epochs=self.epochs,
            final_sigma=self.final_sigma,
            random_state=self.random_state,
        ).fit(X)
        self.n_recruited_ = _recruit_units(som, X, self.recruit_distance * self.scales_.flag)
        self.som_ = som
        self._read_units()
        return self

    def partial_fit(self, scenes: Sequence[Mapping[str, BlockFeatures]]) -> ObjectStateRecognizer:
        """Keep learning from more frames: an online SOM pass, then a unit for each new situation.

        A situation farther than ``recruit_distance`` from every unit (never seen before) takes
        over an unused unit at once, so the map recognises it from the next frame on.
        """
        if not hasattr(self, "som_"):
            return self.fit(scenes)
        X = self._matrix(scenes, "partial_fit")
        self.som_.partial_fit(X)
        self.n_recruited_ += _recruit_units(self.som_, X, self.recruit_distance * self.scales_.flag)
        self._read_units()
        return self

    def units(self, scene: Mapping[str, BlockFeatures]) -> dict[str, int]:
        """Each seen block's best-matching unit index."""
        self._check_fitted()
        if not scene:
            return {}
        names = sorted(scene)
        X = np.array([self.input_vector(scene[n]) for n in names])
        return {n: int(self.canonical_units_[u]) for n, u in zip(names, self.som_.predict(X), strict=True)}

    def predict(self, scene: Mapping[str, BlockFeatures]) -> dict[str, ObjectState | None]:
        """Each seen block's learned state (its unit's), None for a unit that is no resting state."""
        return {name: self.unit_states_[unit] for name, unit in self.units(scene).items()}

    def describe_unit(self, unit: int) -> str:
        """The readable meaning of a unit's learned state."""
        self._check_fitted()
        state = self.unit_states_[unit]
        return state.describe() if state is not None else UNKNOWN

    # ------------------------------------------------------------------ internals
    def _resolve(self) -> None:
        from ..world.layout import BLOCKS, LOCATION_X_MM
        from .features import colour_model

        if self.colours is None:
            self.colours_ = {name: colour_model(name, spec.rgb).hue * 2.0 for name, spec in BLOCKS.items()}
        else:
            self.colours_ = dict(self.colours)
        self.locations_mm_ = dict(self.locations_mm) if self.locations_mm is not None else dict(LOCATION_X_MM)
        unknown = set(self.locations_mm_) - set(LOCATIONS)
        if unknown:
            raise VisionError(f"locations {sorted(unknown)} are not named positions ({', '.join(LOCATIONS)})")
        self.colour_names_ = list(self.colours_)
        self.scales_ = self.scales if self.scales is not None else FeatureScales()

    def _matrix(self, scenes: Sequence[Mapping[str, BlockFeatures]], where: str) -> NDArray[np.float64]:
        rows = [self.input_vector(f) for scene in scenes for f in scene.values()]
        if not rows:
            raise VisionError(f"ObjectStateRecognizer.{where}: the frames show no blocks to learn from")
        return np.array(rows)

    def input_vector(self, block: BlockFeatures) -> NDArray[np.float64]:
        """The map's input for one block (see :func:`feature_vector`), with this recognizer's settings."""
        return feature_vector(
            block,
            self.colours_,
            self.locations_mm_,
            self.scales_,
            offset_tolerance_mm=self.offset_tolerance_mm,
            angle_tolerance_deg=self.angle_tolerance_deg,
        )

    def _read_units(self) -> None:
        weights = self.som_.weights_
        self.canonical_units_ = _canonical_units(weights, self.merge_tolerance * self.scales_.flag)
        self.unit_states_ = [decode_state(w, self.colours_, self.locations_mm_, self.scales_) for w in weights]

    def _check_fitted(self) -> None:
        if not hasattr(self, "som_"):
            raise VisionError("ObjectStateRecognizer: not fitted yet; call fit with still frames first")
