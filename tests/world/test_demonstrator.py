"""The scripted demonstrator: both tasks end stable in the goal, taps, help beside a robot hand."""

from __future__ import annotations

import pytest

from petri_imitation.states import ObjectState
from petri_imitation.world import Demonstrator, Placement, WorldError, task, task_world, true_scene, true_states


@pytest.mark.parametrize(
    ("name", "order", "seed"), [("two_blocks", 0, 0), ("three_blocks", 0, 1), ("three_blocks", 1, 2)]
)
def test_tasks_end_stable_in_the_goal(name: str, order: int, seed: int) -> None:
    world = task_world(name)
    done = Demonstrator(world, random_state=seed).perform(name, order)
    assert done == task(name).orders()[order]
    assert world.is_stable() and world.held is None
    assert true_scene(world) == task(name).goal_scene()
    for truth in true_states(world).values():
        assert abs(truth.offset_mm) < 4.0 and abs(truth.angle_deg) < 1.0


def test_the_order_of_the_parallel_part_is_seeded_and_both_happen() -> None:
    firsts = set()
    for seed in range(4):
        world = task_world("three_blocks")
        firsts.add(Demonstrator(world, random_state=seed).perform("three_blocks")[0].block)
    assert firsts == {"red", "blue"}


def test_placement_noise_is_small_and_seeded() -> None:
    xs = []
    for seed in range(5):
        world = task_world("two_blocks")
        Demonstrator(world, random_state=seed).place(Placement("red", "C"))
        xs.append(world.block("red").pose().x_mm)
    assert max(abs(x) for x in xs) <= 3.0
    assert len({round(x, 3) for x in xs}) == 5


def _misaligned_green(offset_mm: float) -> tuple:
    world = task_world("three_blocks")
    human = Demonstrator(world, random_state=0)
    human.place(Placement("red", "CL"))
    human.place(Placement("blue", "CR"))
    human.place(Placement("green", "C", ("blue", "red")), offset_mm=offset_mm)
    return world, human


@pytest.mark.parametrize("offset_mm", [14.0, -10.0])
def test_tap_pushes_a_misaligned_block_into_alignment(offset_mm: float) -> None:
    world, human = _misaligned_green(offset_mm)
    before = true_states(world)["green"]
    assert not before.state.aligned and before.state.support == "blue+red"
    assert human.tap("green")
    after = true_scene(world)
    assert after == task("three_blocks").goal_scene()
    assert world.is_stable() and not world.hand.solid
    assert abs(true_states(world)["green"].offset_mm) < 3.0
    assert not human.tap("red"), "a block on the table has no support to be centred on"


def test_help_moves_a_block_while_another_hand_works() -> None:
    world = task_world("three_blocks")
    world.add_hand("robot", -170.0, 230.0, kind="robot")
    robot = Demonstrator(world, hand="robot", random_state=1, rest_mm=(-170.0, 230.0))
    human = Demonstrator(world, random_state=2)
    both_carry = []
    world.observers.append(lambda w: both_carry.append(w.hand.held == "blue" and w.hands["robot"].held == "red"))
    activity = human.help(Placement("blue", "CR"))
    robot.place(Placement("red", "CL"))  # steps the world; the human's help advances meanwhile
    assert any(both_carry), "the human carried blue while the robot carried red"
    assert world.run_until(lambda: activity.done, max_seconds=10.0)
    assert not world.controllers
    assert true_scene(world) == {
        "red": ObjectState("red", "CL"),
        "blue": ObjectState("blue", "CR"),
        "green": ObjectState("green", "R"),
    }


def test_grasping_a_block_held_by_another_hand_fails() -> None:
    world = task_world("two_blocks")
    world.add_hand("robot", -100.0, 20.0, kind="robot")
    assert world.grasp("red", "robot")
    with pytest.raises(WorldError, match="could not grasp"):
        Demonstrator(world, random_state=0).place(Placement("red", "C"))
    with pytest.raises(WorldError, match="orders 0..0"):
        Demonstrator(task_world("two_blocks")).perform("two_blocks", order=3)


def test_unstacking_undoes_the_two_block_task() -> None:
    world = task_world("two_blocks")
    human = Demonstrator(world, random_state=5)
    human.perform("two_blocks")
    human.place(Placement("blue", "R"))  # lifts blue off red
    human.place(Placement("red", "L"))
    assert true_scene(world) == task("two_blocks").initial_scene()


@pytest.mark.parametrize("angle_deg", [90.0, -90.0])
def test_a_block_picked_up_tilted_is_set_down_the_way_it_rests(angle_deg: float) -> None:
    import math

    from petri_imitation.world import BlockWorld

    world = BlockWorld({"red": 100.0, "blue": 165.0})
    world.add_block("green", 0.0, 60.0, angle_rad=math.radians(angle_deg))  # a bar standing on its end
    world.settle(3.0)
    assert not true_states(world)["green"].state.aligned, "the setup must start tilted"
    Demonstrator(world, random_state=0).place(Placement("green", "L"))
    world.settle(2.0)
    green = true_states(world)["green"]
    assert green.state == ObjectState("green", "L", "table", aligned=True)
    assert abs(math.remainder(world.block("green").pose().angle_rad, math.pi)) < math.radians(2.0)


def test_the_plan_of_filmed_demonstrations_cycles_the_orders_with_its_seeds() -> None:
    """The one seeding scheme of filmed demonstrations in 2D and 3D: scene and camera ``seed * 1000 + k``,
    person ``+ 500``, ``orders[k % len(orders)]``."""
    from petri_imitation.world.demonstrator import demonstration_seeds

    orders = task("three_blocks").orders()
    plan = demonstration_seeds(orders, demos=3, seed=2)
    assert [(s, p) for s, p, _ in plan] == [(2000, 2500), (2001, 2501), (2002, 2502)]
    assert [o for _, _, o in plan] == [orders[0], orders[1], orders[0]]
    with pytest.raises(WorldError, match="demos must be at least 1"):
        demonstration_seeds(orders, demos=0, seed=0)
    with pytest.raises(WorldError, match="no order"):
        demonstration_seeds([], demos=1, seed=0)
