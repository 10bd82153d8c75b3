"""PN training (5.2.1) and merging (5.2.2) over symbolic observations of the thesis's tasks."""

from __future__ import annotations

import numpy as np
import pytest

from petri_imitation.analysis import p_semiflows, reachability_graph
from petri_imitation.petrinet.errors import NotEnabledError
from petri_imitation.states import ObjectState
from petri_imitation.task import Motion, Observation, TaskError, learn_task, merge_task_nets, train

from .helpers import demos


def _graph(task):
    g = reachability_graph(task.net)
    assert g.complete
    return g


def test_two_blocks_from_one_demonstration() -> None:
    task = train(demos("two_blocks"))
    net = task.net
    assert set(net.place_ids) == {"red_L_table", "blue_R_table", "red_C_table", "blue_C_red"}
    assert net.transition_ids == ("t1", "t2")
    assert net.preset("t1") == {"red_L_table": 1} and net.postset("t1") == {"red_C_table": 1}
    # stacking blue on red: red's state is a self-loop of t2
    assert net.preset("t2") == {"blue_R_table": 1, "red_C_table": 1}
    assert net.postset("t2") == {"blue_C_red": 1, "red_C_table": 1}
    assert net.transition("t2").meta["action"] == "RLt" and net.transition("t1").meta["action"] == "LR"
    assert task.goal == ("blue_C_red", "red_C_table")
    g = _graph(task)
    assert g.n_states == 3
    assert [task.is_goal(g.marking(int(i))) for i in g.dead_states()] == [True]
    # the order cannot be broken: blue cannot go onto red before red is at the centre
    with pytest.raises(NotEnabledError):
        net.fire(net.initial_marking, "t2")


def test_two_blocks_several_demonstrations_give_the_same_net() -> None:
    one = train(demos("two_blocks"))
    several = train(demos("two_blocks") * 3)
    assert several.net.structurally_equal(one.net)
    assert several.net.transition("t1").meta["instances"] == 3


def test_three_blocks_from_both_orders() -> None:
    observations = demos("three_blocks")
    assert len(observations) == 2
    task = train(observations)
    net = task.net
    assert net.n_places == 6 and net.transition_ids == ("t1", "t2", "t3")
    assert net.transition("t1").meta["block"] == "red"  # as in the thesis: t1 moves the red block
    # t3 synchronises the two concurrent moves: its supports are self-loops
    assert set(net.preset("t3")) == {"green_R_table", "red_CL_table", "blue_CR_table"}
    assert set(net.postset("t3")) & set(net.preset("t3")) == {"red_CL_table", "blue_CR_table"}
    m0 = net.initial_marking
    assert net.enabled_transitions(m0) == ["t1", "t2"]
    assert net.is_enabled(net.fire(m0, "t1"), "t2") and net.is_enabled(net.fire(m0, "t2"), "t1")
    g = _graph(task)
    assert g.n_states == 5  # table 6.1: initial, after t1, after t2, after both, goal
    start, red, blue, goal = (["red_L_table", "blue_R_table", "green_R_table"], ["red_CL_table", "blue_R_table",
                              "green_R_table"], ["red_L_table", "blue_CR_table", "green_R_table"],
                              ["red_CL_table", "blue_CR_table", "green_C_blue+red"])
    both = ["red_CL_table", "blue_CR_table", "green_R_table"]
    expected = {frozenset(m) for m in (start, red, blue, both, goal)}
    assert {frozenset(g.marking(i).named()) for i in range(g.n_states)} == expected
    assert all(set(g.marking(i).named().values()) == {1} for i in range(g.n_states))
    dead = [int(i) for i in g.dead_states()]
    assert len(dead) == 1 and task.is_goal(g.marking(dead[0]))
    # one token per block in every reachable marking, and a P-semiflow per block says why
    for i in range(g.n_states):
        scene = task.scene(g.marking(i))
        assert sorted(scene) == ["blue", "green", "red"]
    flows = p_semiflows(net)
    supports = sorted(sorted(f.support) for f in flows.semiflows)
    assert len(supports) == 3 and all(len({task.state_of(p).block for p in s}) == 1 for s in supports)


def test_merging_separate_nets_equals_incremental_training() -> None:
    observations = demos("three_blocks")
    assert learn_task(observations).net.structurally_equal(train(observations).net)
    merged = merge_task_nets([train([o]) for o in reversed(observations)])
    # ids follow the first net given (blue first), the structure is the same up to renaming
    assert merged.net.transition("t1").meta["block"] == "blue"
    assert merged.net.n_places == 6 and merged.net.n_transitions == 3
    assert _graph(merged).n_states == 5


def test_every_observed_state_is_one_place_looked_up_among_all() -> None:
    task = train(demos("three_blocks") + demos("three_blocks", [1]))
    meanings = [row["meaning"] for row in task.place_rows()]
    assert len(meanings) == len(set(meanings)) == 6
    assert "green block on blue+red at C" in meanings
    assert [row["place"] for row in task.place_rows()] == [f"p{k}" for k in range(1, 7)]


def test_bad_observations_are_refused_with_the_step_named() -> None:
    red_l, red_c = ObjectState("red", "L"), ObjectState("red", "C")
    blue_r, blue_c = ObjectState("blue", "R"), ObjectState("blue", "CR")
    traj = np.array([[0.0, 0.0], [10.0, 5.0]])
    with pytest.raises(TaskError, match="motion 0 moves 'red'.*blue"):
        Observation(({"red": red_l, "blue": blue_r}, {"red": red_c, "blue": blue_c}), (Motion("red", traj),))
    with pytest.raises(TaskError, match="scenes = motions \\+ 1"):
        Observation(({"red": red_l},), (Motion("red", traj),))
    with pytest.raises(TaskError, match="shape"):
        Motion("red", np.zeros((3, 3)))
    first = Observation(({"red": red_l}, {"red": red_c}), (Motion("red", traj),), name="a")
    other = Observation(({"red": red_c}, {"red": red_l}), (Motion("red", traj[::-1]),), name="b")
    with pytest.raises(TaskError, match="b ends in"):
        train([first, other])
    with pytest.raises(TaskError, match="no observations"):
        train([])


def test_reading_an_unknown_state_names_it() -> None:
    task = train(demos("two_blocks"))
    scene = {"red": ObjectState("red", "C"), "blue": ObjectState("blue", "C", "red", aligned=False)}
    reading = task.read(scene)
    assert not reading.known and [s.describe() for s in reading.unplaced] == ["blue block on red at C, misaligned"]
    with pytest.raises(TaskError, match="not an ObjectState of block 'red'"):
        task.read({"red": ObjectState("blue", "C")})
