"""Goal search: shortest, all shortest, cheapest (Dijkstra / A*), proofs of unreachability."""

from __future__ import annotations

import time
from collections import deque

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from petri_imitation.analysis import reachability_graph
from petri_imitation.analysis.errors import AnalysisError
from petri_imitation.analysis.search import (
    all_shortest_firing_sequences,
    cheapest_firing_sequence,
    shortest_firing_sequence,
)
from petri_imitation.petrinet import PetriNet, UnknownNodeError, thesis_example_net
from tests.strategies import net_and_marking

from ..nets import parallel_buffers


def test_thesis_all_shortest():
    net = thesis_example_net()
    r = all_shortest_firing_sequences(net, (0, 0, 0, 0, 1))
    assert r.reachable and r.length == 3
    assert sorted(r.sequences) == [["t1", "t2", "t3"], ["t2", "t1", "t3"]]
    for s in r.sequences:
        assert net.fire_sequence(None, s)[-1] == (0, 0, 0, 0, 1)
    r2 = shortest_firing_sequence(net, "p3=1, p4=1", start="(1,1,0,0,0)")
    assert r2.length == 2 and r2.markings[-1] == (0, 0, 1, 1, 0)
    assert shortest_firing_sequence(net, (1, 1, 0, 0, 0)).sequence == []


def test_unreachable_proofs():
    net = thesis_example_net()
    r = shortest_firing_sequence(net, "p5=1, p1=1")
    assert r.reachable is False and r.proof == "state_equation" and r.complete
    # state equation feasible but unreachable: a self-loop guard never marked
    net2 = PetriNet()
    net2.add_place("guard")
    net2.add_place("out")
    net2.add_place("x", 1)
    net2.add_place("y")
    for t in ("t", "u", "v"):
        net2.add_transition(t)
    net2.add_arc("guard", "t")
    net2.add_arc("t", "guard")
    net2.add_arc("t", "out")
    net2.add_arc("x", "u")
    net2.add_arc("u", "y")
    net2.add_arc("y", "v")
    net2.add_arc("v", "x")
    r2 = shortest_firing_sequence(net2, "out=1")
    assert r2.reachable is False and r2.proof == "exhausted" and r2.states_explored == 2
    # unbounded net, unreachable goal: the state equation answers at once
    net3 = PetriNet()
    net3.add_place("p1", 1)
    net3.add_place("p2", 3)
    net3.add_transition("t1")
    net3.add_arc("p1", "t1")
    net3.add_arc("t1", "p1")
    net3.add_arc("t1", "p2")
    t0 = time.perf_counter()
    r3 = shortest_firing_sequence(net3, "p2=1")
    assert r3.reachable is False and r3.proof == "state_equation" and time.perf_counter() - t0 < 2
    # unbounded net, the goal needs a limit: None
    r4 = shortest_firing_sequence(net3, lambda m: m[1] == 1, max_states=100)
    assert r4.reachable is None and r4.stop_reason == "max_states" and not r4.complete
    r5 = shortest_firing_sequence(net3, "p2=50", max_states=10)
    assert r5.reachable is None
    assert shortest_firing_sequence(net3, "p2>=40").length == 37


def test_cheapest_and_astar():
    # two routes to done: short expensive (a) or long cheap (b1 b2 b3)
    net = PetriNet()
    for p, k in (("s", 1), ("m1", 0), ("m2", 0), ("done", 0)):
        net.add_place(p, k)
    for t in ("a", "b1", "b2", "b3"):
        net.add_transition(t)
    for s, d in (("s", "a"), ("a", "done"), ("s", "b1"), ("b1", "m1"), ("m1", "b2"), ("b2", "m2"),
                 ("m2", "b3"), ("b3", "done")):
        net.add_arc(s, d)
    assert shortest_firing_sequence(net, "done=1").sequence == ["a"]
    for h in ("state_equation", None):
        r = cheapest_firing_sequence(net, "done=1", costs={"a": 10}, heuristic=h)
        assert r.sequence == ["b1", "b2", "b3"] and r.cost == 3.0
    r = cheapest_firing_sequence(net, "done=1", costs={"a": 2.5, "b1": 0})
    assert r.sequence == ["b1", "b2", "b3"] and r.cost == 2.0
    with pytest.raises(AnalysisError):
        cheapest_firing_sequence(net, "done=1", costs={"a": -1})
    with pytest.raises(UnknownNodeError, match="'nope'"):
        cheapest_firing_sequence(net, "done=1", costs={"nope": 1})
    assert cheapest_firing_sequence(net, "done=2").proof == "state_equation"


def _bfs_distances(graph):
    dist = {0: 0}
    q = deque([0])
    while q:
        s = q.popleft()
        for _, d in graph.successors(s):
            if d not in dist:
                dist[d] = dist[s] + 1
                q.append(d)
    return dist


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(net_and_marking(max_places=4, max_transitions=4, max_tokens=2), st.data())
def test_random_search_matches_bfs(nm, data):
    net, _ = nm
    g = reachability_graph(net, max_states=300)
    if not g.complete:
        return
    dist = _bfs_distances(g)
    target_state = data.draw(st.integers(0, g.n_states - 1))
    target = g.marking(target_state)
    r = shortest_firing_sequence(net, target)
    assert r.reachable and r.length == dist[target_state]
    assert net.fire_sequence(None, r.sequence)[-1] == target
    allr = all_shortest_firing_sequences(net, target)
    assert allr.length == r.length and r.sequence in allr.sequences
    for s in allr.sequences:
        assert len(s) == r.length and net.fire_sequence(None, s)[-1] == target
    # count the shortest paths in the graph (multi-edges: one sequence per transition)
    ways = {0: 1}
    order = sorted(dist, key=dist.get)
    for s in order:
        for _, d in g.successors(s):
            if dist[d] == dist[s] + 1:
                ways[d] = ways.get(d, 0) + ways[s]
    assert len(allr.sequences) == ways[target_state]
    # cheapest with random costs agrees between Dijkstra and A*
    costs = {t: data.draw(st.integers(0, 3)) for t in net.transition_ids}
    a = cheapest_firing_sequence(net, target, costs=costs, heuristic="state_equation")
    b = cheapest_firing_sequence(net, target, costs=costs, heuristic=None)
    assert a.reachable and b.reachable and a.cost == b.cost
    assert sum(costs[t] for t in a.sequence) == a.cost
    # a marking absent from the complete graph is unreachable, with a proof
    absent = [k + 1 for k in g.markings.max(axis=0).tolist()]
    if all(c is None or k <= c for k, c in zip(absent, net.capacities, strict=True)):
        u = shortest_firing_sequence(net, absent)
        assert u.reachable is False and u.proof in ("state_equation", "exhausted")


def test_large_searches_move_to_the_explorer_and_agree(monkeypatch):
    from petri_imitation.analysis import search

    net = parallel_buffers(4, 3)
    goal = "full0=3, full1=2, full2=1, full3=3"
    plain = search.shortest_firing_sequence(net, goal, use_state_equation=False)
    monkeypatch.setattr(search, "SCALAR_SEARCH_STATES", 10)  # the explorer takes over at once
    fast = search.shortest_firing_sequence(net, goal, use_state_equation=False)
    assert plain.length == fast.length == 9
    assert net.fire_sequence(None, fast.sequence)[-1].tokens[1::2] == (3, 2, 1, 3)
    none = search.shortest_firing_sequence(net, "full0=4", use_state_equation=False)
    assert none.reachable is False and none.proof == "exhausted" and none.states_explored == 4**4
