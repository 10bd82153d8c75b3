"""The robot's own calibration agrees with the camera's true one, with the camera's perturbations on.

Tolerances: origin column within 0.25 px, table-top row within 0.5 px (1 px when the true
origin lies between rows, as for_size(200, 150) puts it), scale within 0.3%.
"""

from __future__ import annotations

import numpy as np
import pytest

from petri_imitation.vision.calibrate import calibrate_from_ruler
from petri_imitation.vision.errors import VisionError
from petri_imitation.vision.perceiver import CameraPerceiver
from petri_imitation.world.camera import Camera, CameraCalibration
from petri_imitation.world.physics import BlockWorld

from .scripted import SPECS


@pytest.fixture(scope="module")
def world() -> BlockWorld:
    blocks = {"purple": -215.0, "yellow": -160.0, "red": -100.0, "blue": 100.0, "green": 165.0}
    w = BlockWorld(blocks, specs=SPECS, hand_start_mm=(170.0, 230.0))
    w.settle(1.0)
    return w


CAMERAS = {
    "default": (CameraCalibration(), 0.5),
    "shifted": (CameraCalibration(320, 240, 1.4, (150.3, 212.0)), 0.5),
    "fine": (CameraCalibration.for_size(640, 480), 0.5),
    "coarse": (CameraCalibration.for_size(200, 150), 1.0),
}


@pytest.mark.parametrize("name", list(CAMERAS))
def test_self_made_calibration_matches_the_camera(world: BlockWorld, name: str) -> None:
    truth, row_tolerance = CAMERAS[name]
    errors = []
    for seed in range(2):
        camera = Camera(truth, random_state=seed, perturb=1.0)
        for _ in range(8):
            made = calibrate_from_ruler(camera.render(world).image)
            errors.append(
                (
                    made.u0_px - truth.origin_px[0],
                    made.v0_px - truth.origin_px[1],
                    made.mm_per_px_x / truth.mm_per_px - 1,
                )
            )
    worst = np.abs(np.array(errors)).max(axis=0)
    assert worst[0] <= 0.25 and worst[1] <= row_tolerance and worst[2] <= 0.003, worst


def test_perceiver_calibrates_itself_and_maps_a_block_to_its_true_place(world: BlockWorld) -> None:
    camera = Camera(random_state=5)
    perceiver = CameraPerceiver().calibrate(camera.render(world).image)
    red = world.block("red").pose()
    u, v = camera.calibration.to_px(red.x_mm, red.y_mm)
    x, y = perceiver.calibration_.to_mm([float(u), float(v)])
    assert abs(x - red.x_mm) < 0.5 and abs(y - red.y_mm) < 1.0


def test_no_ruler_or_no_table_is_a_clear_error(world: BlockWorld) -> None:
    plain = Camera(ruler=None, perturb=0.0).render(world).image
    with pytest.raises(VisionError, match="ruler marks"):
        calibrate_from_ruler(plain)
    for blank in (np.zeros((240, 320, 3), np.uint8), np.full((240, 320, 3), 200, np.uint8)):
        with pytest.raises(VisionError, match="no table front"):
            calibrate_from_ruler(blank)
    with pytest.raises(VisionError, match="RGB image"):
        calibrate_from_ruler(np.zeros((240, 320), np.uint8))  # type: ignore[arg-type]
