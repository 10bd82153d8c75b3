"""Hand trajectories: ends, timing, smoothness, seeded variation, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from petri_imitation.world import WorldError, carry_trajectory, minimum_jerk_profile, reach_trajectory
from petri_imitation.world.layout import TASKS, nearest_location, task

DT = 1 / 240


def test_minimum_jerk_profile_ends_and_symmetry() -> None:
    tau = np.linspace(0, 1, 101)
    s = minimum_jerk_profile(tau)
    assert s[0] == 0 and s[-1] == pytest.approx(1)
    assert np.all(np.diff(s) >= 0)
    np.testing.assert_allclose(s + s[::-1], 1.0, atol=1e-12)


def test_carry_starts_ends_and_rests_at_both_ends_only() -> None:
    traj = carry_trajectory((-100, 20), (0, 60), dt_s=DT, random_state=3)
    np.testing.assert_allclose(traj.positions_mm[0], (-100, 20))
    np.testing.assert_allclose(traj.positions_mm[-1], (0, 60))
    np.testing.assert_allclose(np.diff(traj.times_s), DT)
    speed = traj.speeds_mm_s()
    assert speed[0] < 5 and speed[-1] < 5
    middle = speed[len(speed) // 10 : -len(speed) // 10]
    assert middle.min() > 10, "a carry must not stop halfway"
    peak = np.argmax(speed) / len(speed)
    assert 0.3 < peak < 0.7, "bell-shaped speed"


def test_carry_lifts_above_both_ends_and_never_below_start() -> None:
    traj = carry_trajectory((-100, 20), (100, 20), dt_s=DT, random_state=0, clearance_mm=50)
    y = traj.positions_mm[:, 1]
    assert y.max() > 20 + 30
    assert y.min() >= 20 - 1e-9
    # the hand leaves vertically: the first millimetres of travel are mostly upward
    first = traj.positions_mm[len(y) // 10] - traj.positions_mm[0]
    assert abs(first[1]) > abs(first[0])


def test_seeds_vary_the_stroke_and_repeat() -> None:
    a = carry_trajectory((0, 20), (100, 20), dt_s=DT, random_state=1)
    b = carry_trajectory((0, 20), (100, 20), dt_s=DT, random_state=1)
    c = carry_trajectory((0, 20), (100, 20), dt_s=DT, random_state=2)
    np.testing.assert_array_equal(a.positions_mm, b.positions_mm)
    assert a.duration_s != c.duration_s or not np.array_equal(a.positions_mm, c.positions_mm)
    durations = {round(carry_trajectory((0, 20), (100, 20), dt_s=DT, random_state=s).duration_s, 3) for s in range(8)}
    assert len(durations) > 4


def test_reach_comes_down_onto_the_goal() -> None:
    traj = reach_trajectory((0, 150), (-100, 20), dt_s=DT, random_state=0)
    np.testing.assert_allclose(traj.positions_mm[-1], (-100, 20))
    tail = traj.positions_mm[-len(traj.times_s) // 8 :]
    assert np.ptp(tail[:, 0]) < np.ptp(tail[:, 1]) + 1e-6


@pytest.mark.parametrize(
    "kwargs",
    [{"start_mm": (0, np.nan)}, {"start_mm": (0, 1, 2)}, {"dt_s": 0.0}, {"dt_s": 1.0}],
)
def test_bad_input_is_named(kwargs: dict) -> None:
    args = {"start_mm": (0, 0), "goal_mm": (10, 0), "dt_s": DT} | kwargs
    with pytest.raises(WorldError):
        carry_trajectory(**args)


def test_layout_tasks_and_locations() -> None:
    assert nearest_location(-95) == "L" and nearest_location(-15) == "CL" and nearest_location(3) == "C"
    three = task("three_blocks")
    assert len(three.orders()) == 2
    goal = three.goal_scene()
    assert goal["green"].support == "blue+red" and goal["red"].location == "CL"
    assert task("two_blocks").goal_scene()["blue"].support == "red"
    assert set(TASKS) == {"two_blocks", "three_blocks"}
    with pytest.raises(WorldError, match="unknown task"):
        task("four_blocks")
    with pytest.raises(WorldError):
        nearest_location(float("nan"))


@settings(max_examples=40, deadline=None)
@given(
    start=st.tuples(st.floats(-200, 200), st.floats(0, 150)),
    goal=st.tuples(st.floats(-200, 200), st.floats(0, 150)),
    seed=st.integers(0, 2**16),
)
def test_any_carry_ends_where_asked_rests_at_both_ends_and_stays_above_its_lower_end(start, goal, seed) -> None:  # type: ignore[no-untyped-def]
    traj = carry_trajectory(start, goal, dt_s=DT, random_state=seed)
    np.testing.assert_allclose(traj.positions_mm[0], start, atol=1e-9)
    np.testing.assert_allclose(traj.positions_mm[-1], goal, atol=1e-9)
    assert traj.positions_mm[:, 1].min() >= min(start[1], goal[1]) - 1e-6
    assert traj.positions_mm[:, 1].max() >= max(start[1], goal[1]) + 5.0, "the hand lifts"
    speed = traj.speeds_mm_s()
    assert speed[0] < 2.0 and speed[-1] < 2.0
    assert traj.duration_s >= 0.8 - DT


def test_a_wrist_turn_is_done_as_the_carry_rises_and_never_goes_back() -> None:
    from petri_imitation.world.hand_motion import turn_shares

    path = carry_trajectory((100.0, 20.0), (0.0, 60.0), dt_s=1 / 240, random_state=3).positions_mm
    shares = turn_shares(path)
    apex = int(np.argmax(path[:, 1]))
    assert shares[0] == 0.0 and shares[-1] == 1.0 and np.all(np.diff(shares) >= 0)
    assert np.all(shares[apex:] == 1.0)  # turned before it comes down
    assert 0.0 < shares[apex // 2] < 1.0
    flat = np.column_stack([np.linspace(0, 50, 11), np.zeros(11)])
    assert np.allclose(turn_shares(flat), np.linspace(0, 1, 11))
