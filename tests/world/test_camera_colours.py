"""Blocks of any colour render; the ruler on the table's front changes nothing else in a frame."""

from __future__ import annotations

import numpy as np

from petri_imitation.world.camera import Camera, CameraCalibration, RulerMarks
from petri_imitation.world.layout import BLOCKS, BlockSpec
from petri_imitation.world.physics import BlockWorld

SPECS = dict(BLOCKS) | {
    "yellow": BlockSpec("yellow", 40.0, 40.0, (220, 200, 30)),
    "purple": BlockSpec("purple", 40.0, 40.0, (140, 40, 200)),
    "cyan": BlockSpec("cyan", 40.0, 40.0, (30, 170, 190)),
}


def test_a_fourth_and_fifth_colour_render_with_their_own_colour_and_mask() -> None:
    world = BlockWorld({"yellow": -160.0, "red": -100.0, "cyan": 0.0, "blue": 100.0, "purple": 200.0}, specs=SPECS)
    world.settle(1.0)
    frame = Camera(perturb=0.0).render(world)
    cal = CameraCalibration()
    assert set(frame.block_masks) == set(world.blocks)
    for name, block in world.blocks.items():
        mask = frame.block_masks[name]
        vs, us = np.nonzero(mask)
        x_mm, _ = cal.to_mm(us.mean(), vs.mean())
        assert abs(float(x_mm) - block.pose().x_mm) <= cal.mm_per_px
        inner = frame.image[mask].astype(float)
        assert np.abs(np.median(inner, axis=0) - np.array(block.spec.rgb)).max() <= 2.0


def test_the_ruler_only_marks_the_table_front() -> None:
    world = BlockWorld({"red": -100.0, "blue": 100.0})
    plain = Camera(perturb=0.0, ruler=None).render(world).image.astype(int)
    marked = Camera(perturb=0.0).render(world).image.astype(int)
    changed_rows = np.flatnonzero(np.any(plain != marked, axis=(1, 2)))
    top = CameraCalibration().table_top_v
    assert changed_rows.size and changed_rows.min() > top
    ruler = RulerMarks()
    changed_columns = np.flatnonzero(np.any(plain != marked, axis=(0, 2)))
    expected_u = CameraCalibration().to_px(np.array(ruler.positions_mm()), 0.0)[0]
    visible = expected_u[(expected_u > 0) & (expected_u < 319)]
    assert all(np.min(np.abs(changed_columns - u)) <= 1.0 for u in visible)
    assert all(np.min(np.abs(visible - u)) <= 2.5 for u in changed_columns)
    assert len(changed_columns) <= 5 * len(visible)  # a 2 mm mark and its anti-aliased fringe
