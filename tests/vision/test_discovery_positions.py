"""Colour discovery and naming, and positions learned from where blocks rest (no world needed)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from petri_imitation.vision.calibration import LinearCalibration
from petri_imitation.vision.discovery import HUE_NAMES, discover_colours, name_hues
from petri_imitation.vision.positions import add_position, learn_positions, nearest_position

CALIBRATION = LinearCalibration(160.0, 220.0, 1.5, 1.5)


def _scene(colours: list[tuple[int, int, int]], skin: bool = True) -> np.ndarray:
    """An HSV frame: grey wall, brown table, a pale skin patch and one 27 px square per colour."""
    image = np.full((240, 320, 3), 200, np.uint8)
    image[220:] = (150, 128, 104)
    if skin:
        image[20:80, 250:300] = (207, 157, 133)
    for k, rgb in enumerate(colours):
        image[190:217, 10 + 40 * k : 37 + 40 * k] = rgb
    return np.asarray(cv2.cvtColor(image, cv2.COLOR_RGB2HSV), dtype=np.uint8)


def test_any_set_of_distinct_colours_is_found_and_named() -> None:
    rgbs = {"orange": (230, 120, 20), "cyan": (30, 170, 190), "magenta": (200, 40, 160), "lime": (130, 200, 30)}
    found = discover_colours([_scene(list(rgbs.values()))] * 3, CALIBRATION)
    assert sorted(c.name for c in found) == sorted(rgbs)


def test_no_colour_in_a_grey_or_skin_scene() -> None:
    assert discover_colours([_scene([])] * 3, CALIBRATION) == []


def test_a_speck_is_not_a_block() -> None:
    hsv = _scene([])
    hsv[100:104, 100:104] = (60, 255, 255)
    assert discover_colours([hsv] * 3, CALIBRATION) == []


def test_names_are_distinct_nearest_words() -> None:
    assert name_hues([2.0, 129.0, 229.0]) == ["red", "green", "blue"]
    assert name_hues([0.0, 10.0]) == ["red", "orange"]  # the farther one takes the next word
    assert len(set(name_hues([h for _, h in HUE_NAMES]))) == len(HUE_NAMES)


def test_positions_cluster_resting_x_and_read_left_to_right() -> None:
    rng = np.random.default_rng(0)
    centres = [-165.0, -100.0, -22.0, 0.0, 22.0, 100.0, 165.0]
    xs = np.concatenate([c + rng.normal(0, 1.0, 30) for c in centres])
    positions = learn_positions(rng.permutation(xs))
    assert list(positions) == ["L3", "L2", "L1", "C", "R1", "R2", "R3"]
    np.testing.assert_allclose(list(positions.values()), centres, atol=0.6)
    assert nearest_position(positions, -95.0) == "L2" and nearest_position(positions, 60.0) is None
    grown = add_position(positions, 60.0)
    assert list(grown)[5] == "R4" and grown["R4"] == 60.0  # a later position never renames the others
    assert add_position({"L1": -50.0}, 3.0) == {"L1": -50.0, "C": 3.0}
    assert list(add_position(positions, 3.0)) == ["L3", "L2", "L1", "C", "R4", "R1", "R2", "R3"]


def test_a_single_sighting_is_no_position() -> None:
    assert learn_positions([0.0, 0.1, 50.0]) == {"C": pytest.approx(0.05)}
