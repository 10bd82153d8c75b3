"""States and edges of our reachability graph against pm4py's and SNAKES' on random bounded nets.

Both peers are test-only dependencies; the nets are built directly in each peer's API.
SNAKES never fires a transition without input arcs (``Transition.modes()`` is empty), so
nets with one are compared with pm4py only.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings

from petri_imitation.analysis import reachability_graph
from petri_imitation.petrinet import PetriNet

from ..nets import to_pm4py
from ..strategies import random_nets

pm4py = pytest.importorskip("pm4py")
snakes_nets = pytest.importorskip("snakes.nets")

LIMIT = 400


def to_snakes(net: PetriNet):
    sn = snakes_nets.PetriNet(net.id)
    for p, k in zip(net.place_ids, net.initial_marking, strict=True):
        sn.add_place(snakes_nets.Place(p, [snakes_nets.dot] * k, snakes_nets.tBlackToken))
    for t in net.transition_ids:
        sn.add_transition(snakes_nets.Transition(t))

    def label(w: int):
        v = snakes_nets.Value(snakes_nets.dot)
        return v if w == 1 else snakes_nets.MultiArc([v] * w)

    for arc in net.arcs:
        if net.is_place(arc.source):
            sn.add_input(arc.source, arc.target, label(arc.weight))
        else:
            sn.add_output(arc.target, arc.source, label(arc.weight))
    return sn


def snakes_counts(net: PetriNet) -> tuple[int, int]:
    graph = snakes_nets.StateGraph(to_snakes(net))
    graph.build()
    edges = 0
    for state in graph:
        edges += sum(1 for _ in graph.successors(state))
    return len(graph), edges


@settings(max_examples=25, deadline=None)
@given(random_nets(max_places=4, max_transitions=4, max_tokens=2))
def test_states_and_edges_match_peers(net):
    g = reachability_graph(net, max_states=LIMIT)
    if not g.complete:  # unbounded or too large for the slow peers: nothing to compare
        return
    from pm4py.objects.petri_net.utils.reachability_graph import construct_reachability_graph

    pn, im = to_pm4py(net)
    ts = construct_reachability_graph(pn, im)
    assert len(ts.states) == g.n_states
    assert len(ts.transitions) == g.n_edges
    if all(net.preset(t) for t in net.transition_ids):
        # SNAKES gives a transition without input arcs no mode (never fires): compare the rest
        assert snakes_counts(net) == (g.n_states, g.n_edges)
