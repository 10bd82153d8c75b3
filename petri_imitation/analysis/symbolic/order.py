"""Static variable orders for decision diagrams: the FORCE heuristic over a net's transitions.

FORCE (Aloul, Markov and Sakallah, 2003) treats each transition as a hyperedge over the
places it touches, moves every place towards the centre of gravity of its hyperedges and
sorts again, keeping the order whose total hyperedge span is least. A short span keeps
the places a transition reads and writes close in the diagram, which keeps its image
cheap and the reachable set small.
"""

from __future__ import annotations

import numpy as np

from ...petrinet.net import PetriNet

__all__ = ["hyperedges", "force_order", "total_span"]


def hyperedges(net: PetriNet) -> list[np.ndarray]:
    """Per transition (index order), the sorted indices of the places it reads or writes."""
    table = net.firing_table()
    return [np.unique(np.fromiter((i for i, _ in (*inputs, *changes)), dtype=np.int64))
            for inputs, changes in table]


def _flatten(edges: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The hyperedges as (edge index per entry, place index per entry), empty edges dropped."""
    sizes = np.fromiter((e.size for e in edges), dtype=np.int64, count=len(edges))
    owner = np.repeat(np.arange(len(edges), dtype=np.int64), sizes)
    members = np.concatenate(edges) if edges else np.zeros(0, dtype=np.int64)
    return owner, members


def total_span(position: np.ndarray, owner: np.ndarray, members: np.ndarray, n_edges: int,
               weights: np.ndarray | None = None) -> float:
    """Sum over hyperedges of (last position - first position) under ``position`` (place -> level),
    each times its weight (default 1)."""
    if members.size == 0:
        return 0
    pos = position[members]
    high = np.full(n_edges, -1, dtype=np.int64)
    low = np.full(n_edges, np.iinfo(np.int64).max, dtype=np.int64)
    np.maximum.at(high, owner, pos)
    np.minimum.at(low, owner, pos)
    used = high >= 0
    span = (high - low).astype(np.float64)
    if weights is not None:
        span *= weights
    return float(span[used].sum())


def force_order(net: PetriNet, *, iterations: int = 0) -> list[int]:
    """A variable order of the places (place indices, top level first) by FORCE.

    Starts from the net's place order, moves each place to the mean centre of gravity of
    the transitions touching it, for ``iterations`` rounds (0: about ``2 log2(places)``
    rounds, at least 20), and returns the order of least total span seen. A transition
    of ``k`` places pulls and counts with weight ``1/k**2``: one transition touching
    every voter of a referendum must not crowd the voters' own places together. Places
    no transition touches keep their relative order. Time O(rounds * arcs).
    """
    n = net.n_places
    edges = hyperedges(net)
    owner, members = _flatten(edges)
    if n == 0 or members.size == 0:
        return list(range(n))
    rounds = iterations or max(20, 2 * int(np.log2(n + 1)))
    sizes = np.bincount(owner, minlength=len(edges)).astype(np.float64)
    weights = 1.0 / np.maximum(sizes, 1.0) ** 2
    degree = np.bincount(members, weights=weights[owner], minlength=n)
    order = np.arange(n, dtype=np.int64)
    position = np.empty(n, dtype=np.int64)
    position[order] = np.arange(n)
    best_order, best_span = order.copy(), total_span(position, owner, members, len(edges), weights)
    for _ in range(rounds):
        moments = np.bincount(owner, weights=position[members].astype(np.float64), minlength=len(edges))
        centre = moments / np.maximum(sizes, 1.0)
        pull = np.bincount(members, weights=centre[owner] * weights[owner], minlength=n)
        target = np.where(degree > 0, pull / np.where(degree > 0, degree, 1.0), position.astype(np.float64))
        order = np.lexsort((position, target))  # ties keep the previous order
        position[order] = np.arange(n)
        span = total_span(position, owner, members, len(edges), weights)
        if span < best_span:
            best_order, best_span = order.copy(), span
    return [int(i) for i in best_order]
