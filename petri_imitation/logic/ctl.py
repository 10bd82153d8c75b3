"""CTL on an explicit reachability graph: fixpoint labelling with numpy over CSR arrays.

Each operator maps a bool vector over states (shape (n_states,)) to another, in
time linear in the graph's size. Backward steps use the predecessor lists (the
edges sorted by target), propagated a frontier at a time: ``E[a U b]`` grows from
the b-states backwards through a-states; ``EG a`` is the greatest fixpoint, kept
by a count of successors still inside and pruned from the states whose count
drops to zero (Clarke, Emerson and Sistla 1986).

Deadlocks: a path is *maximal* - infinite, or finite and ending in a dead state.
A dead state is read in one of two ways (see docs/properties.md):

- *ending*: the path just ends; ``EX f`` is false and ``AX f`` true there;
- *stuttering*: the dead state repeats forever, as if it had a self-loop;
  ``EX f`` and ``AX f`` equal ``f`` there.

``EG f`` holds in a dead f-state under both, ``AF f`` in a dead state iff ``f``.
The ``deadlock`` setting chooses per logic: ``"mcc"`` (the default, the contest's
rule as its oracles confirm) reads dead states as ending in CTL and as stuttering
in LTL; ``"stutter"`` stutters in both; ``"maximal"`` ends paths in both.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..analysis import ReachabilityGraph

__all__ = [
    "GraphView", "gather_rows", "row_positions", "ex", "ax", "eu", "au", "eg", "ef", "af", "ag", "DEADLOCK_SEMANTICS",
]

DEADLOCK_SEMANTICS = ("mcc", "stutter", "maximal")


class GraphView:
    """A reachability graph's arrays prepared for labelling.

    Attributes
    ----------
    n : int
        Number of states.
    indptr, edge_target, edge_source : ndarray
        Forward CSR and the source of each edge.
    rindptr, rsource : ndarray
        Backward CSR: the predecessors of state ``j`` are
        ``rsource[rindptr[j]:rindptr[j+1]]`` (with multiplicity).
    dead : ndarray of bool, shape (n,)
        Expanded states without successors.
    ctl_stutter, ltl_stutter : bool
        Dead states loop on themselves in CTL (``deadlock="stutter"``) and in LTL
        (``"stutter"`` or ``"mcc"``); otherwise a path ends there.
    """

    def __init__(self, graph: ReachabilityGraph, deadlock: str = "mcc") -> None:
        if deadlock not in DEADLOCK_SEMANTICS:
            raise ValueError(f"deadlock must be one of {DEADLOCK_SEMANTICS}, got {deadlock!r}")
        self.graph = graph
        self.n = graph.n_states
        ids = np.int32 if self.n < 2**31 else np.int64  # state ids: 32 bits halve the memory
        self.indptr = np.asarray(graph.indptr, dtype=np.int64)
        self.edge_target = np.asarray(graph.edge_target, dtype=ids)
        self._forward: Any = None  # the forward CSR as a scipy matrix (see forward)
        self.out_degree = np.diff(self.indptr)
        self.edge_source = np.repeat(np.arange(self.n, dtype=ids), self.out_degree)
        # the backward CSR is the forward one's transpose (scipy's linear-time csr -> csc):
        # predecessors of each state in increasing order, parallel edges kept
        backward = self.forward().tocsc()
        self.rsource = np.asarray(backward.indices, dtype=ids)
        self.rindptr = np.asarray(backward.indptr, dtype=np.int64)
        del backward
        self.in_degree = np.diff(self.rindptr)
        #: a backward step over frontier states with more in-edges than this takes all edges at once
        self.dense_edges = max(1, self.edge_target.size // 32)
        self.dead = (self.out_degree == 0) & np.asarray(graph.expanded, dtype=bool)
        self._stamp: np.ndarray | None = None
        self.ctl_stutter = deadlock == "stutter"
        self.ltl_stutter = deadlock in ("stutter", "mcc")

    def scc(self) -> np.ndarray:
        """Strongly connected component label of each state (computed once, scipy)."""
        labels = getattr(self, "_scc", None)
        if labels is None:
            from scipy.sparse.csgraph import connected_components

            labels = connected_components(self.forward(), directed=True, connection="strong")[1]
            self._scc = labels
        return labels

    def distinct(self, states: np.ndarray) -> np.ndarray:
        """``states`` without repeats, in linear time (order of first occurrence not kept)."""
        if states.size < 2:
            return states
        stamp = self._stamp
        if stamp is None:
            stamp = self._stamp = np.empty(self.n, dtype=np.int64)
        return states[_one_each(states, stamp)]

    def predecessors(self, states: np.ndarray) -> np.ndarray:
        """Predecessors of the given states, concatenated (with repeats)."""
        return gather_rows(self.rindptr, self.rsource, states)

    def forward(self) -> Any:
        """The forward CSR as a scipy sparse matrix with float32 ones (built once)."""
        if self._forward is None:
            from scipy.sparse import csr_matrix

            target: np.ndarray = self.edge_target
            self._forward = csr_matrix(
                (np.ones(target.size, dtype=np.float32), target, self.indptr),
                shape=(self.n, self.n),
            )
        return self._forward

    def successor_counts(self, sat: np.ndarray) -> np.ndarray:
        """Int vector, shape (n,): edges of each state leading into ``sat`` (a sparse product, in C).

        float32 sums are exact here: a state has at most one edge per transition.
        """
        counts: np.ndarray = self.forward() @ sat.astype(np.float32)
        return counts.astype(np.int64)

    def successors_any(self, sat: np.ndarray) -> np.ndarray:
        """Bool vector: some edge leads to a state in ``sat``."""
        return self.successor_counts(sat) > 0


def _one_each(values: np.ndarray, stamp: np.ndarray) -> np.ndarray:
    """Bool mask over ``values``: true at one position of each distinct value (linear time).

    ``stamp`` is scratch space indexed by value (its contents need not be initialised).
    """
    pos = np.arange(values.size, dtype=np.int64)
    stamp[values] = pos  # with repeats, one of the positions wins each value
    return stamp[values] == pos


def row_positions(indptr: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Positions ``indptr[r]:indptr[r+1]`` over ``rows``, concatenated (CSR rows, vectorised), int64."""
    starts = indptr[rows]
    counts = indptr[rows + 1] - starts
    total = int(counts.sum())
    if total == 0:
        return np.empty(0, dtype=np.int64)
    offsets = np.repeat(starts - (np.cumsum(counts) - counts), counts)
    offsets += np.arange(total, dtype=np.int64)
    return offsets


def gather_rows(indptr: np.ndarray, data: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Concatenation of ``data[indptr[r]:indptr[r+1]]`` over ``rows`` (CSR rows, vectorised)."""
    return data[row_positions(indptr, rows)]


def ex(view: GraphView, sat: np.ndarray) -> np.ndarray:
    """``EX f``: some successor satisfies f (a dead state: f itself when stuttering, else false)."""
    out = view.successors_any(sat)
    if view.ctl_stutter:
        out |= view.dead & sat
    return out


def ax(view: GraphView, sat: np.ndarray) -> np.ndarray:
    """``AX f`` = ``not EX not f``."""
    return ~ex(view, ~sat)


def eu(view: GraphView, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``E[a U b]``: least fixpoint, grown backwards from the b-states through a-states.

    One backward level at a time: over the predecessor lists of the frontier while
    it is small, over all edges at once (a prefix sum per state) when it is large.
    """
    result = b.copy()
    frontier = np.flatnonzero(result)
    while frontier.size:
        if int(view.in_degree[frontier].sum()) > view.dense_edges:
            step = view.successors_any(_mask(view.n, frontier)) & a & ~result
            result |= step
            frontier = np.flatnonzero(step)
            continue
        preds = view.predecessors(frontier)
        new = preds[a[preds] & ~result[preds]]
        if new.size == 0:
            break
        result[new] = True
        frontier = view.distinct(new)
    return result


def _mask(n: int, states: np.ndarray) -> np.ndarray:
    """Bool vector, shape (n,), true at ``states``."""
    out = np.zeros(n, dtype=bool)
    out[states] = True
    return out


def ef(view: GraphView, sat: np.ndarray) -> np.ndarray:
    """``EF f`` = ``E[true U f]``."""
    return eu(view, np.ones(view.n, dtype=bool), sat)


def ag(view: GraphView, sat: np.ndarray) -> np.ndarray:
    """``AG f`` = ``not EF not f``."""
    return ~ef(view, ~sat)


def eg(view: GraphView, sat: np.ndarray) -> np.ndarray:
    """``EG f``: a maximal path staying in f (an infinite one, or one ending in a dead f-state)."""
    inside = sat.copy()
    count = view.successor_counts(inside)
    remove = np.flatnonzero(inside & (count == 0) & ~view.dead)
    while remove.size:
        inside[remove] = False
        if int(view.in_degree[remove].sum()) > view.dense_edges:  # many removed: one pass over all edges
            count -= view.successor_counts(_mask(view.n, remove))
            remove = np.flatnonzero(inside & (count == 0) & ~view.dead)
            continue
        preds = view.predecessors(remove)
        if preds.size == 0:
            break
        states, hits = np.unique(preds, return_counts=True)
        count[states] -= hits
        cand = states[inside[states] & (count[states] == 0) & ~view.dead[states]]
        remove = cand
    return inside


def af(view: GraphView, sat: np.ndarray) -> np.ndarray:
    """``AF f`` = ``not EG not f``."""
    return ~eg(view, ~sat)


def au(view: GraphView, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``A[a U b]`` = ``not (E[not b U (not a and not b)] or EG not b)``."""
    nb = ~b
    return ~(eu(view, nb, ~a & nb) | eg(view, nb))
