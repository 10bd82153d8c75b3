"""Monitoring and known-error recovery on the 3-block task net."""

from __future__ import annotations

import pytest

from petri_imitation.analysis import deadlocks, reachability_graph
from petri_imitation.recovery import classify_recovery, compare, recover_known
from petri_imitation.states import ObjectState
from petri_imitation.task import TaskError


def test_three_block_net_has_the_five_markings_and_one_dead(task, markings):
    net, goal, _ = task
    g = reachability_graph(net)
    assert g.n_states == 5 and g.complete
    assert {g.index_of(m) for m in markings.values()} == set(range(5))
    dead = deadlocks(net)
    assert dead.count == 1 and dead.marking == goal.tokens


def test_monitor_reads_a_scene_and_names_the_places_that_differ(three, markings):
    scene = three.task.scene(markings["m2"])  # blue moved instead of red
    report = compare(three.task, markings["m1"], scene, "t1")
    assert not report.ok
    assert set(report.missing) == {"red_CL_table", "blue_R_table"}
    assert set(report.unexpected) == {"red_L_table", "blue_CR_table"}
    assert "t1 failed" in report.describe()
    assert compare(three.task, markings["m1"], three.task.scene(markings["m1"]), "t1").ok


def test_the_codec_reads_states_without_a_place_and_blocks_not_seen(three):
    scene = dict(three.start)
    scene["red"] = ObjectState("red", "C", "table")
    reading = three.task.read(scene)
    assert not reading.known and reading.unplaced == (ObjectState("red", "C", "table"),)
    assert sum(reading.marking.tokens) == 2 and reading.missing == ()
    del scene["blue"]
    assert three.task.read(scene).missing == ("blue",)
    report = compare(three.task, three.task.net.initial_marking, scene)
    assert not report.ok and report.unseen == ("blue",) and "not seen: blue" in report.describe()
    with pytest.raises(TaskError, match="not an ObjectState of block 'blue'"):
        three.task.read({"blue": ObjectState("red", "L")})
    assert three.task.scene(three.task.read(three.start).marking) == three.start


@pytest.mark.parametrize(("observed", "kind"), [
    ("m0", "input_conditioning"), ("m2", "alternate_path"), ("m3", "forward"), ("m4", "forward"),
])
def test_every_other_valid_marking_after_t1_is_known_and_finishes(task, markings, observed, kind):
    net, goal, _ = task
    nominal = [markings[k] for k in ("m0", "m1", "m3", "m4")]
    result = recover_known(net, markings[observed], goal, nominal=nominal, step=0)
    assert result.known and result.kind == kind
    assert net.fire_sequence(markings[observed], result.plan)[-1] == goal


def test_backward_and_nominal_kinds():
    from petri_imitation.petrinet import Marking

    run = [Marking((i,)) for i in range(4)]
    assert classify_recovery(run, 1, Marking((0,))) == "backward"
    assert classify_recovery(run, 1, Marking((2,))) == "nominal"
    assert classify_recovery(run, 1, Marking((9,))) == "alternate_path"


def test_unreachable_marking_is_not_known(task):
    net, goal, _ = task
    # green on top while blue still at R: every place exists, the marking is not reachable
    m = net.marking({"red_CL_table": 1, "blue_R_table": 1, "green_C_blue+red": 1})
    result = recover_known(net, m, goal)
    assert not result.known and result.plan is None and "not a reachable" in result.reason
