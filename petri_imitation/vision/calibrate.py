"""The robot's own pixel <-> mm calibration, from the table's top edge and the ruler on its front.

The camera looks square on at the table (no perspective, square pixels, see
:mod:`.calibration`). What the robot knows in advance is the pattern, not the camera: dark
marks on the table's front every ``spacing_mm`` with the mark at x = 0 longer than the others
(:class:`petri_imitation.world.camera.RulerMarks`). From one image it finds:

1. **the table front**: the band at the bottom of the image whose colour matches, column by
   column, the colour of the image's last rows (relative L1 difference below
   ``table_tolerance``), up to the table's top edge;
2. **the marks**: pixels of the table front much darker than the table (relative drop above
   ``mark_darkness``) and than their row's running median (so the long dark top edge is not
   taken for marks); each run of such columns is a mark, located at its darkness-weighted
   centre (sub-pixel); the mark with the most dark pixels is the centre mark;
3. **the scale**: a least-squares line ``u = u0 + k * s`` through the marks (``k`` the mark's
   number from the centre mark), refitted without marks more than 1 px off the line;
   ``mm_per_px = spacing_mm / s``, the same along y (square pixels);
4. **the table top** (y = 0, row ``v0``): the ordinary marks' darkness profile down the rows
   has half-height edges at their known top and bottom (``top_mm``, ``bottom_mm``); their
   middle row lies ``(top_mm + bottom_mm) / 2`` below the table top.

Errors are :class:`VisionError` s naming what was not found (no table, too few marks).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import median_filter

from ..world.camera import RulerMarks
from .calibration import LinearCalibration
from .errors import VisionError

__all__ = ["CalibrationSettings", "calibrate_from_ruler", "table_top_row", "ruler_marks_px"]

_MIN_MARKS = 3


@dataclass(frozen=True)
class CalibrationSettings:
    """Thresholds of the self-calibration (see the module docstring): relative colour
    differences; the fewest rows a table front must have; rows of the front with more than
    ``max_mark_share`` of their columns dark are the table's top edge, not marks; the table
    colour is read from the last ``reference_rows`` rows; a mark is darker than the median of
    the ``mark_window_px`` pixels either side of it in its row."""

    table_tolerance: float = 0.2
    mark_darkness: float = 0.3
    min_table_rows: int = 4
    max_mark_share: float = 0.25
    mark_window_px: int = 6
    reference_rows: int = 3


def _check_image(image: NDArray[np.uint8]) -> NDArray[np.float64]:
    if not isinstance(image, np.ndarray) or image.ndim != 3 or image.shape[2] != 3:
        raise VisionError(
            f"calibration needs an RGB image of shape (H, W, 3), got shape {getattr(image, 'shape', None)}"
        )
    return np.asarray(image, dtype=float)


def _column_reference(rgb: NDArray[np.float64], rows: int) -> NDArray[np.float64]:
    """Shape (W, 3): each column's table colour, the median of the last ``rows`` rows over +-8 columns."""
    bottom = np.median(rgb[-rows:], axis=0)
    return np.asarray(median_filter(bottom, size=(17, 1), mode="nearest"), dtype=float)


def table_top_row(image: NDArray[np.uint8], settings: CalibrationSettings = CalibrationSettings()) -> int:
    """The row of the table's top edge: the line just above the table front (see the module docstring)."""
    rgb = _check_image(image)
    reference = _column_reference(rgb, settings.reference_rows)
    difference = np.abs(rgb - reference[None]).sum(axis=2) / np.maximum(reference.sum(axis=1), 1.0)[None]
    table_like = np.mean(difference < settings.table_tolerance, axis=1)
    row = rgb.shape[0] - 1
    while row >= 0 and table_like[row] >= 0.5:
        row -= 1
    if rgb.shape[0] - 1 - row < settings.min_table_rows or row < 0:
        raise VisionError(
            "calibration: no table front found at the bottom of the image "
            f"(fewer than {settings.min_table_rows} rows of one surface below an edge)"
        )
    return row


def _front_drop(
    rgb: NDArray[np.float64], top_row: int, settings: CalibrationSettings
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """The relative darkening of the table front below ``top_row``, shape (R, W), and which of
    its rows hold marks only (not the dark top edge, which darkens most columns)."""
    front = rgb[top_row + 1 :]
    reference = _column_reference(rgb, settings.reference_rows)
    level = np.maximum(reference.sum(axis=1), 1.0)
    drop = (reference.sum(axis=1)[None] - front.sum(axis=2)) / level[None]
    # narrow marks stand out of a row's running median; the top edge's long dark runs do not
    drop = drop - median_filter(drop, size=(1, 2 * settings.mark_window_px + 1), mode="nearest")
    marks_only = np.mean(drop > settings.mark_darkness, axis=1) < settings.max_mark_share
    return drop, marks_only


def ruler_marks_px(
    image: NDArray[np.uint8], top_row: int, settings: CalibrationSettings = CalibrationSettings()
) -> tuple[NDArray[np.float64], int, float]:
    """The marks on the table front below ``top_row``: their column centres (sub-pixel, left to
    right), the index of the centre mark (the one with the most dark pixels), and the row
    half-way down the other marks (sub-pixel, from their darkness profile's half-height edges)."""
    drop, marks_only = _front_drop(_check_image(image), top_row, settings)
    band = np.where(marks_only[:, None], drop, 0.0)
    dark = np.clip(band - settings.mark_darkness, 0.0, None)
    profile = dark.sum(axis=0)
    columns = np.arange(len(profile), dtype=float)
    centres, sizes, cores = [], [], []
    for start, stop in _runs(profile > 0):
        weight = profile[start:stop]
        centres.append(float((columns[start:stop] * weight).sum() / weight.sum()))
        sizes.append(int((band[:, start:stop] > settings.mark_darkness).sum()))
        cores.append(start + int(np.argmax(weight)))
    if len(centres) < _MIN_MARKS:
        raise VisionError(
            f"calibration: found {len(centres)} ruler marks on the table front, need at least {_MIN_MARKS}"
        )
    centre = int(np.argmax(sizes))
    others = [c for k, c in enumerate(cores) if k != centre]
    middle = _half_height_middle(np.where(marks_only, drop[:, others].mean(axis=1), 0.0))
    return np.array(centres), centre, top_row + 1 + middle


def _half_height_middle(profile: NDArray[np.float64]) -> float:
    """The middle between the first and last half-height crossings of a box-like ``profile``."""
    half = 0.5 * float(profile.max())
    above = np.flatnonzero(profile >= half)
    first, last = int(above[0]), int(above[-1])

    def crossing(inside: int, outside: int) -> float:
        if not 0 <= outside < len(profile):
            return float(inside)
        a, b = profile[outside], profile[inside]
        return outside + (inside - outside) * float((half - a) / (b - a)) if b != a else float(inside)

    return 0.5 * (crossing(first, first - 1) + crossing(last, last + 1))


def _runs(flags: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """``(start, stop)`` of each run of True in ``flags``."""
    padded = np.concatenate([[False], flags, [False]]).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def _fit_marks(centres: NDArray[np.float64], centre: int) -> tuple[float, float]:
    """``(u0, spacing_px)`` of the line through the marks (the centre mark is number 0)."""
    gaps = np.diff(centres)
    spacing = float(np.median(gaps))
    if spacing <= 1.0:
        raise VisionError(f"calibration: ruler marks {spacing:.2f} px apart are too close to measure")
    numbers = np.round((centres - centres[centre]) / spacing)
    keep = np.ones(len(centres), dtype=bool)
    for _ in range(2):
        design = np.column_stack([np.ones(int(keep.sum())), numbers[keep]])
        (u0, slope), *_ = np.linalg.lstsq(design, centres[keep], rcond=None)
        keep = np.abs(centres - (u0 + slope * numbers)) <= 1.0
        if keep.sum() < _MIN_MARKS:
            raise VisionError("calibration: the ruler marks do not lie evenly spaced on a line")
    return float(u0), float(slope)


def calibrate_from_ruler(
    image: NDArray[np.uint8], ruler: RulerMarks | None = None, settings: CalibrationSettings = CalibrationSettings()
) -> LinearCalibration:
    """A :class:`LinearCalibration` made from ``image`` (RGB, shape (H, W, 3)) alone, knowing only
    ``ruler`` (default: the world camera's :class:`~petri_imitation.world.camera.RulerMarks`)."""
    ruler = ruler or RulerMarks()
    top = table_top_row(image, settings)
    centres, centre, middle_row = ruler_marks_px(image, top, settings)
    u0, spacing_px = _fit_marks(centres, centre)
    scale = ruler.spacing_mm / spacing_px
    v0 = middle_row + 0.5 * (ruler.top_mm + ruler.bottom_mm) / scale
    return LinearCalibration(u0, v0, scale, scale)
