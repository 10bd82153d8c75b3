"""Per-block features from one camera frame: HSV colour segmentation, morphology, contours.

Steps (thesis 5.1, appendix B): optional illumination normalisation; convert to HSV;
threshold each block colour around its hue (red wraps around the hue circle, so its range
is split in two); open and close the mask; keep the contours large enough to be a block;
measure the block. Geometry is then converted to millimetres through a calibration, and
the blocks are related: a block's support is the table or the block(s) whose top edge its
bottom edge rests on, and its offset is how far its centre lies from the centre of that
support.

Hue is in OpenCV's units (0-180 for 0-360 degrees); saturation and value 0-255.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from .calibration import LinearCalibration
from .errors import VisionError

__all__ = [
    "ColourModel",
    "SegmentationParams",
    "BlockFeatures",
    "colour_model",
    "normalise_illumination",
    "block_masks",
    "extract_features",
    "relate_blocks",
]

Frame = NDArray[np.uint8]


@dataclass(frozen=True)
class ColourModel:
    """The HSV range of one block colour: hue centre and half-width (OpenCV units), minimum S and V."""

    name: str
    hue: float
    hue_tolerance: float = 12.0
    min_saturation: int = 150
    min_value: int = 35

    def ranges(self) -> list[tuple[NDArray[np.uint8], NDArray[np.uint8]]]:
        """The ``cv2.inRange`` bounds: one range, or two where the hue interval wraps past 0/180."""
        low, high = self.hue - self.hue_tolerance, self.hue + self.hue_tolerance
        spans = [(low, high)]
        if low < 0:
            spans = [(0.0, high), (180.0 + low, 179.0)]
        elif high > 179:
            spans = [(low, 179.0), (0.0, high - 180.0)]
        return [
            (
                np.array([int(np.ceil(a)), self.min_saturation, self.min_value], np.uint8),
                np.array([int(np.floor(b)), 255, 255], np.uint8),
            )
            for a, b in spans
        ]


def colour_model(name: str, rgb: Sequence[int], **overrides: Any) -> ColourModel:
    """A :class:`ColourModel` centred on the hue of the colour ``rgb`` (0-255 each)."""
    pixel = np.array([[list(rgb)]], dtype=np.uint8)
    hue = float(cv2.cvtColor(pixel, cv2.COLOR_RGB2HSV)[0, 0, 0])
    return ColourModel(name, hue, **overrides)


@dataclass(frozen=True)
class SegmentationParams:
    """Clean-up and acceptance: ``open_px``/``close_px`` kernel sizes, ``min_area_px`` of a part."""

    open_px: int = 3
    close_px: int = 5
    min_area_px: int = 30
    median_px: int = 3
    normalise: bool = True


@dataclass(frozen=True)
class BlockFeatures:
    """What one frame shows of one block, in mm (world frame: x right, y up, table top at y = 0).

    ``area_mm2`` seen area; ``aspect`` width / height of the upright bounding box; ``extent``
    seen area / upright box area; ``angle_deg`` tilt of the block's long side from the
    horizontal, counter-clockwise positive, folded by the shape's symmetry (see :func:`_tilt`);
    ``top_mm``/``bottom_mm``/``left_mm``/``right_mm`` the edges;
    ``support`` the blocks it rests on (sorted; empty with ``on_table`` False: in the air);
    ``offset_mm`` centre x minus the support's centre x (0 on the table); ``hue_deg`` the
    circular mean hue of the block's pixels, in degrees.
    """

    block: str
    centroid_mm: tuple[float, float]
    area_mm2: float
    aspect: float
    extent: float
    angle_deg: float
    top_mm: float
    bottom_mm: float
    left_mm: float
    right_mm: float
    area_px: int
    on_table: bool = False
    support: tuple[str, ...] = ()
    offset_mm: float = 0.0
    hue_deg: float = 0.0

    @property
    def x_mm(self) -> float:
        return self.centroid_mm[0]

    @property
    def y_mm(self) -> float:
        return self.centroid_mm[1]


def normalise_illumination(frame: Frame, background_level: float = 190.0) -> Frame:
    """Remove a colour cast, a brightness gradient and a dark exposure, assuming a mostly neutral background.

    The background's colour is estimated as a heavily blurred, per-channel median image; each
    channel is divided by it (flat-fielding) and scaled so the background reads
    ``background_level`` grey, so an additive cast on one channel, a gradient across the frame
    and a frame at half brightness all flatten out.
    """
    return np.clip(flattened(frame, background_level), 0, 255).astype(np.uint8)


def flattened(frame: Frame, background_level: float = 190.0) -> NDArray[np.float32]:
    """:func:`normalise_illumination` before it is cut to uint8: float32 (H, W, 3), unclipped (a white surface
    brighter than the background's estimate reads over 255 here; a measurement that mixes colours linearly, such as
    :mod:`.faces`, needs it so)."""
    image = _check_frame(frame).astype(np.float32)
    small = cv2.resize(image, (16, 12), interpolation=cv2.INTER_AREA)
    small = cv2.medianBlur(small, 5)
    field_ = cv2.resize(cv2.GaussianBlur(small, (5, 5), 0), (image.shape[1], image.shape[0]))
    return np.asarray(image / np.maximum(field_, 1.0) * float(background_level), dtype=np.float32)


def block_masks(
    frame: Frame, colours: Sequence[ColourModel], params: SegmentationParams = SegmentationParams()
) -> dict[str, NDArray[np.uint8]]:
    """One cleaned binary mask (0/255, shape (H, W)) per colour, after thresholding in HSV."""
    return _segment(frame, colours, params)[1]


def _segment(
    frame: Frame, colours: Sequence[ColourModel], params: SegmentationParams
) -> tuple[NDArray[np.uint8], dict[str, NDArray[np.uint8]]]:
    """The HSV image (shape (H, W, 3)) and one cleaned mask per colour."""
    image = _check_frame(frame)
    if params.normalise:
        image = normalise_illumination(image)
    if params.median_px > 1:
        image = np.asarray(cv2.medianBlur(image, params.median_px), dtype=np.uint8)
    hsv = np.asarray(cv2.cvtColor(image, cv2.COLOR_RGB2HSV), dtype=np.uint8)
    opener = cv2.getStructuringElement(cv2.MORPH_RECT, (params.open_px, params.open_px))
    closer = cv2.getStructuringElement(cv2.MORPH_RECT, (params.close_px, params.close_px))
    masks: dict[str, NDArray[np.uint8]] = {}
    for colour in colours:
        mask = np.zeros(hsv.shape[:2], np.uint8)
        for low, high in colour.ranges():
            mask |= np.asarray(cv2.inRange(hsv, low, high), dtype=np.uint8)
        opened = cv2.morphologyEx(mask, cv2.MORPH_OPEN, opener)
        masks[colour.name] = np.asarray(cv2.morphologyEx(opened, cv2.MORPH_CLOSE, closer), dtype=np.uint8)
    return hsv, masks


def extract_features(
    frame: Frame,
    calibration: LinearCalibration,
    colours: Sequence[ColourModel],
    params: SegmentationParams = SegmentationParams(),
    *,
    contact_tolerance_mm: float = 3.5,
    table_tolerance_mm: float = 6.0,
) -> dict[str, BlockFeatures]:
    """Features of every block colour seen in ``frame`` (RGB uint8, shape (H, W, 3)), by block name.

    A colour with no part of at least ``params.min_area_px`` pixels is absent from the result.
    """
    found = {}
    hsv, masks = _segment(frame, colours, params)
    for name, mask in masks.items():
        measured = _measure(mask, hsv, calibration, params.min_area_px, name)
        if measured is not None:
            found[name] = measured
    return relate_blocks(found, contact_tolerance_mm=contact_tolerance_mm, table_tolerance_mm=table_tolerance_mm)


def relate_blocks(
    blocks: Mapping[str, BlockFeatures], *, contact_tolerance_mm: float = 3.5, table_tolerance_mm: float = 6.0
) -> dict[str, BlockFeatures]:
    """Fill in ``on_table``, ``support`` and ``offset_mm`` from the blocks' edges.

    A block is on the table when its bottom edge is within ``table_tolerance_mm`` of y = 0
    (generous: no block's top is that low, and the thin corner of a tilted block is lost to
    the morphology);
    otherwise its supports are the blocks whose top edge is within the tolerance of its
    bottom edge and which overlap it horizontally by more than 1 mm.
    """
    related = {}
    for name, block in blocks.items():
        if abs(block.bottom_mm) <= table_tolerance_mm:
            related[name] = replace(block, on_table=True, support=(), offset_mm=0.0)
            continue
        under = sorted(
            other.block
            for other in blocks.values()
            if other.block != name
            and abs(other.top_mm - block.bottom_mm) <= contact_tolerance_mm
            and min(other.right_mm, block.right_mm) - max(other.left_mm, block.left_mm) > 1.0
        )
        centre = float(np.mean([blocks[u].x_mm for u in under])) if under else block.x_mm
        related[name] = replace(block, on_table=False, support=tuple(under), offset_mm=block.x_mm - centre)
    return related


def _check_frame(frame: Frame) -> Frame:
    if not isinstance(frame, np.ndarray) or frame.ndim != 3 or frame.shape[2] != 3 or frame.dtype != np.uint8:
        shape = getattr(frame, "shape", None)
        dtype = getattr(frame, "dtype", type(frame).__name__)
        raise VisionError(f"a frame must be an RGB uint8 array of shape (H, W, 3), got shape {shape} of {dtype}")
    return frame


def _measure(
    mask: NDArray[np.uint8], hsv: NDArray[np.uint8], calibration: LinearCalibration, min_area_px: int, name: str
) -> BlockFeatures | None:
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    parts = [c for c in contours if cv2.contourArea(c) >= min_area_px]
    if not parts:
        return None
    points = np.concatenate(parts).reshape(-1, 2)
    left, top, width, height = cv2.boundingRect(points)
    window = (slice(top, top + height), slice(left, left + width))  # the parts' box: the rest is empty
    keep = np.zeros((height, width), np.uint8)
    cv2.drawContours(keep, parts, -1, 255, thickness=cv2.FILLED, offset=(-left, -top))
    keep &= mask[window]
    moments = cv2.moments(keep, binaryImage=True)
    if moments["m00"] <= 0:
        return None
    centroid_px = (left + moments["m10"] / moments["m00"], top + moments["m01"] / moments["m00"])
    area_px = int(np.count_nonzero(keep))
    (cx, cy), (w, h), angle = cv2.minAreaRect(points.astype(np.float32))
    x_mm, y_mm = calibration.to_mm(centroid_px)
    # Pixel centres are at integer (u, v): pixel u covers [u - 0.5, u + 0.5].
    corners_px = [[left - 0.5, top - 0.5], [left + width - 0.5, top + height - 0.5]]
    (left_mm, top_mm), (right_mm, bottom_mm) = calibration.to_mm(corners_px)
    return BlockFeatures(
        block=name,
        centroid_mm=(float(x_mm), float(y_mm)),
        area_mm2=area_px * calibration.mm2_per_px,
        aspect=float(width / height),
        extent=float(area_px / (width * height)),
        angle_deg=-_tilt(w, h, angle),  # image rows grow downwards: flip to counter-clockwise positive
        top_mm=float(top_mm),
        bottom_mm=float(bottom_mm),
        left_mm=float(left_mm),
        right_mm=float(right_mm),
        area_px=area_px,
        hue_deg=_mean_hue_deg(hsv[window][keep > 0, 0]),
    )


def _mean_hue_deg(hues: NDArray[np.uint8]) -> float:
    """Circular mean of OpenCV hues (0-180), in degrees in [0, 360)."""
    angles = np.deg2rad(hues.astype(float) * 2.0)
    return float(np.rad2deg(np.arctan2(np.sin(angles).mean(), np.cos(angles).mean())) % 360.0)


def _tilt(width: float, height: float, angle: float) -> float:
    """The tilt in degrees from ``cv2.minAreaRect``, folded by the shape's symmetry.

    A square-ish rectangle (sides within 25%) looks the same every 90 degrees: tilt in
    [-45, 45). An oblong one looks the same every 180 degrees: its long side's angle from the
    horizontal, in [-90, 90) (a double block standing on end is tilted by 90).
    """
    long_side_angle = angle if width >= height else angle + 90.0
    period = 90.0 if min(width, height) > 0.75 * max(width, height) else 180.0
    return float((long_side_angle + period / 2) % period - period / 2)
