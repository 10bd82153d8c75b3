"""Deadlock freedom from the structure: a transition no reachable marking can disable.

A transition ``t`` is enabled in every reachable marking when each of its input places
starts with at least the arc's weight and no transition ever lowers that place (every
transition's change there is >= 0), and none of its output places has a capacity that
could block it. Then no marking is dead: ``t`` can always fire. This decides deadlock
freedom on nets the exploration cannot finish, unbounded ones included (a transition
without input places is the plainest case). Time O(arcs).
"""

from __future__ import annotations

from ..petrinet.net import PetriNet

__all__ = ["always_enabled", "structural_deadlock_freedom"]


def always_enabled(net: PetriNet) -> list[str]:
    """Ids of the transitions enabled in every reachable marking (by the rule above), in net order."""
    table = net.firing_table()
    start = net.initial_marking.tokens
    caps = net.capacities
    lowered: set[int] = {p for _, changes in table for p, delta in changes if delta < 0}
    out = []
    for t, (inputs, changes) in enumerate(table):
        if any(start[p] < w or p in lowered for p, w in inputs):
            continue
        touched = {p for p, _ in inputs} | {p for p, _ in changes}
        if any(caps[p] is not None for p in touched):
            continue
        out.append(net.transition_ids[t])
    return out


def structural_deadlock_freedom(net: PetriNet) -> str | None:
    """Why no reachable marking is dead, in words, or None when this rule does not show it."""
    enabled = always_enabled(net)
    if not enabled:
        return None
    t = enabled[0]
    return (f"transition {t!r} is enabled in every reachable marking (its input places start with enough "
            f"tokens and no transition ever removes any), so no marking is dead")
