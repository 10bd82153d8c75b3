"""A plan's task net in the robot's words: same structure, states renamed, bad names refused."""

from __future__ import annotations

import pytest

from petri_imitation.analysis import shortest_firing_sequence
from petri_imitation.planning.build import plan_from_pddl
from petri_imitation.planning.errors import PlanningError
from petri_imitation.planning.words import in_robot_words
from petri_imitation.states import ObjectState


@pytest.fixture(scope="module")
def stack3(blocks):
    planned = plan_from_pddl(blocks / "ipc2000-typed" / "domain.pddl", blocks / "nao_stack3.pddl", form="task")
    assert planned.task is not None
    return planned.task


COLOURS = {"a": "blue", "b": "green", "c": "red"}
SPOTS = {"L": "L2", "CL": "L1", "CR": "R1", "R": "R2"}
POSITIONS = {"L2": -98.0, "L1": -22.6, "R1": 21.6, "R2": 100.0}


def test_renamed_states_keep_the_structure(stack3):
    robot = in_robot_words(stack3, COLOURS, SPOTS, POSITIONS)
    net, old = robot.net, stack3.net
    assert net.transition_ids == old.transition_ids and len(net.arcs) == len(old.arcs)
    assert robot.state_of("green_R1_red") == ObjectState("green", "R1", "red")  # b on c at CR: green on red at R1
    assert robot.goal == ("blue_R1_green", "green_R1_red", "red_R1_table")
    assert robot.initial_scenes == (("blue_L2_table", "green_L1_table", "red_R1_table"),)
    assert robot.positions_mm == {"L1": -22.6, "L2": -98.0, "R1": 21.6}  # the positions the plan uses
    for tid in net.transition_ids:  # each transition moves the same block, renamed, with its PNP names
        assert net.transition(tid).meta["block"] == COLOURS[old.transition(tid).meta["block"]]
        assert net.transition(tid).meta["pnp"] == old.transition(tid).meta["pnp"]
    assert net.transition("t1").meta["pnp"] == ["pick-up_green", "stack_green_red"]
    # the same shortest plan: the renaming is an isomorphism
    found = shortest_firing_sequence(net, dict.fromkeys(robot.goal, 1))
    assert found.sequence == stack3.plan() == ["t1", "t2"]


def test_names_that_do_not_fit_are_refused(stack3):
    with pytest.raises(PlanningError, match="block 'c' of the plan has no name in the robot's words"):
        in_robot_words(stack3, {"a": "blue", "b": "green"}, SPOTS, POSITIONS)
    with pytest.raises(PlanningError, match="two blocks of the plan get the same name"):
        in_robot_words(stack3, {"a": "blue", "b": "blue", "c": "red"}, SPOTS, POSITIONS)
    with pytest.raises(PlanningError, match="spot 'CR' of the plan has no position"):
        in_robot_words(stack3, COLOURS, {"L": "L2", "CL": "L1"}, POSITIONS)
    with pytest.raises(PlanningError, match=r"spots \[.CL., .L.\] of the plan fall on one position"):
        in_robot_words(stack3, COLOURS, {**SPOTS, "CL": "L2"}, POSITIONS)
    with pytest.raises(PlanningError, match=r"the robot's positions \['R2'\] have no x"):
        in_robot_words(stack3, COLOURS, SPOTS, {"L2": -98.0, "L1": -22.6, "R1": 21.6})
