"""Tracking and stillness on a real demonstrator episode of the world, against the world's truth."""

from __future__ import annotations

import numpy as np
import pytest

from petri_imitation.vision.calibration import as_calibration
from petri_imitation.vision.features import SegmentationParams, colour_model, extract_features
from petri_imitation.vision.stillness import still_frames
from petri_imitation.vision.tracking import track_moving_block
from petri_imitation.world.camera import Camera
from petri_imitation.world.demonstrator import Demonstrator, task_world
from petri_imitation.world.episode import EpisodeRecorder
from petri_imitation.world.layout import BLOCKS, task


@pytest.fixture(scope="module")
def episode() -> tuple:
    world = task_world("two_blocks")
    camera = Camera(random_state=4)
    demonstrator = Demonstrator(world, random_state=4, pause_s=0.5)
    with EpisodeRecorder(world, camera) as recorder:
        demonstrator.run(demonstrator.pause_script())
        demonstrator.place(task("two_blocks").steps[0][0])
        demonstrator.run(demonstrator.pause_script())
    colours = [colour_model(name, spec.rgb) for name, spec in BLOCKS.items()]  # the test knows the colours
    return recorder.episode, [extract_features(frame.image, as_calibration(camera.calibration), colours,
                                               SegmentationParams())
                              for frame in recorder.episode.frames]


def test_the_carried_block_is_tracked_in_mm(episode: tuple) -> None:
    recorded, features = episode
    track = track_moving_block(features, dt_s=1 / recorded.fps)
    assert track.block == "red"
    truth = recorded.block_track_mm("red")
    seen = track.seen
    assert seen.mean() > 0.7
    error = np.linalg.norm(track.xy_mm[seen] - truth[seen], axis=1)
    assert np.median(error) < 1.5 and error.max() < 6.0
    assert truth[-1, 0] == pytest.approx(track.xy_mm[-1, 0], abs=1.5), "it ends at the centre"


def test_still_frames_agree_with_the_world_at_rest(episode: tuple) -> None:
    recorded, features = episode
    detected = still_frames(features, window=2)
    resting = np.array(recorded.still) & np.array([not any(t.held for t in truth.values()) for truth in recorded.truth])
    agree = detected[1:] == resting[1:]
    assert agree.mean() > 0.85
    late = np.flatnonzero(detected & ~np.array(recorded.still))
    assert len(late) <= 1, "still while a block moves: at most the frame the grasp starts (it has hardly moved)"
