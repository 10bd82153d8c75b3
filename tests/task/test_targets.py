"""Actions from percepts: the wrist turn a watched correction asks for, table slots clear of neighbours."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from petri_imitation.embodiment.protocols import BlockView, Percept
from petri_imitation.states import TABLE, ObjectState
from petri_imitation.task.targets import place_target_mm, righting_turn_deg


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


def _percept(**centres: tuple[float, float]) -> Percept:
    """40 mm blocks centred at the given (x, y) mm."""
    return Percept({b: BlockView(b, None, centre_mm=c, size_mm=(40.0, 40.0), top_mm=c[1] + 20.0)
                    for b, c in centres.items()})


POSITIONS = SimpleNamespace(positions_mm={"L1": -23.0, "R1": 22.6})


def _table_x(percept: Percept, block: str, where: str) -> float:
    return float(place_target_mm(POSITIONS, percept, ObjectState(block, where, TABLE))[0])  # type: ignore[arg-type]


def test_a_slot_with_a_neighbour_reaching_in_moves_clear_of_it() -> None:
    # red was set out 6 mm right of L1: its right side at 3.0 mm is inside R1's slot (2.6 to 42.6)
    percept = _percept(red=(-17.0, 20.0), magenta=(-100.0, 100.0))
    x = _table_x(percept, "magenta", "R1")
    assert x - 20.0 >= 3.0 + 2.0 - 1e-9  # clear by the 2 mm gap
    assert x - 22.6 < 9.0  # still within reach of the learned position
    # from the other side, it moves left
    percept = _percept(blue=(15.0, 20.0), magenta=(-100.0, 100.0))
    assert _table_x(percept, "magenta", "L1") == pytest.approx(15.0 - 20.0 - 2.0 - 20.0)


def test_a_free_slot_a_block_above_it_or_the_block_itself_change_nothing() -> None:
    assert _table_x(_percept(red=(-60.0, 20.0), magenta=(22.6, 100.0)), "magenta", "R1") == pytest.approx(22.6)
    # a block high above the slot (carried, or on a tall tower) does not stand in the slot
    assert _table_x(_percept(red=(10.0, 120.0), magenta=(-100.0, 20.0)), "magenta", "R1") == pytest.approx(22.6)


def test_no_shift_when_squeezed_from_both_sides_or_too_far() -> None:
    both = _percept(red=(-17.0, 20.0), blue=(62.0, 20.0), magenta=(-100.0, 100.0))
    assert _table_x(both, "magenta", "R1") == pytest.approx(22.6)
    far = _percept(red=(5.0, 20.0), magenta=(-100.0, 100.0))  # would need 24 mm: the monitor sees what happens
    assert _table_x(far, "magenta", "R1") == pytest.approx(22.6)
