"""Small nets written inline in tests: places with tokens, transitions, arcs with optional weights."""

from __future__ import annotations

from petri_imitation.petrinet import PetriNet, parallel_buffers, token_ring

__all__ = ["build_net", "parallel_buffers", "to_pm4py", "token_ring"]  # the two families live in the package


def build_net(places, transitions, arcs) -> PetriNet:
    """A net from ``[(place, tokens[, capacity])]``, ``[transition]`` and ``[(source, target[, weight])]``."""
    net = PetriNet()
    for place, tokens, *capacity in places:
        net.add_place(place, tokens=tokens, capacity=capacity[0] if capacity else None)
    for transition in transitions:
        net.add_transition(transition)
    for source, target, *weight in arcs:
        net.add_arc(source, target, weight=weight[0] if weight else 1)
    return net


def to_pm4py(net: PetriNet):
    """The same net as a pm4py Petri net with its initial marking (pm4py is imported here only)."""
    from pm4py.objects.petri_net.obj import Marking
    from pm4py.objects.petri_net.obj import PetriNet as Pm4pyNet
    from pm4py.objects.petri_net.utils.petri_utils import add_arc_from_to

    pn = Pm4pyNet(net.id)
    nodes = {}
    for p in net.place_ids:
        nodes[p] = Pm4pyNet.Place(p)
        pn.places.add(nodes[p])
    for t in net.transition_ids:
        nodes[t] = Pm4pyNet.Transition(t, t)
        pn.transitions.add(nodes[t])
    for arc in net.arcs:
        add_arc_from_to(nodes[arc.source], nodes[arc.target], pn, weight=arc.weight)
    marking = Marking({nodes[p]: k for p, k in zip(net.place_ids, net.initial_marking, strict=True) if k})
    return pn, marking
