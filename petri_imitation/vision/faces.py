"""A 3D-specific perception step: a block's turn about the vertical, read from the faces a level camera sees.

In the 2D world and in 3D with a block square to the camera, the camera sees one face of each block, evenly lit.
A block turned about the vertical by ``psi`` shows two: its long face, ``W cos(psi)`` wide, and an end face,
``D sin(psi)`` wide, at the end that turned towards the camera, lit differently (the 3D camera's light comes from
the camera: a face is the brighter the more it faces it). :func:`turn_about_vertical_deg` finds the two faces as
the best two-level fit of the block's column brightness, kept only when both are at least ``MIN_FACE_PX`` columns
wide and the brightness jumps sharply between them (a gradient across one face is not an edge; the sliver of an end
face that perspective shows of a square block off the camera's axis is too narrow), and reads the turn from their
widths: ``W`` is the width the
perceiver learned for the block, and ``D``, which a camera level with the table cannot see, is taken to be the
block's learned height (true of the toy blocks, each 40 mm deep; an assumption, named here). Of the two readings
(the long face on the left or on the right) the one whose lighting agrees (the long face is the brighter while
the turn is under 45 degrees) and whose turn is the smaller is kept.

The sign is the world's: positive when the block's right end has turned away from the camera (its left end face
shows), as MuJoCo's turn about the vertical axis. Only :class:`~.perceiver.CameraPerceiver` with
``read_turn=True`` (the 3D world) uses it.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["turn_about_vertical_deg"]

#: The least brightness step (V levels of the flattened frame) between a block's two faces that counts as two faces.
MIN_CONTRAST = 12.0
#: The fewest pixel columns (rims left out) a face must span to count: an end face turned under about 5 degrees
#: (a 40 mm deep block, 1.5 mm a pixel) spans fewer.
MIN_FACE_PX = 3


def turn_about_vertical_deg(flat: NDArray[np.uint8], mask: NDArray[np.uint8], *, mm_per_px: float, width_mm: float,
                            depth_mm: float, min_contrast: float = MIN_CONTRAST) -> float:
    """The turn about the vertical (degrees, see the module docstring) of the block seen as ``mask`` (H, W, nonzero on
    the block) in ``flat`` (RGB uint8, illumination flattened); 0 when it shows one face. ``width_mm``: its learned
    width square to the camera; ``depth_mm``: the depth taken for it; ``mm_per_px``: the scale along the row."""
    on = mask > 0
    columns = np.flatnonzero(on.any(axis=0))
    if len(columns) < 8:
        return 0.0
    value = cv2.cvtColor(flat, cv2.COLOR_RGB2HSV)[..., 2].astype(float)
    profile = np.array([value[on[:, c], c].mean() for c in range(columns[0], columns[-1] + 1)])[1:-1]  # no rims
    n = len(profile)
    best, split = math.inf, 0
    for k in range(MIN_FACE_PX, n - MIN_FACE_PX + 1):  # the two-level fit with the least squared error
        left, right = profile[:k], profile[k:]
        error = float(((left - left.mean()) ** 2).sum() + ((right - right.mean()) ** 2).sum())
        if error < best:
            best, split = error, k
    if split == 0:
        return 0.0
    bright_left = profile[:split].mean() > profile[split:].mean()
    edge = abs(float(profile[split - 1]) - float(profile[min(split + 1, n - 1)]))  # across two columns
    if abs(profile[:split].mean() - profile[split:].mean()) < min_contrast or edge < min_contrast:
        return 0.0  # one face (evenly lit, or lit in a gradient: no sharp edge between two faces)
    left_mm, right_mm = (split + 1) * mm_per_px, (n - split + 1) * mm_per_px  # the rims back on
    readings = []
    for long_mm, end_mm, end_on_right in ((left_mm, right_mm, True), (right_mm, left_mm, False)):
        psi = math.degrees(math.atan2(end_mm / depth_mm, long_mm / width_mm))
        long_is_left = end_on_right
        if (psi < 45.0) == (bright_left == long_is_left):  # the lighting agrees
            readings.append(-psi if end_on_right else psi)
    return min(readings, key=abs) if readings else 0.0
