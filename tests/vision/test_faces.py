"""The 3D-specific step: a block's turn about the vertical read from the two faces a level camera sees."""

from __future__ import annotations

import math

import numpy as np
import pytest

from petri_imitation.vision.faces import turn_about_vertical_deg

MM_PER_PX = 1.5


def _block(long_px: int, end_px: int, *, end_on_right: bool, long_v: int = 200, end_v: int = 110,
           gradient: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """A frame with one block seen as a long face and an end face (grey levels), and its mask."""
    image = np.full((60, 120, 3), 190, np.uint8)
    mask = np.zeros((60, 120), np.uint8)
    left = 20
    faces = [(long_px, long_v), (end_px, end_v)] if end_on_right else [(end_px, end_v), (long_px, long_v)]
    column = left
    for width, value in faces:
        for c in range(column, column + width):
            level = value + gradient * (c - left)
            image[20:40, c] = (int(level * 0.2), int(min(255.0, level)), int(level * 0.2))  # a green block
        column += width
    mask[20:40, left:column] = 255
    return image, mask


@pytest.mark.parametrize(("turn_deg", "end_on_right"), [(18.0, True), (25.0, False), (12.0, True)])
def test_the_turn_is_read_from_the_faces_widths_and_which_end_shows(turn_deg: float, end_on_right: bool) -> None:
    width, depth = 80.0, 40.0
    long_px = round(width * math.cos(math.radians(turn_deg)) / MM_PER_PX)
    end_px = round(depth * math.sin(math.radians(turn_deg)) / MM_PER_PX)
    image, mask = _block(long_px, end_px, end_on_right=end_on_right)
    read = turn_about_vertical_deg(image, mask, mm_per_px=MM_PER_PX, width_mm=width, depth_mm=depth)
    assert read == pytest.approx(-turn_deg if end_on_right else turn_deg, abs=3.0)  # the end away: its sign


def test_one_face_a_lit_gradient_or_a_sliver_of_end_face_is_no_turn() -> None:
    square, mask = _block(53, 0, end_on_right=True)
    assert turn_about_vertical_deg(square, mask, mm_per_px=MM_PER_PX, width_mm=80.0, depth_mm=40.0) == 0.0
    lit, mask = _block(53, 0, end_on_right=True, long_v=160, gradient=1.5)  # 80 grey levels across, no edge
    assert turn_about_vertical_deg(lit, mask, mm_per_px=MM_PER_PX, width_mm=80.0, depth_mm=40.0) == 0.0
    sliver, mask = _block(52, 2, end_on_right=False)  # what perspective shows of a square block off the axis
    assert turn_about_vertical_deg(sliver, mask, mm_per_px=MM_PER_PX, width_mm=80.0, depth_mm=40.0) == 0.0
