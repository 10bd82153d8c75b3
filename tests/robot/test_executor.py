"""Executing planned hand trajectories with the NAO arm in the pymunk block world."""

from __future__ import annotations

import numpy as np
import pytest

from petri_imitation.robot import ExecutionError
from petri_imitation.robot.executor import Execution, NaoRobot
from petri_imitation.robot.kinematics import ArmSide, NaoArm
from petri_imitation.robot.placement import TablePlacement
from petri_imitation.states import ObjectState
from petri_imitation.world.hand_motion import HandTrajectory, carry_trajectory
from petri_imitation.world.layout import BLOCKS, location_x, task
from petri_imitation.world.physics import BlockWorld
from petri_imitation.world.truth import OFFSET_TOLERANCE_MM, true_scene, true_states


def _stack_blue_on_red(placement: TablePlacement) -> tuple[BlockWorld, Execution, HandTrajectory]:
    """Carry blue from R onto red at C, the same seeded plan whatever the placement."""
    world = BlockWorld({"red": 0.0, "blue": 100.0})
    world.settle()
    plan = carry_trajectory((100.0, 20.0), (0.0, 60.0), dt_s=world.dt_s, random_state=1)
    execution = NaoRobot(placement).execute(world, plan, grasp="blue", release=True)
    world.settle()
    return world, execution, plan


def _assert_within_limits(side: ArmSide, execution: Execution, dt_s: float) -> None:
    arm = NaoArm(side)
    assert np.all(execution.joints >= arm.lower) and np.all(execution.joints <= arm.upper)
    steps = np.abs(np.diff(execution.joints, axis=0))
    assert np.all(steps <= arm.max_velocity * dt_s + 1e-12)


def test_a_reachable_plan_is_followed_within_1_mm_and_the_block_lands_aligned() -> None:
    world, execution, plan = _stack_blue_on_red(TablePlacement())
    assert execution.side == "right" and execution.grasped == "blue" and execution.released == "blue"
    run = np.array([p == "run" for p in execution.phase])
    assert run.sum() == len(plan.times_s) - 1
    assert execution.error_mm[run].max() < 1.0
    assert execution.limit_hits()["unreached"] == 0
    assert np.abs(execution.off_plane_mm[run]).max() < 1.0  # (the lead-in from rest swings out of the plane)
    _assert_within_limits("right", execution, world.dt_s)
    assert true_scene(world)["blue"] == ObjectState("blue", "C", "red", aligned=True)


@pytest.mark.parametrize(
    ("midline_x_mm", "support", "aligned"),
    [(30.0, "red", False), (60.0, "table", True)],
    ids=["misaligned-on-red", "falls-off-red"],
)
def test_joint_limits_make_the_placement_land_off_centre_in_the_world(
    midline_x_mm: float, support: str, aligned: bool
) -> None:
    """The robot stands further right: the right arm's shoulder roll cannot bring blue over red's centre."""
    world, execution, _ = _stack_blue_on_red(TablePlacement(midline_x_mm=midline_x_mm))
    hits = execution.limit_hits()
    assert hits["unreached"] > 0 and hits["at_joint_limit"] > 0
    dx, _ = execution.final_error_mm
    assert dx > OFFSET_TOLERANCE_MM  # released to the right of the plan's end
    _assert_within_limits("right", execution, world.dt_s)
    blue = true_states(world)["blue"]
    assert blue.state.support == support and blue.state.aligned == aligned
    assert blue.x_mm > OFFSET_TOLERANCE_MM  # physics settled it where the arm let go, not where the plan said


def test_velocity_limits_make_the_hand_lag_behind_a_jump() -> None:
    world = BlockWorld({"red": -100.0})
    robot = NaoRobot()
    plan = np.array([[100.0, 60.0], [100.0, 60.0], [150.0, 150.0]])  # 100 mm in one 4 ms step
    execution = robot.execute(world, plan)
    assert execution.velocity_limited.any()
    first_after_jump = next(i for i, t in enumerate(execution.planned_mm) if t[0] == 150.0)
    assert execution.error_mm[first_after_jump] > 10.0
    assert execution.error_mm[-1] <= 1.0  # the arrival phase waits for the arm
    _assert_within_limits("right", execution, world.dt_s)
    assert world.hands["robot_right"].position_mm == pytest.approx(tuple(execution.achieved_mm[-1]))


def test_a_block_out_of_reach_is_not_grasped() -> None:
    world = BlockWorld({"blue": 280.0})
    world.settle()
    execution = NaoRobot().execute(world, [[280.0, 20.0], [200.0, 100.0]], grasp="blue", max_wait_s=0.3)
    assert execution.grasp_failed and execution.grasped is None
    assert not execution.reached[0]
    world.settle()
    assert world.block("blue").pose().x_mm == pytest.approx(280.0, abs=1.0)


def test_the_left_arm_takes_plans_that_start_left_and_keeps_its_joints() -> None:
    world = BlockWorld({"red": -100.0})
    world.settle()
    robot = NaoRobot()
    plan = carry_trajectory((-100.0, 20.0), (-22.0, 20.0), dt_s=world.dt_s, random_state=2)
    execution = robot.execute(world, plan, grasp="red", release=True)
    assert execution.side == "left"
    np.testing.assert_array_equal(robot.joints["left"], execution.joints[-1])
    world.settle()
    assert true_scene(world)["red"] == ObjectState("red", "CL", "table")


def test_bad_plans_are_named() -> None:
    world = BlockWorld({"red": 0.0})
    robot = NaoRobot()
    with pytest.raises(ExecutionError, match=r"shape \(T, 2\)"):
        robot.execute(world, np.zeros((4, 3)))
    with pytest.raises(ExecutionError, match="non-finite"):
        robot.execute(world, [[0.0, 1.0], [np.nan, 2.0]])
    with pytest.raises(ExecutionError, match="increasing"):
        robot.execute(world, [[0.0, 1.0], [1.0, 2.0]], times_s=[0.0, 0.0])
    with pytest.raises(ExecutionError, match="side"):
        robot.execute(world, [[0.0, 1.0]], side="middle")
    with pytest.raises(ExecutionError, match="lacks the block world's"):
        robot.execute(object(), [[0.0, 1.0]])  # type: ignore[arg-type]


def _robot_does_three_blocks(placement: TablePlacement) -> tuple[BlockWorld, list[Execution]]:
    """The robot carries red to CL, blue to CR, green onto both at C (one carry plan per placement)."""
    three = task("three_blocks")
    world = BlockWorld(dict(three.initial_x_mm))
    world.settle()
    robot = NaoRobot(placement)
    executions = []
    for i, step in enumerate(three.orders()[1]):  # blue first, then red, then green
        start = world.block(step.block).pose()
        under = max((world.top_mm(other) for other in step.onto), default=0.0)
        goal = (location_x(step.location), under + BLOCKS[step.block].height_mm / 2)
        plan = carry_trajectory((start.x_mm, start.y_mm), goal, dt_s=world.dt_s, random_state=i, clearance_mm=5.0)
        executions.append(robot.execute(world, plan, grasp=step.block, release=True))
        world.settle()
    return world, executions


def test_the_robot_performs_the_three_block_task_with_both_arms() -> None:
    world, executions = _robot_does_three_blocks(TablePlacement())
    assert [e.side for e in executions] == ["right", "left", "right"]
    assert all(e.limit_hits()["unreached"] == 0 for e in executions)
    assert true_scene(world) == task("three_blocks").goal_scene()


def test_shifted_robot_sets_green_down_misaligned_like_the_thesis_unknown_error() -> None:
    """Thesis 6.2.2: the NAO's joint limits spoiled the green block's placement on red and blue."""
    world, executions = _robot_does_three_blocks(TablePlacement(midline_x_mm=40.0))
    scene = true_scene(world)
    goal = task("three_blocks").goal_scene()
    assert scene["red"] == goal["red"] and scene["blue"] == goal["blue"]  # both within reach
    assert executions[-1].limit_hits()["unreached"] > 0
    assert scene["green"].support == "blue+red" and not scene["green"].aligned


def test_the_wrist_turns_a_held_block_over_the_plan_and_refuses_a_turn_past_its_range() -> None:
    import math

    world = BlockWorld({"red": 0.0})
    world.add_block("blue", 100.0)
    world.settle()
    world.block("blue").body.angle = math.radians(30.0)  # knocked to a 30 degree tilt just before the grasp
    plan = carry_trajectory((100.0, 20.0), (0.0, 60.0), dt_s=world.dt_s, random_state=1)
    robot = NaoRobot(TablePlacement())
    execution = robot.execute(world, plan, grasp="blue", release=True, turn_rad=math.radians(-30.0))
    world.settle()
    assert execution.grasped == "blue"
    assert abs(math.remainder(world.block("blue").pose().angle_rad, math.pi / 2)) < math.radians(3.0)
    assert true_scene(world)["blue"] == ObjectState("blue", "C", "red", aligned=True)
    with pytest.raises(ExecutionError, match="beyond the right WristYaw's range"):
        robot.follower(world, plan, side="right", turn_rad=4.0)


def test_settle_holds_the_block_at_its_place_before_letting_go() -> None:
    """With ``settle_s`` the hand stays at the last point that long once there, then releases."""
    runs = {}
    for settle in (0.0, 0.3):
        world = BlockWorld({"red": 0.0, "blue": 100.0})
        world.settle()
        plan = carry_trajectory((100.0, 20.0), (0.0, 60.0), dt_s=world.dt_s, random_state=1)
        execution = NaoRobot().execute(world, plan, grasp="blue", release=True, settle_s=settle)
        arrival = np.array([p == "arrival" for p in execution.phase])
        runs[settle] = (execution, arrival.sum() * world.dt_s, world.dt_s)
        assert execution.released == "blue"
    assert runs[0.3][1] >= runs[0.0][1] + 0.3 - 2 * runs[0.3][2]
    with pytest.raises(ExecutionError, match="settle_s"):
        NaoRobot().follower(BlockWorld({"red": 0.0}), [[0.0, 60.0], [10.0, 60.0]], release=True, settle_s=2.0)
