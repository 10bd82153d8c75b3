"""The 3D-specific step: a block's turn about the vertical read from its end faces, to a fraction of a pixel."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from petri_imitation.vision.errors import VisionError
from petri_imitation.vision.faces import (
    MIN_DARK_PX,
    EndFaces,
    FaceModel,
    FaceSample,
    end_faces,
    learn_face_model,
    turn_from_end_faces,
)

GREEN = np.array([30.0, 160.0, 50.0])
BACKGROUND = np.array([200.0, 202.0, 205.0])
SHADE = 0.45  # the end face's light, as a fraction of the front face's


def _block(front_px: float, end_px: float, *, end_on_right: bool, left: float = 30.3, blur: int = 3,
           noise: float = 3.0, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """A frame with one green block (front face ``front_px`` wide, an end face ``end_px`` wide at one end, both
    fractions of a pixel allowed), drawn 20 times finer and averaged down, blurred and noisy; and its colour mask."""
    fine = 20
    width, height = 120, 40
    xs = (np.arange(width * fine) + 0.5) / fine
    faces = [(front_px, GREEN), (end_px, GREEN * SHADE)] if end_on_right else \
        [(end_px, GREEN * SHADE), (front_px, GREEN)]
    row = np.tile(BACKGROUND, (width * fine, 1))
    start = left
    for size, colour in faces:
        row[(xs >= start) & (xs < start + size)] = colour
        start += size
    line = row.reshape(width, fine, 3).mean(axis=1)
    image = np.tile(BACKGROUND, (height, width, 1))
    image[10:34] = line
    if blur > 1:
        image = cv2.GaussianBlur(image, (blur, blur), 0)
    image = image + np.random.default_rng(seed).normal(0.0, noise, image.shape)
    image = np.clip(np.rint(image), 0, 255).astype(np.uint8)
    mask = np.zeros((height, width), np.uint8)
    lit = (left + (end_px if not end_on_right else 0.0), left + (end_px if not end_on_right else 0.0) + front_px)
    mask[11:33, int(math.ceil(lit[0])): int(math.floor(lit[1]))] = 255  # the front face's whole pixels
    return image, mask


@pytest.mark.parametrize("end_px", [0.5, 1.0, 1.6, 2.4, 5.0])
@pytest.mark.parametrize("end_on_right", [True, False])
def test_an_end_face_under_a_pixel_to_a_few_wide_is_read_to_a_tenth_of_a_pixel(end_px: float,
                                                                            end_on_right: bool) -> None:
    image, mask = _block(53.3, end_px, end_on_right=end_on_right)
    faces = end_faces(image, mask)
    assert faces is not None
    shown, hidden = (faces.right_px, faces.left_px) if end_on_right else (faces.left_px, faces.right_px)
    assert shown == pytest.approx(end_px * (1.0 - SHADE), abs=0.1)  # darkness: width x (1 - k)
    assert abs(hidden) < MIN_DARK_PX
    assert faces.width_px == pytest.approx(53.3 + end_px, abs=0.15)  # the whole block, front and end face
    if end_px >= 5.0:  # wide enough to read its own light
        assert (faces.dark_right if end_on_right else faces.dark_left) == pytest.approx(1.0 - SHADE, abs=0.05)


def test_a_square_block_shows_no_end_face_whatever_its_blur_and_noise() -> None:
    for seed, blur in ((0, 1), (1, 3), (2, 5)):
        image, mask = _block(53.3, 0.0, end_on_right=True, blur=blur, noise=4.0, seed=seed)
        faces = end_faces(image, mask)
        assert faces is not None
        assert max(faces.left_px, faces.right_px) < MIN_DARK_PX


def test_the_turn_follows_from_the_face_that_shows_and_the_view_at_that_end() -> None:
    model = FaceModel(dark=1.0 - SHADE, x0_mm=0.0, distance_mm=1500.0)
    mm_per_px, depth = 1.5, 40.0
    for turn in (-20.0, -6.0, -4.0, 4.0, 6.0, 20.0):
        left_mm, right_mm = -40.0, 40.0
        theta = model.view_deg(left_mm if turn > 0 else right_mm)
        shown_px = depth * abs(math.sin(math.radians(turn + theta))) / mm_per_px
        dark = shown_px * (1.0 - SHADE)
        faces = EndFaces(dark if turn > 0 else 0.0, 0.0 if turn > 0 else dark, 55.0, None, None, 20)
        read = turn_from_end_faces(faces, left_mm=left_mm, right_mm=right_mm, mm_per_px=mm_per_px,
                                   depth_mm=depth, model=model)
        assert read == pytest.approx(turn, abs=0.05)
    # no face: within the blind zone between the ends' view angles, the turn nearest 0 (an off-axis block: not 0)
    none = EndFaces(0.0, 0.0, 55.0, None, None, 20)
    assert turn_from_end_faces(none, left_mm=-40.0, right_mm=40.0, mm_per_px=mm_per_px, depth_mm=depth,
                               model=model) == 0.0
    off_axis = turn_from_end_faces(none, left_mm=125.0, right_mm=205.0, mm_per_px=mm_per_px, depth_mm=depth,
                                   model=model)
    assert off_axis == pytest.approx(-model.view_deg(125.0), abs=1e-9) and off_axis < -4.0


def _square_samples(model: FaceModel, xs: list[float], width_mm: float = 40.0) -> list[FaceSample]:
    """Square blocks at ``xs`` (centres, mm), their slivers as ``model`` says, 1.5 mm a pixel, 40 mm deep."""
    samples = []
    for x in xs:
        left, right = x - width_mm / 2, x + width_mm / 2
        sliver_left = max(0.0, 40.0 * math.sin(math.radians(model.view_deg(left)))) / 1.5
        sliver_right = max(0.0, -40.0 * math.sin(math.radians(model.view_deg(right)))) / 1.5
        faces = EndFaces(sliver_left * model.dark, sliver_right * model.dark,
                         width_mm / 1.5 + sliver_left + sliver_right, None, None, 20)
        samples.append(FaceSample("red" if width_mm == 40.0 else "green", faces, left, right, 40.0, 1.5))
    return samples


def test_the_light_and_the_camera_are_learned_from_square_blocks_slivers() -> None:
    truth = FaceModel(dark=0.57, x0_mm=4.0, distance_mm=1480.0)
    samples = _square_samples(truth, [-165.0, -110.0, -60.0, -22.0, 0.0, 22.0, 60.0, 110.0, 165.0])
    samples += _square_samples(truth, [0.0, 165.0, 100.0], width_mm=80.0)
    learned = learn_face_model(samples)
    assert learned.dark == pytest.approx(truth.dark, rel=0.02)
    assert learned.x0_mm == pytest.approx(truth.x0_mm, abs=1.0)
    assert learned.distance_mm == pytest.approx(truth.distance_mm, rel=0.03)


def test_frames_with_no_block_off_the_axis_teach_nothing_and_say_why() -> None:
    truth = FaceModel(dark=0.57, x0_mm=0.0, distance_mm=1480.0)
    with pytest.raises(VisionError, match="off the camera's axis"):
        learn_face_model(_square_samples(truth, [-22.0, 0.0, 22.0] * 3))
    with pytest.raises(VisionError, match="at least 6"):
        learn_face_model(_square_samples(truth, [165.0]))
