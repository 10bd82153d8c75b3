"""Nets from the thesis, and two scalable families with known state spaces, built with the engine's API."""

from __future__ import annotations

from .errors import NetStructureError
from .net import PetriNet

__all__ = ["thesis_example_net", "THESIS_EXAMPLE_SEQUENCE", "token_ring", "parallel_buffers"]

#: The firing sequence of thesis table 3.3.
THESIS_EXAMPLE_SEQUENCE = ("t1", "t2", "t3")


def thesis_example_net() -> PetriNet:
    """The example net of thesis table 3.2 with mu0 = (1, 1, 0, 0, 0) of table 3.3.

    ``I(t1) = {p1}, I(t2) = {p2}, I(t3) = {p3, p4}``;
    ``O(t1) = {p3}, O(t2) = {p4}, O(t3) = {p5}``.

    Examples
    --------
    >>> net = thesis_example_net()
    >>> [str(m) for m in net.fire_sequence(None, THESIS_EXAMPLE_SEQUENCE)]
    ['(1, 1, 0, 0, 0)', '(0, 1, 1, 0, 0)', '(0, 0, 1, 1, 0)', '(0, 0, 0, 0, 1)']
    """
    net = PetriNet("thesis table 3.2", id="thesis_example")
    for place_id, tokens in zip(("p1", "p2", "p3", "p4", "p5"), (1, 1, 0, 0, 0), strict=True):
        net.add_place(place_id, tokens=tokens)
    for transition_id in ("t1", "t2", "t3"):
        net.add_transition(transition_id)
    for source, target in (
        ("p1", "t1"), ("t1", "p3"),
        ("p2", "t2"), ("t2", "p4"),
        ("p3", "t3"), ("p4", "t3"), ("t3", "p5"),
    ):
        net.add_arc(source, target)
    return net


def token_ring(n: int) -> PetriNet:
    """A safe ring of ``n`` places ``p0 .. p{n-1}`` and transitions ``t_i: p_i -> p_{i+1 mod n}``, one
    token on ``p0``: ``n`` markings, ``n`` breadth-first levels, live and reversible.

    Examples
    --------
    >>> token_ring(4).n_transitions
    4
    """
    if n < 1:
        raise NetStructureError(f"a token ring needs at least 1 place, not {n}")
    net = PetriNet(f"ring-{n}")
    for i in range(n):
        net.add_place(f"p{i}", tokens=int(i == 0))
    for i in range(n):
        net.add_transition(f"t{i}")
        net.add_arc(f"p{i}", f"t{i}")
        net.add_arc(f"t{i}", f"p{(i + 1) % n}")
    return net


def parallel_buffers(n: int, size: int = 1) -> PetriNet:
    """``n`` independent buffers of ``size`` tokens (``free_i`` -put_i-> ``full_i`` -get_i-> ``free_i``):
    ``(size + 1) ** n`` markings, no deadlock; ``size`` 1 gives ``n`` switches (``2 ** n`` markings).

    Examples
    --------
    >>> parallel_buffers(3, size=2).n_places
    6
    """
    if n < 0 or size < 0:
        raise NetStructureError(f"parallel buffers need n >= 0 and size >= 0, not n={n}, size={size}")
    net = PetriNet("buffers")
    for i in range(n):
        net.add_place(f"free{i}", tokens=size)
        net.add_place(f"full{i}")
        net.add_transition(f"put{i}")
        net.add_transition(f"get{i}")
        net.add_arc(f"free{i}", f"put{i}")
        net.add_arc(f"put{i}", f"full{i}")
        net.add_arc(f"full{i}", f"get{i}")
        net.add_arc(f"get{i}", f"free{i}")
    return net
