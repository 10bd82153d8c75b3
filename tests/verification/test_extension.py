"""The shared verification of a net and its extension: named checks, witness firing sequences,
the goal from paired or from all markings, uncontrollable transitions, one implementation for
recovery subnets and execution rules."""

from __future__ import annotations

import pytest

from petri_imitation.analysis import is_safe
from petri_imitation.petrinet import PetriNet
from petri_imitation.recovery import RecoveryError
from petri_imitation.recovery import verify_extension as recovery_verify
from petri_imitation.recovery.known import FAILURE_OUTCOME
from petri_imitation.verification import CHECKS, VerificationError, semiflows_extend, verify_extension


def chain() -> PetriNet:
    """p0 -t1-> p1 -t2-> p2 (the goal)."""
    net = PetriNet("chain")
    for p, n in (("p0", 1), ("p1", 0), ("p2", 0)):
        net.add_place(p, n)
    for t, a, b in (("t1", "p0", "p1"), ("t2", "p1", "p2")):
        net.add_transition(t)
        net.add_arc(a, t)
        net.add_arc(t, b)
    return net


def with_detour(back: bool, kind: str | None = None) -> PetriNet:
    """The chain with t3: p1 -> p3, and (``back``) t4: p3 -> p1."""
    net = chain()
    net.add_place("p3")
    net.add_transition("t3", meta={"kind": kind} if kind else None)
    net.add_arc("p1", "t3")
    net.add_arc("t3", "p3")
    if back:
        net.add_transition("t4")
        net.add_arc("p3", "t4")
        net.add_arc("t4", "p1")
    return net


def goal(net: PetriNet):
    return net.marking({"p2": 1})


def test_checks_are_named_and_a_dead_end_has_a_witness_sequence():
    old, new = chain(), with_detour(back=False)
    report = verify_extension(old, new, goal(old))
    assert tuple(report.checks) == CHECKS and not report.accepted
    # paired: every marking that could reach the goal still can (p1 still has t2) ...
    assert report.checks["goal_reachable"].held is True
    # ... but p3 is a new dead marking, reached by t1 t3
    dead = report.checks["no_new_deadlocks"]
    assert dead.held is False and dead.sequence == ["t1", "t3"] and dead.start == "initial"
    assert new.fire_sequence(new.initial_marking, dead.sequence)[-1].named() == {"p3": 1}
    assert report.refused_by is dead
    # from every reachable marking: the goal check fails too, with the same run
    everywhere = verify_extension(old, new, goal(old), goal_from="all")
    assert everywhere.checks["goal_reachable"].held is False
    assert everywhere.checks["goal_reachable"].sequence == ["t1", "t3"]
    assert everywhere.refused_by is everywhere.checks["goal_reachable"]


def test_a_way_back_is_accepted_and_uncontrollable_transitions_do_not_count():
    old = chain()
    assert verify_extension(old, with_detour(back=True), goal(old), goal_from="all").accepted
    # t4 the only way back, but uncontrollable: from p3 the robot cannot reach the goal
    report = verify_extension(old, with_detour(back=True), goal(old), goal_from="all",
                              uncontrollable=lambda net, t: t == "t4")
    assert report.checks["goal_reachable"].held is False and report.checks["goal_reachable"].sequence == ["t1", "t3"]
    assert report.checks["no_new_deadlocks"].detail.startswith("a new dead marking (no action enabled)")


def test_markings_the_goal_must_be_reached_from():
    old, new = chain(), with_detour(back=True)
    assert verify_extension(old, new, goal(old), from_markings=[new.marking({"p3": 1})]).accepted
    stranded = with_detour(back=False)
    report = verify_extension(old, stranded, goal(old), from_markings=[stranded.marking({"p3": 1})])
    assert report.checks["goal_reachable"].held is False
    assert report.checks["goal_reachable"].detail == "the goal cannot be reached from the marking {p3: 1}"
    with pytest.raises(VerificationError, match="goal_from must be one of paired, all"):
        verify_extension(old, new, goal(old), goal_from="some")


def test_recovery_uses_the_same_checks_with_failure_outcomes_uncontrollable():
    old = chain()
    failing = with_detour(back=True, kind=FAILURE_OUTCOME)  # t3: the action t2 failed; t4 a correction
    error = failing.marking({"p3": 1})
    report = recovery_verify(old, failing, goal(old), error)
    assert report.accepted, report.reasons
    assert report.checks["goal_reachable"].detail == ("from every marking that could reach it before and from "
                                                      "the error marking")
    shared = verify_extension(old, failing, goal(old), error,
                              uncontrollable=lambda net, t: net.transition(t).meta.get("kind") == FAILURE_OUTCOME)
    assert shared.to_dict() == report.to_dict()
    stuck = with_detour(back=False, kind=FAILURE_OUTCOME)
    refused = recovery_verify(old, stuck, goal(old), stuck.marking({"p3": 1}))
    assert refused.checks["goal_reachable"].detail == "the goal cannot be reached from the error marking"
    assert refused.checks["no_new_deadlocks"].sequence == ["t1", "t3"]
    with pytest.raises(RecoveryError, match="the goal marks places the net 'chain' does not have: p9"):
        recovery_verify(old, stuck, _stray(), None)


def _stray():
    net = PetriNet("stray")
    net.add_place("p9", 1)
    return net.marking({"p9": 1})


def ladder(stages: int) -> PetriNet:
    """A cycle of ``stages`` transitions s_i, each taking x_i and y_i and giving x_{i+1} and y_{i+1}:
    2**stages minimal P-semiflows (one place per stage), ``stages`` reachable markings."""
    net = PetriNet("ladder")
    for i in range(stages):
        for side in ("x", "y"):
            net.add_place(f"{side}{i}", 1 if i == 0 else 0)
    for i in range(stages):
        net.add_transition(f"s{i}")
        for side in ("x", "y"):
            net.add_arc(f"{side}{i}", f"s{i}")
            net.add_arc(f"s{i}", f"{side}{(i + 1) % stages}")
    return net


def with_pause(net: PetriNet, *, both_back: bool) -> PetriNet:
    """``net`` with a pause: ``stop`` takes x0 and y0 into ``paused``; ``resume`` gives them back
    (only x0 unless ``both_back``)."""
    new = net.copy()
    new.add_place("paused")
    new.add_transition("stop")
    new.add_transition("resume")
    for p in ("x0", "y0"):
        new.add_arc(p, "stop")
    new.add_arc("stop", "paused")
    new.add_arc("paused", "resume")
    new.add_arc("resume", "x0")
    if both_back:
        new.add_arc("resume", "y0")
    return new


def test_semiflows_are_decided_when_their_enumeration_runs_out_of_room():
    from petri_imitation.analysis import p_semiflows

    old = ladder(14)  # 16,384 minimal P-semiflows: more than the enumeration keeps
    assert not p_semiflows(old).complete
    goal_marking = old.marking({"x1": 1, "y1": 1})
    report = verify_extension(old, with_pause(old, both_back=True), goal_marking, goal_from="all")
    assert report.accepted, report.reasons
    check = report.checks["semiflows"]
    assert check.held is True and check.detail.startswith("every P-semiflow of the old net extends")
    # resume gives back x0 only: no semiflow with y0 survives; the witness is one, checked here
    broken = verify_extension(old, with_pause(old, both_back=False), goal_marking, goal_from="all")
    check = broken.checks["semiflows"]
    assert check.held is False and not broken.accepted
    flow = check.witness
    assert isinstance(flow, dict) and flow.get("y0", 0) > 0
    for t in old.transition_ids:  # an old semiflow: every old transition keeps its weighted sum
        assert sum(w * (old.postset(t).get(p, 0) - old.preset(t).get(p, 0)) for p, w in flow.items()) == 0
    assert check.detail.endswith("change its weighted sum: stop")


def with_fork(weight: int) -> PetriNet:
    """The chain with t3: p1 -> a + b and t4: a + b -> ``weight`` p1."""
    net = chain()
    for p in ("a", "b"):
        net.add_place(p)
    net.add_transition("t3")
    net.add_transition("t4")
    net.add_arc("p1", "t3")
    for p in ("a", "b"):
        net.add_arc("t3", p)
        net.add_arc(p, "t4")
    net.add_arc("t4", "p1", weight)
    return net


def test_semiflow_check_through_two_new_places_at_once():
    old = chain()
    kept = verify_extension(old, with_fork(1), goal(old)).checks["semiflows"]
    assert kept.held is True and "the weights of its 2 new places eliminated" in kept.detail
    # t4 gives two tokens for one: p0 + p1 + p2 cannot extend (a + b would have to weigh 1 and 2)
    doubled = verify_extension(old, with_fork(2), goal(old)).checks["semiflows"]
    assert doubled.held is False and doubled.witness == {"p0": 1, "p1": 1, "p2": 1}
    assert doubled.detail.endswith("p0 + p1 + p2; transitions that change its weighted sum: t3, t4")


def test_the_semiflow_check_says_undecided_with_its_reason_when_out_of_room():
    old = ladder(4)
    verdict = semiflows_extend(old, with_pause(old, both_back=True), max_rows=1)
    assert verdict.held is None and verdict.witness is None
    assert verdict.detail == "eliminating the 1 new places' weights would keep more than 1 constraints"


def _random_extension(rng) -> tuple[PetriNet, PetriNet]:
    old = PetriNet("old")
    n_places = rng.randint(2, 5)
    for i in range(n_places):
        old.add_place(f"p{i}", rng.randint(0, 1))
    for j in range(rng.randint(1, 4)):
        old.add_transition(f"t{j}")
        for i in rng.sample(range(n_places), rng.randint(1, 2)):
            old.add_arc(f"p{i}", f"t{j}", rng.randint(1, 2))
        for i in rng.sample(range(n_places), rng.randint(1, 2)):
            old.add_arc(f"t{j}", f"p{i}", rng.randint(1, 2))
    new = old.copy()
    for i in range(rng.randint(0, 3)):
        new.add_place(f"q{i}")
    for j in range(rng.randint(1, 3)):
        new.add_transition(f"u{j}")
        for p in rng.sample(new.place_ids, rng.randint(1, 2)):
            new.add_arc(p, f"u{j}", rng.randint(1, 2))
        for p in rng.sample(new.place_ids, rng.randint(1, 2)):
            new.add_arc(f"u{j}", p, rng.randint(1, 2))
    return old, new


def _each_semiflow_extends(old: PetriNet, new: PetriNet) -> bool:
    """The definition, semiflow by semiflow: each minimal P-semiflow y of ``old`` has z >= 0 making
    (y, z) a P-semiflow of ``new`` (one LP each)."""
    import numpy as np
    from scipy.optimize import linprog

    from petri_imitation.analysis import p_semiflows

    c = new.incidence_matrix.astype(float)
    added = [i for i, p in enumerate(new.place_ids) if p not in old.places]
    kept = [new.place_index(p) for p in old.place_ids]
    for y in p_semiflows(old):
        rhs = -(c[:, kept] @ np.array([y.vector.get(p, 0) for p in old.place_ids], dtype=float))
        if not added:
            if np.abs(rhs).max() > 1e-9:
                return False
            continue
        if linprog(np.zeros(len(added)), A_eq=c[:, added], b_eq=rhs, bounds=(0, None), method="highs").status:
            return False
    return True


def test_the_cone_decision_agrees_with_the_semiflows_one_by_one():
    import random

    rng = random.Random(7)
    verdicts = []
    for _ in range(80):
        old, new = _random_extension(rng)
        verdicts.append(semiflows_extend(old, new).held)
        assert verdicts[-1] is _each_semiflow_extends(old, new)
    assert True in verdicts and False in verdicts


def test_safeness_is_read_off_the_graphs_each_net_explored_once(monkeypatch):
    """A bounded pair of nets is explored once each: no coverability run for safeness besides."""
    import petri_imitation.verification.extension as extension

    def no_coverability(*args, **kwargs):
        raise AssertionError("safeness decided by a second exploration")

    monkeypatch.setattr(extension, "is_safe", no_coverability)
    explored = []
    real = extension.reachability_graph
    monkeypatch.setattr(extension, "reachability_graph", lambda net, *a, **k: explored.append(net.name) or
                        real(net, *a, **k))
    old = chain()
    report = verify_extension(old, with_detour(back=True), goal(old))
    assert report.accepted and report.checks["bounded_safe"].detail == "bounded and safe, as the old net"
    assert sorted(explored) == ["chain", "chain"]  # the old net and the new one (a copy keeps the name)


def test_a_bounded_extension_that_is_not_safe_names_the_places_above_one():
    old = chain()
    new = chain()
    new.add_transition("t3")  # a second way on from p0, which puts two tokens on p1
    new.add_arc("p0", "t3")
    new.add_arc("t3", "p1", 2)
    report = verify_extension(old, new, goal(old))
    check = report.checks["bounded_safe"]
    assert check.held is False and check.detail.endswith("places above 1: p1, p2") and check.witness == ["p1", "p2"]
    assert tuple(check.witness) == is_safe(new).unsafe_places  # as the coverability graph finds them
