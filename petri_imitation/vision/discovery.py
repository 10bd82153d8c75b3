"""Which blocks there are: coloured regions that stand out, found in the frames, named by their hue.

No list of expected colours: a block is a hue that many strongly coloured pixels share.

1. Each frame is flattened (:func:`.features.normalise_illumination`: the wall, the table,
   a colour cast and a brightness gradient become neutral grey) and median-filtered.
2. Its *coloured* pixels are those with saturation >= ``min_saturation`` and value >=
   ``min_value`` (HSV, 0-255), after a morphological opening (thin anti-aliased edges go).
   The wall, the table and the white robot hand are nearly grey; skin is a pale orange
   (saturation about 90 after flattening): none of them is coloured.
3. The hues of the coloured pixels of all frames make one circular histogram (OpenCV hue,
   2 degrees a bin), smoothed with a Gaussian of ``smooth_bins``; every local maximum whose
   basin (between the neighbouring minima) holds at least ``min_pixels`` pixels per frame on
   average is a candidate colour, its hue the basin's circular mean and its hue tolerance the
   half-width that holds all but ``tail`` of the basin (``hue_tolerance`` bounds it, and it
   stays below 0.45 of the distance to the nearest other peak).
4. Each colour is measured (:func:`.features.extract_features`) from its hue range and the
   pixels with at least ``saturation_share`` of the median saturation of its pixels (at least
   ``min_saturation``), so the washed-out pixels where a blurred block meets the table do
   not count as the block.
5. A candidate is a block when, in at least ``min_frames_share`` of the frames, its pixels
   form one region of at least ``min_area_mm2`` (a block-sized patch, not a speck).

Names come from :data:`HUE_NAMES`, a naming vocabulary (a colour word per hue): each colour
takes the nearest word not taken by a colour nearer to it. The vocabulary names colours;
it plays no part in finding them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import gaussian_filter1d

from .calibration import LinearCalibration
from .errors import VisionError
from .features import ColourModel

__all__ = [
    "HUE_NAMES",
    "DiscoverySettings",
    "coloured_mask",
    "hue_histogram",
    "hue_peaks",
    "name_hues",
    "discover_colours",
]

HUE_NAMES: tuple[tuple[str, float], ...] = (
    ("red", 0.0),
    ("orange", 30.0),
    ("yellow", 57.0),
    ("lime", 90.0),
    ("green", 128.0),
    ("teal", 160.0),
    ("cyan", 186.0),
    ("azure", 208.0),
    ("blue", 228.0),
    ("violet", 255.0),
    ("purple", 278.0),
    ("magenta", 308.0),
    ("pink", 335.0),
)
"""The naming vocabulary: a colour word and its hue in degrees (0-360)."""

_BINS = 180


@dataclass(frozen=True)
class DiscoverySettings:
    """Thresholds of colour discovery (see the module docstring)."""

    min_saturation: int = 120
    min_value: int = 40
    open_px: int = 3
    smooth_bins: float = 1.5
    min_pixels: float = 60.0
    tail: float = 0.01
    hue_tolerance: tuple[float, float] = (7.0, 14.0)
    min_area_mm2: float = 300.0
    min_frames_share: float = 0.2
    saturation_share: float = 0.7


def coloured_mask(hsv: NDArray[np.uint8], settings: DiscoverySettings) -> NDArray[np.bool_]:
    """Shape (H, W): the strongly coloured pixels of an HSV image (OpenCV units), opened."""
    mask = ((hsv[..., 1] >= settings.min_saturation) & (hsv[..., 2] >= settings.min_value)).astype(np.uint8)
    kernel = np.ones((settings.open_px, settings.open_px), np.uint8)
    return np.asarray(cv2.morphologyEx(mask, cv2.MORPH_OPEN, kernel), dtype=bool)


def hue_histogram(hsv_images: Sequence[NDArray[np.uint8]], settings: DiscoverySettings) -> NDArray[np.float64]:
    """Shape (180, 256): coloured pixels per OpenCV hue and saturation, summed over ``hsv_images``
    (HSV, shape (H, W, 3)); ``.sum(axis=1)`` is the hue histogram."""
    counts = np.zeros(_BINS * 256)
    for hsv in hsv_images:
        mask = coloured_mask(hsv, settings)
        codes = hsv[..., 0][mask].astype(np.int64) * 256 + hsv[..., 1][mask]
        counts += np.bincount(codes, minlength=_BINS * 256)[: _BINS * 256]
    return counts.reshape(_BINS, 256)


def _basin(smooth: NDArray[np.float64], peak: int) -> NDArray[np.intp]:
    """The bins (circular, in order from the left edge) downhill from ``peak`` on both sides."""
    left, right = peak, peak
    for _ in range(_BINS // 2):
        nxt = (left - 1) % _BINS
        if smooth[nxt] > smooth[left] or nxt == right:
            break
        left = nxt
    for _ in range(_BINS // 2):
        nxt = (right + 1) % _BINS
        if smooth[nxt] > smooth[right] or nxt == left:
            break
        right = nxt
    return np.arange(left, left + (right - left) % _BINS + 1) % _BINS


def hue_peaks(counts: NDArray[np.float64], n_frames: int, settings: DiscoverySettings) -> list[tuple[float, float]]:
    """``(hue, tolerance)`` in OpenCV units of each colour in a hue histogram (see the module docstring)."""
    smooth = gaussian_filter1d(counts.astype(float), settings.smooth_bins, mode="wrap")
    peaks = [
        b for b in range(_BINS) if smooth[b] > 0 and smooth[b] >= smooth[b - 1] and smooth[b] > smooth[(b + 1) % _BINS]
    ]
    found = []
    for peak in peaks:
        bins = _basin(smooth, peak)
        mass = counts[bins]
        if mass.sum() < settings.min_pixels * max(n_frames, 1):
            continue
        angles = np.deg2rad(bins * 2.0)
        mean = float(np.rad2deg(np.arctan2((mass * np.sin(angles)).sum(), (mass * np.cos(angles)).sum())) % 360.0) / 2
        gap = np.abs((bins - mean + _BINS / 2) % _BINS - _BINS / 2)
        order = np.argsort(gap)
        covered = np.cumsum(mass[order]) / mass.sum()
        width = float(gap[order][int(np.searchsorted(covered, 1.0 - settings.tail))]) + 1.0
        low, high = settings.hue_tolerance
        found.append((mean, float(np.clip(width, low, high))))
    return [(hue, min(width, 0.45 * _nearest_gap(hue, found))) for hue, width in found]


def _nearest_gap(hue: float, found: Sequence[tuple[float, float]]) -> float:
    """The hue distance (OpenCV units) from ``hue`` to the nearest other peak (90 when alone)."""
    gaps = [abs((hue - other + _BINS / 2) % _BINS - _BINS / 2) for other, _ in found if other != hue]
    return min(gaps, default=_BINS / 2)


def name_hues(hues_deg: Sequence[float]) -> list[str]:
    """A colour word for each hue in degrees, all different (nearest word first, see the module docstring)."""
    if len(hues_deg) > len(HUE_NAMES):
        raise VisionError(f"{len(hues_deg)} colours found, but the naming vocabulary has {len(HUE_NAMES)} words")
    gaps = np.array([[abs((h - ref + 180.0) % 360.0 - 180.0) for _, ref in HUE_NAMES] for h in hues_deg])
    names: list[str | None] = [None] * len(hues_deg)
    taken: set[int] = set()
    for flat in np.argsort(gaps, axis=None):
        colour, word = divmod(int(flat), len(HUE_NAMES))
        if names[colour] is None and word not in taken:
            names[colour] = HUE_NAMES[word][0]
            taken.add(word)
    return [n for n in names if n is not None]


def _block_sized(
    hsv_images: Sequence[NDArray[np.uint8]], colour: ColourModel, min_area_px: float, settings: DiscoverySettings
) -> float:
    """Share of ``hsv_images`` in which ``colour``'s pixels form a region of at least ``min_area_px``."""
    hits = 0
    for hsv in hsv_images:
        mask = np.zeros(hsv.shape[:2], np.uint8)
        for low, high in colour.ranges():
            mask |= np.asarray(cv2.inRange(hsv, low, high), dtype=np.uint8)
        mask &= coloured_mask(hsv, settings).astype(np.uint8) * 255
        count, _, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
        if count > 1 and stats[1:, cv2.CC_STAT_AREA].max() >= min_area_px:
            hits += 1
    return hits / max(len(hsv_images), 1)


def _median_saturation(counts: NDArray[np.float64], hue: float, tolerance: float) -> float:
    """The median saturation of the coloured pixels within ``tolerance`` of ``hue`` (OpenCV units)."""
    gap = np.abs((np.arange(_BINS) - hue + _BINS / 2) % _BINS - _BINS / 2)
    by_saturation = counts[gap <= tolerance].sum(axis=0)
    cumulative = np.cumsum(by_saturation)
    return float(np.searchsorted(cumulative, 0.5 * cumulative[-1])) if cumulative[-1] > 0 else 0.0


def discover_colours(
    hsv_images: Sequence[NDArray[np.uint8]],
    calibration: LinearCalibration,
    settings: DiscoverySettings = DiscoverySettings(),
) -> list[ColourModel]:
    """One :class:`ColourModel` per block colour found in ``hsv_images`` (flattened frames in HSV),
    sorted by hue, named from :data:`HUE_NAMES`; :class:`VisionError` when there is no frame."""
    if not hsv_images:
        raise VisionError("colour discovery needs at least one frame")
    counts = hue_histogram(hsv_images, settings)
    peaks = hue_peaks(counts.sum(axis=1), len(hsv_images), settings)
    min_area_px = settings.min_area_mm2 / calibration.mm2_per_px
    kept = []
    for hue, tolerance in sorted(peaks):
        saturation = max(
            settings.min_saturation, int(settings.saturation_share * _median_saturation(counts, hue, tolerance))
        )
        model = ColourModel("x", hue, tolerance, saturation, settings.min_value)
        if _block_sized(hsv_images, model, min_area_px, settings) >= settings.min_frames_share:
            kept.append(model)
    names = name_hues([m.hue * 2.0 for m in kept])
    return [
        ColourModel(n, m.hue, m.hue_tolerance, m.min_saturation, m.min_value) for n, m in zip(names, kept, strict=True)
    ]
