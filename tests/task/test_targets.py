"""Actions from percepts: the wrist turn a watched correction asks for."""

from __future__ import annotations

import pytest

from petri_imitation.task.targets import righting_turn_deg


@pytest.mark.parametrize(
    ("end_tilt", "seen_tilt", "turn"),
    [(0.0, 90.0, -90.0), (0.0, -90.0, 90.0 - 180.0), (0.0, 30.0, -30.0), (0.0, -60.0, 60.0), (10.0, -85.0, -85.0)],
)
def test_the_turn_is_the_nearest_that_gives_the_watched_end_tilt(end_tilt: float, seen_tilt: float,
                                                                 turn: float) -> None:
    assert righting_turn_deg({"kind": "dmp", "end_tilt_deg": end_tilt}, seen_tilt) == pytest.approx(turn)


def test_no_turn_without_a_watched_tilt_or_a_seen_one() -> None:
    assert righting_turn_deg({"kind": "dmp"}, 45.0) == 0.0
    assert righting_turn_deg({"kind": "dmp", "end_tilt_deg": 0.0}, None) == 0.0
    assert righting_turn_deg(None, 45.0) == 0.0
