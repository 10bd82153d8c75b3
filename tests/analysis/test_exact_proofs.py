"""Unreachability and bounds are proofs only when checked exactly; solver failures fall back to search."""

from __future__ import annotations

import numpy as np

from petri_imitation.analysis import place_bounds_lp, reachability_graph, shortest_firing_sequence, state_equation
from petri_imitation.analysis.state_equation import farkas_certificate
from tests.nets import build_net

_net = build_net


def test_huge_weight_goal_is_reachable_not_proved_unreachable():
    net = _net([("p1", 1), ("p2", 0)], ["t1"], [("p1", "t1"), ("t1", "p2", 2**50)])
    se = state_equation(net, "p1=0")
    assert se.feasible  # whatever the float solver said, no exact certificate of infeasibility exists
    r = shortest_firing_sequence(net, "p1=0")
    assert r.reachable is True and r.sequence == ["t1"] and r.proof is None
    assert net.fire_sequence(None, r.sequence)[-1].tokens == (0, 2**50)


def test_milp_failure_falls_back_to_exploring():
    net = _net([("p0", 1), ("p1", 2)], ["t0", "t1", "t3", "t4"],
               [("p0", "t0"), ("t0", "p0"), ("p0", "t1", 2), ("p1", "t1", 3), ("t1", "p1", 3),
                ("p1", "t3", 2), ("t3", "p0"), ("p0", "t4"), ("p1", "t4", 2), ("t4", "p0", 3)])
    r = shortest_firing_sequence(net, "p0=0, p1>=2")
    assert r.reachable is False and r.proof == "exhausted" and r.states_explored == 3


def test_certified_unreachability_still_proved():
    net = _net([("a", 1), ("b", 0)], ["go"], [("a", "go"), ("go", "b")])
    se = state_equation(net, "b=2")  # a + b = 1 forbids it
    assert not se.feasible and se.status == "infeasible"
    r = shortest_firing_sequence(net, "b=2")
    assert r.reachable is False and r.proof == "state_equation"


def test_farkas_certificate_is_checked_exactly():
    a = np.array([[1], [-1]], dtype=object)
    u = farkas_certificate(a, np.array([1, -2], dtype=object))  # x <= 1 and x >= 2
    assert u is not None and u[0] > 0 and u[1] > 0
    # x <= 2**60 and x >= 2**60 - 1 is feasible; a float LP could blur it, the check cannot
    assert farkas_certificate(a, np.array([2**60, -(2**60 - 1)], dtype=object)) is None


def test_lp_bounds_are_proved_bounds():
    big = 2**50
    net = _net([("p1", 1), ("p2", 0)], ["t1"], [("p1", "t1"), ("t1", "p2", big)])
    bounds = place_bounds_lp(net)  # HiGHS refuses a coefficient of 2**50: no bound is claimed then
    assert bounds["p1"] in (1, None) and bounds["p2"] in (big, None)
    g = reachability_graph(net)
    assert g.complete and g.n_states == 2 and g.markings[1].tolist() == [0, big]
    net = _net([("p", 3), ("q", 0)], ["t", "u"], [("p", "t", 2), ("t", "q", 3), ("q", "u", 3), ("u", "p", 2)])
    assert place_bounds_lp(net) == {"p": 3, "q": 4}  # the relaxation's 4.5, floored: sound (the true bound is 3)


def test_counts_past_64_bits_give_a_clean_error():
    import pytest

    from petri_imitation.analysis import analysis_report
    from petri_imitation.analysis.errors import CountOverflowError

    net = _net([("p1", 1), ("p2", 2**62)], ["t"], [("p1", "t"), ("t", "p1"), ("t", "p2", 2**62)])
    with pytest.raises(CountOverflowError, match="2\\*\\*63 - 1 tokens"):
        reachability_graph(net, max_states=10)
    net = _net([("p1", 2**62), ("p2", 0)], ["t"], [("p1", "t"), ("t", "p2", 2)])
    with pytest.raises(CountOverflowError, match="2\\*\\*63 - 1 tokens"):
        analysis_report(net)  # the LP bound of p2 is 2**63


def test_analyze_refuses_nets_too_large_for_dense_matrices_at_once(monkeypatch):
    import pytest

    from petri_imitation.analysis import AnalysisError, analysis_report, properties

    net = _net([(f"p{i}", int(i == 0)) for i in range(30)], [f"t{i}" for i in range(30)],
               [a for i in range(30) for a in ((f"p{i}", f"t{i}"), (f"t{i}", f"p{(i + 1) % 30}"))])  # a ring
    monkeypatch.setattr(properties, "MAX_DENSE_CELLS", 899)  # 30 x 30 cells is one more
    with pytest.raises(AnalysisError, match="30 places and 30 transitions.*sparse engine"):
        analysis_report(net)
    monkeypatch.setattr(properties, "SEMIFLOW_MAX_BYTES", 10)
    monkeypatch.setattr(properties, "MAX_DENSE_CELLS", 10**6)
    r = analysis_report(net)
    assert r["states"] == 30 and r["p_semiflows"] is None and "p_semiflows_reason" in r  # skipped, said why
