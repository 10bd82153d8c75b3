"""check(): verdicts and witnesses on the thesis net, a task net, limits and errors."""

from __future__ import annotations

import numpy as np
import pytest

from petri_imitation.analysis import reachability_graph
from petri_imitation.logic import Checker, UnknownNameError, check, check_all, parse
from petri_imitation.petrinet import PetriNet, thesis_example_net

from .helpers import block_net, replay, replay_result


def test_thesis_net_examples():
    net = thesis_example_net()
    r = check(net, "AG EF (p3 + p4 + p5 >= 1)")
    assert r.verdict is True and r.complete and r.method == "ctl"
    # the goal p5 is reached in the end; t1 is fireable only before it
    r = check(net, "A G F fireable(t1)")
    assert r.verdict is False and r.method == "ltl"
    replay(net, r.witness)
    assert r.witness.kind == "lasso" and r.witness.cycle_transitions == []
    assert r.witness.markings[-1] == [0, 0, 0, 0, 1]
    r = check(net, "EF p5 >= 1")
    assert r.verdict is True and r.method == "on-the-fly" and len(r.witness.transitions) == 3
    replay(net, r.witness)
    r = check(net, "AG p1 + p3 + p5 <= 1")
    assert r.verdict is True and r.witness is None
    r = check(net, "AG p1 + p2 >= 1")
    assert r.verdict is False
    replay(net, r.witness)
    assert sum(r.witness.markings[-1][:2]) == 0
    assert check(net, "A F deadlock").verdict is True
    assert check(net, "bound(p3, p4)").verdict == 2
    assert check(net, "A (p1 >= 1 U p3 >= 1)").verdict is True
    assert check(net, "A[p1 >= 1 U p3 >= 1]").verdict is True


def test_ag_ef_counterexample_replays_with_its_reason():
    net = thesis_example_net()
    r = check(net, "AG EF p1 >= 1")  # once t1 fires, p1 is empty for good
    assert r.verdict is False
    replay(net, r.witness)
    assert r.witness.markings[-1][0] == 0


def test_upper_bound_witness_attains_it():
    net = thesis_example_net()
    r = check(net, "bound(p3, p4)")
    replay(net, r.witness)
    assert sum(r.witness.markings[-1][2:4]) == r.verdict == 2


def test_unknown_names_are_named():
    net = thesis_example_net()
    with pytest.raises(UnknownNameError) as info:
        check(net, "AG p9 >= 1")
    assert "p9" in str(info.value) and info.value.name == "p9"
    with pytest.raises(UnknownNameError) as info:
        check(net, "EF fireable(t7)")
    assert "'t7'" in str(info.value) and info.value.kind == "transition"
    with pytest.raises(UnknownNameError) as info:
        check(block_net(), "EF on(green, purple)")
    assert "on(green, purple)" in str(info.value) and info.value.kind == "fact"


def test_task_net_facts():
    net = block_net()
    r = check(net, "EF (on(green, red) and on(red, blue))")
    assert r.verdict is True
    replay(net, r.witness)
    assert r.witness.transitions == ["pick_red", "red_on_blue", "pick_green", "green_on_red"]
    # the same place through each accepted fact format, whitespace ignored
    assert check(net, "AG (on(red,blue) -> not on(red, table))").verdict is True
    assert check(net, "AG not (holding(green) and holding(red))").verdict is True
    assert check(net, "AG EF goal").verdict is True
    assert check(net, "AG (deadlock -> goal)").verdict is True
    assert check(net, "A F goal").verdict is False  # red can be put back forever
    r = check(net, "A F goal")
    replay(net, r.witness)
    assert r.witness.kind == "lasso" and r.witness.cycle_transitions
    assert check(net, "E F G goal").verdict is True
    assert check(net, "handempty").verdict is True  # a fact without arguments


def test_limits_give_unknown_not_a_guess():
    net = PetriNet()
    net.add_place("p")
    net.add_transition("gen")
    net.add_arc("gen", "p")
    r = check(net, "AG p <= 100000", max_states=50)
    assert r.verdict is None and not r.complete
    r = check(net, "EF p >= 10", max_states=50)
    assert r.verdict is True and r.complete
    replay(net, r.witness)
    r = check(net, "AG EF p = 0", max_states=50)
    assert r.verdict is None and r.complete is False and r.stop_reason == "max_states"


def test_check_all_shares_one_graph():
    net = thesis_example_net()
    out = check_all(net, {"a": "EF p5 >= 1", "b": "AG p5 = 0", "c": "bound(p5)"})
    assert [out[k].verdict for k in "abc"] == [True, False, 1]
    for r in out.values():
        replay_result(net, r)


def test_deadlock_readings_differ_only_where_documented():
    net = thesis_example_net()
    g = reachability_graph(net)
    mcc = Checker(net, graph=g)
    stutter = Checker(net, graph=g, deadlock="stutter")
    maximal = Checker(net, graph=g, deadlock="maximal")
    # at the dead marking (0,0,0,0,1): CTL EX is false unless stuttering
    f = "AG (deadlock -> EX p5 >= 1)"
    assert (mcc.check(f).verdict, stutter.check(f).verdict, maximal.check(f).verdict) == (False, True, False)
    # LTL: X at the end of a finite path is strong under "maximal", a stutter step otherwise
    g_ = "A F (deadlock and X deadlock)"
    assert (mcc.check(g_).verdict, stutter.check(g_).verdict, maximal.check(g_).verdict) == (True, True, False)


def test_nested_ltl_under_ctl():
    net = block_net()
    # from every reachable marking some path reaches the goal and keeps it
    r = check(net, "AG E F G goal")
    assert r.verdict is True
    c = Checker(net)
    from petri_imitation.logic.atoms import bind

    sat = c.sat(bind(net, parse("E F G goal")))
    assert sat.shape == (c.graph.n_states,) and sat.all()
    # and the CTL reading of the same question agrees
    assert np.array_equal(sat, c.sat(bind(net, parse("EF EG goal"))))


def test_ltl_and_ctl_readings_are_settled_by_syntax_and_equivalents_agree():
    from petri_imitation.logic import check, parse
    from petri_imitation.petrinet import PetriNet

    net = PetriNet("dead")  # the initial marking is dead
    net.add_place("p1")
    net.add_transition("t")
    net.add_arc("p1", "t")
    assert parse("X false") == parse("A X false") != parse("AX false")
    for mode in ("mcc", "maximal", "stutter"):
        v = {f: check(net, f, deadlock=mode).verdict
             for f in ("X false", "A X false", "A (X false or false)", "E X true", "E (X true and X true)",
                       "AX false", "not EX true", "EX true", "not AX false")}
        assert all(type(x) is bool for x in v.values()), v  # decided: `is` below cannot pass on two Nones
        assert v["X false"] is v["A X false"] is v["A (X false or false)"] is False  # LTL: no next step
        assert v["E X true"] is v["E (X true and X true)"]  # LTL equivalents
        assert v["AX false"] is v["not EX true"] and v["EX true"] is v["not AX false"]  # CTL duals


def test_reachability_on_an_incomplete_graph_is_decided_only_by_a_state_found():
    net = PetriNet()
    net.add_place("p")
    net.add_transition("gen")
    net.add_arc("gen", "p")
    checker = Checker(net, max_states=50, on_the_fly=False)  # the graph is built first, and stops at 50 states
    found = checker.check("EF p >= 10")
    assert found.verdict is True and found.complete and found.method == "on-the-fly"
    assert found.stop_reason == "max_states" and found.witness.transitions == ["gen"] * 10
    replay(net, found.witness)
    broken = checker.check("AG p <= 20")
    assert broken.verdict is False and broken.complete and broken.method == "on-the-fly"
    assert broken.witness.markings[-1] == [21]
    for unknown in ("EF p >= 1000", "AG p <= 1000"):  # nothing seen decides it
        r = checker.check(unknown)
        assert r.verdict is None and not r.complete and r.stop_reason == "max_states"
