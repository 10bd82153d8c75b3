"""Object states learned by a self-organising map from continuous features of resting blocks.

Each block seen resting in a still frame is one sample of eight continuous features, all
measured in the frame (:func:`state_vector`), each divided by its scale in
:class:`StateScales` so that one unit of feature space is a just-noticeable difference:

- the block's hue, as ``(cos, sin)`` of its pixels' mean hue (scale ``hue_deg``);
- the hue of what it rests on: the mean ``(cos, sin)`` of its supports' hues, ``(0, 0)`` on
  the table (same scale);
- its centre's x (``x_mm``) and its bottom edge's height (``height_mm``);
- its offset from the centre of its supports (``offset_mm``; 0 on the table) and its tilt
  (``tilt_deg``).

No category is given in advance: the map (:class:`~.som.SelfOrganizingMap`) learns the units
from the samples alone. Each unit then reads back as an
:class:`~petri_imitation.states.ObjectState` (:meth:`StateMap.state_of`):

- ``block``: the learned colour whose hue is nearest the unit's hue;
- ``location``: the learned position nearest the unit's x (``"?"`` when none is near);
- ``support``: what the samples the unit won rest on, as seen (the majority);
- ``aligned``: the unit's offset within ``offset_tolerance_mm`` (6 mm) and tilt within
  ``angle_tolerance_deg`` (5 degrees), the world's own rules for a misaligned block.

A sample is read as the state of its best-matching unit among the units that read back its
block, the position nearest its centre and its support as seen in the frame (so a unit never
contradicts what is seen; alignment is the unit's). When even that unit lies farther than
``novelty`` (in scaled units) the sample is a situation never seen; :meth:`StateMap.learn`
then gives it a unit of its own (a unit that won no sample, or else the least-used unit whose
state another unit also reads), and every sample learned moves the map on by
:meth:`~.som.SelfOrganizingMap.partial_fit`.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..states import TABLE, ObjectState
from .errors import VisionError
from .features import BlockFeatures
from .positions import PositionSettings, nearest_position
from .som import SelfOrganizingMap

__all__ = ["StateScales", "StateMap", "state_vector", "support_of", "is_resting"]

N_FEATURES = 8


@dataclass(frozen=True)
class StateScales:
    """The size of one unit of each feature (see the module docstring)."""

    hue_deg: float = 10.0
    x_mm: float = 2.5
    height_mm: float = 5.0
    offset_mm: float = 1.5
    tilt_deg: float = 1.5


def is_resting(block: BlockFeatures) -> bool:
    """True when the block is seen standing on the table or on other blocks."""
    return block.on_table or bool(block.support)


def support_of(block: BlockFeatures) -> str:
    """The block's support as seen: ``"table"`` or its supports' names joined by ``+``."""
    return TABLE if block.on_table or not block.support else "+".join(sorted(block.support))


def _hue_vector(hue_deg: float) -> NDArray[np.float64]:
    angle = np.deg2rad(hue_deg)
    return np.array([np.cos(angle), np.sin(angle)])


def state_vector(block: BlockFeatures, frame: Mapping[str, BlockFeatures], scales: StateScales) -> NDArray[np.float64]:
    """Shape (8,): the scaled features of a resting ``block`` seen with the other blocks of ``frame``."""
    hue_unit = 180.0 / np.pi / scales.hue_deg
    under = [frame[name].hue_deg for name in block.support if name in frame] if not block.on_table else []
    support = np.mean([_hue_vector(h) for h in under], axis=0) if under else np.zeros(2)
    return np.concatenate(
        [
            _hue_vector(block.hue_deg) * hue_unit,
            support * hue_unit,
            [
                block.x_mm / scales.x_mm,
                block.bottom_mm / scales.height_mm,
                block.offset_mm / scales.offset_mm,
                block.angle_deg / scales.tilt_deg,
            ],
        ]
    )


def _som(rows: int, cols: int, epochs: int, random_state: int) -> tuple[SelfOrganizingMap, dict[str, int]]:
    """A map (every hyperparameter in ``__init__``, scikit-learn style), and the keyword arguments of its ``fit``."""
    return SelfOrganizingMap(rows=rows, cols=cols, epochs=epochs, random_state=random_state), {}


class StateMap:
    """Object states as the units of a self-organising map (see the module docstring).

    ``rows`` x ``cols`` units; ``epochs`` of batch training; ``novelty``: the distance (scaled
    units) beyond which a sample is a new situation.

    Attributes (after :meth:`fit`): ``som_``, the map; ``supports_``, per unit a Counter of
    the supports of the samples it won; ``n_won_``, shape (units,), how many samples each won;
    ``n_new_units_``, units given to new situations since the fit.
    """

    def __init__(
        self,
        rows: int = 8,
        cols: int = 8,
        *,
        epochs: int = 20,
        novelty: float = 2.5,
        scales: StateScales | None = None,
        offset_tolerance_mm: float = 6.0,
        angle_tolerance_deg: float = 5.0,
        random_state: int = 0,
    ) -> None:
        self.rows = rows
        self.cols = cols
        self.epochs = epochs
        self.novelty = novelty
        self.scales = scales or StateScales()
        self.offset_tolerance_mm = offset_tolerance_mm
        self.angle_tolerance_deg = angle_tolerance_deg
        self.random_state = random_state

    def fit(self, X: NDArray[np.float64], supports: list[str]) -> StateMap:
        """Learn from samples ``X`` (shape (N, 8), from :func:`state_vector`) and the support each was seen on."""
        data = np.asarray(X, dtype=float)
        if data.ndim != 2 or data.shape[1] != N_FEATURES or len(data) == 0 or len(supports) != len(data):
            raise VisionError(
                f"StateMap.fit needs samples of shape (N, {N_FEATURES}) with N >= 1 and one support each, "
                f"got {data.shape} and {len(supports)} supports"
            )
        som, fit_options = _som(self.rows, self.cols, self.epochs, self.random_state)
        self.som_ = som.fit(data, **fit_options)
        winners = self.som_.predict(data)
        units = self.rows * self.cols
        self.supports_: list[Counter[str]] = [Counter() for _ in range(units)]
        for unit, support in zip(winners, supports, strict=True):
            self.supports_[int(unit)][support] += 1
        self.n_won_ = np.bincount(winners, minlength=units)
        self.n_new_units_ = 0
        return self

    # ---- reading units ---------------------------------------------------------------

    def unit_support(self, unit: int) -> str | None:
        """What the samples ``unit`` won rest on (the majority), or None for a unit that won none."""
        counts = self.supports_[unit]
        return counts.most_common(1)[0][0] if counts else None

    def unit_block(self, unit: int, colours: Mapping[str, float]) -> str:
        """The colour (name -> hue in degrees) nearest the unit's hue."""
        weights = self.som_.weights_[unit]
        hue = float(np.rad2deg(np.arctan2(weights[1], weights[0])))
        return min(colours, key=lambda name: abs((colours[name] - hue + 180.0) % 360.0 - 180.0))

    def state_of(
        self,
        unit: int,
        colours: Mapping[str, float],
        positions: Mapping[str, float],
        settings: PositionSettings | None = None,
    ) -> ObjectState | None:
        """The object state ``unit`` reads back as (None for a unit that won no sample)."""
        support = self.unit_support(unit)
        if support is None:
            return None
        weights = self.som_.weights_[unit]
        x_mm = float(weights[4] * self.scales.x_mm)
        offset = float(weights[6] * self.scales.offset_mm)
        tilt = float(weights[7] * self.scales.tilt_deg)
        aligned = abs(offset) <= self.offset_tolerance_mm and abs(tilt) <= self.angle_tolerance_deg
        location = nearest_position(positions, x_mm, settings or PositionSettings()) or "?"
        return ObjectState(self.unit_block(unit, colours), location, support, aligned)

    # ---- reading and learning samples --------------------------------------------------

    def best_unit(
        self,
        vector: NDArray[np.float64],
        seen: ObjectState,
        colours: Mapping[str, float],
        positions: Mapping[str, float],
    ) -> tuple[int | None, float]:
        """The nearest unit that reads as ``seen``'s block, location and support (any alignment),
        and its distance (None, inf when there is none)."""
        distances = np.linalg.norm(self.som_.weights_ - vector[None], axis=1)
        for unit in np.argsort(distances):
            state = self.state_of(int(unit), colours, positions)
            if state is not None and (state.block, state.location, state.support) == (
                seen.block,
                seen.location,
                seen.support,
            ):
                return int(unit), float(distances[unit])
        return None, float("inf")

    def read(
        self,
        vector: NDArray[np.float64],
        seen: ObjectState,
        colours: Mapping[str, float],
        positions: Mapping[str, float],
    ) -> int | None:
        """The unit a sample reads as, or None when it is a situation never seen (beyond ``novelty``).

        ``seen``: the block, the position nearest its centre and its support, as measured in
        the frame; only a unit that reads back the same can stand for the sample.
        """
        unit, distance = self.best_unit(vector, seen, colours, positions)
        return unit if unit is not None and distance <= self.novelty else None

    def learn(
        self,
        vector: NDArray[np.float64],
        seen: ObjectState,
        colours: Mapping[str, float],
        positions: Mapping[str, float],
    ) -> int:
        """Learn one sample seen in a still frame; returns its unit (a new one for a new situation)."""
        unit = self.read(vector, seen, colours, positions)
        if unit is None:
            unit = self._spare_unit(colours, positions)
            self.som_.weights_[unit] = vector
            self.supports_[unit] = Counter()
            self.n_won_[unit] = 0
            self.n_new_units_ += 1
        else:
            self.som_.partial_fit(vector[None])
        self.supports_[unit][seen.support] += 1
        self.n_won_[unit] += 1
        return unit

    def _spare_unit(self, colours: Mapping[str, float], positions: Mapping[str, float]) -> int:
        """A unit that won nothing, or else the least-used unit whose state another unit reads too."""
        free = np.flatnonzero(self.n_won_ == 0)
        if len(free):
            return int(free[0])
        states = [self.state_of(u, colours, positions) for u in range(len(self.n_won_))]
        shared = Counter(states)
        redundant = [u for u, s in enumerate(states) if shared[s] > 1]
        pool = redundant or list(range(len(states)))
        return min(pool, key=lambda u: int(self.n_won_[u]))
