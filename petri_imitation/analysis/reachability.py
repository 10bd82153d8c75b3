"""Explicit reachability graph of a P/T net, with limits.

The graph is kept in arrays, not Python objects: markings packed (the explorer's keys,
one per state, decoded on access; see :class:`ReachabilityGraph`), edges as index
vectors sorted by source state (CSR), so that analyses above
(properties, temporal logic, drawing) work on numpy arrays. The exploration itself
is a breadth-first search done level by level: in pure Python on packed integers while
the state space is small (:mod:`petri_imitation.analysis._explore_scalar`), then with
numpy (:mod:`petri_imitation.analysis._explore`, see ``docs/analysis.md``): markings are
packed into 64-bit integers, successors are computed for a whole frontier at once and
deduplicated in bulk.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from ..petrinet.marking import Marking
from ..petrinet.net import MarkingLike, PetriNet
from ._explore import concat_consuming, explore
from .errors import AnalysisError

if TYPE_CHECKING:  # networkx is imported when a graph is converted, not at start-up
    import networkx as nx

__all__ = ["ReachabilityGraph", "reachability_graph", "DEFAULT_MAX_STATES"]

#: Default state limit of explorations (keeps an unbounded net from running on).
DEFAULT_MAX_STATES = 10_000_000

#: States decoded at a time by the block accessors of :class:`ReachabilityGraph`.
BLOCK_STATES = 1 << 16


@dataclass(eq=False)
class ReachabilityGraph:
    """The reachability graph explored from one marking.

    Attributes
    ----------
    net : PetriNet
        The net explored.
    markings : ndarray, shape (n_states, n_places), signed integer
        Row ``i`` is the marking of state ``i``; row 0 is the start marking. The dtype
        is the smallest of int8/int16/int32/int64 that holds every count (sums over
        rows with ``.sum(axis=1)`` are computed in int64 by numpy). Large graphs keep
        their markings packed (the explorer's keys: a few bytes a marking, one bit a
        place on safe nets); this dense matrix is decoded on first access and cached,
        so code that reads many markings should prefer :meth:`marking_rows`,
        :meth:`marking_blocks`, :meth:`place_column` and :meth:`place_sum`.
    indptr : ndarray, shape (n_states + 1,), int64
        Edges of state ``i`` are ``edge_transition[indptr[i]:indptr[i+1]]`` and
        ``edge_target[indptr[i]:indptr[i+1]]`` (CSR layout, sorted by source, then by
        transition index). All zeros when ``edges_stored`` is False.
    edge_transition : ndarray, shape (n_edges,), int16 or int32
        Index of the transition fired on each edge (``net.transition_ids``).
    edge_target : ndarray, shape (n_edges,), int32 (int64 past 2**31 states)
        Index of the state each edge leads to.
    expanded : ndarray, shape (n_states,), bool
        True where every successor of the state is recorded. All True when ``complete``.
    complete : bool
        The whole reachable state space was explored.
    stop_reason : str or None
        Why exploration stopped early: ``"max_states"``, ``"max_seconds"`` or
        ``"found"`` (a ``stop_when`` state was stored); None when complete.
    seconds : float
        Wall-clock time of the exploration, in seconds.
    out_degree : ndarray, shape (n_states,), int32
        Number of transitions enabled in each expanded state (0 where not expanded);
        kept also when edges are not stored.
    parent, parent_transition : ndarray, shape (n_states,)
        The BFS tree: state ``i`` was first reached from ``parent[i]`` by transition
        index ``parent_transition[i]`` (-1 at the start state). Signed integers of the
        smallest width that holds the ids (int32 parents below 2**31 states, int16
        transitions below 2**15 transitions; int64/int32 on the scalar engine's graphs).
    level_offsets : ndarray, int64
        State ids where each BFS level starts, then ``n_states``: states of depth ``d``
        (shortest firing sequence of length ``d``) are ``level_offsets[d]:level_offsets[d+1]``.
    found : int or None
        With ``stop_when``: the first state stored that satisfies it, else None.
    edges_stored : bool
        False when explored with ``store_edges=False``: edges were only counted.
    """

    net: PetriNet
    indptr: np.ndarray
    edge_transition: np.ndarray
    edge_target: np.ndarray
    expanded: np.ndarray
    complete: bool
    stop_reason: str | None = None
    seconds: float = 0.0
    out_degree: np.ndarray | None = None
    parent: np.ndarray | None = None
    parent_transition: np.ndarray | None = None
    level_offsets: np.ndarray | None = None
    found: int | None = None
    edges_stored: bool = True
    edge_count: int | None = field(default=None, repr=False)
    _codec: object = field(default=None, repr=False)
    _index: _MarkingIndex | None = field(default=None, repr=False)
    _rows: np.ndarray | None = field(default=None, repr=False)  # dense markings, given or decoded
    _keys: np.ndarray | None = field(default=None, repr=False)  # packed markings (keys of _codec), state order

    @property
    def n_states(self) -> int:
        """Number of states found."""
        if self._keys is not None:
            return int(self._keys.shape[0])
        return int(self._rows.shape[0]) if self._rows is not None else 0

    @property
    def markings(self) -> np.ndarray:
        """All markings, shape (n_states, n_places); decoded from the packed keys once and cached."""
        if self._rows is None:
            self._rows = self.marking_rows()
        return self._rows

    @property
    def markings_packed(self) -> bool:
        """True while the markings are held only packed (the dense matrix was not built)."""
        return self._rows is None

    @property
    def marking_nbytes(self) -> int:
        """Bytes held by the stored markings (packed keys, or the dense matrix)."""
        held = 0 if self._keys is None else int(self._keys.nbytes)
        return held + (0 if self._rows is None else int(self._rows.nbytes))

    def packed_keys(self) -> tuple[Any, np.ndarray] | None:
        """(codec, keys) of the packed markings in state order, or None when held only as rows."""
        if self._keys is None or self._codec is None:
            return None
        return self._codec, self._keys

    def _row_dtype(self) -> np.dtype:
        if self._rows is not None:
            return self._rows.dtype
        codec: Any = self._codec  # a Codec of _packing
        return codec.row_dtype()

    def marking_rows(self, lo: int = 0, hi: int | None = None, dtype: npt.DTypeLike | None = None) -> np.ndarray:
        """The markings of states ``lo:hi``, shape (hi - lo, n_places) (a copy when packed).

        ``dtype`` defaults to the dtype of :attr:`markings`.
        """
        n = self.n_states
        hi = n if hi is None else min(int(hi), n)
        lo = max(0, min(int(lo), hi))
        if self._rows is not None:
            block = self._rows[lo:hi]
            return block if dtype is None else block.astype(dtype, copy=False)
        codec: Any = self._codec
        assert self._keys is not None  # packed or dense, one of them
        return codec.decode(self._keys[lo:hi], self._row_dtype() if dtype is None else dtype)

    def marking_blocks(self, block_states: int = BLOCK_STATES,
                       dtype: npt.DTypeLike | None = None) -> Iterator[tuple[int, np.ndarray]]:
        """``(first state, rows)`` for consecutive blocks of at most ``block_states`` markings.

        ``rows`` has shape (k, n_places); every state is covered once, in id order, and at
        most one block is decoded at a time.
        """
        step = max(1, int(block_states))
        for lo in range(0, self.n_states, step):
            yield lo, self.marking_rows(lo, lo + step, dtype)

    def place_column(self, place: int | str) -> np.ndarray:
        """The count of one place in every state, shape (n_states,), int64 (decoded field by field)."""
        p = self.net.place_index(place) if isinstance(place, str) else int(place)
        if not 0 <= p < self.net.n_places:
            raise AnalysisError(f"no place {place!r}: the net has {self.net.n_places} places")
        if self._rows is not None:
            return self._rows[:, p].astype(np.int64)
        codec: Any = self._codec
        assert self._keys is not None
        out = np.empty(self.n_states, dtype=np.int64)
        for lo in range(0, self.n_states, BLOCK_STATES):
            out[lo:lo + BLOCK_STATES] = codec.column(self._keys[lo:lo + BLOCK_STATES], p)
        return out

    def place_sum(self, places: Sequence[int | str]) -> np.ndarray:
        """The total count of ``places`` in every state, shape (n_states,), int64."""
        total = np.zeros(self.n_states, dtype=np.int64)
        for p in places:
            total += self.place_column(p)
        return total

    @property
    def n_edges(self) -> int:
        """Number of edges (pairs (state, transition enabled in it)) found, stored or counted."""
        if self.edge_count is not None:
            return int(self.edge_count)
        return int(self.edge_target.shape[0])

    @property
    def edge_source(self) -> np.ndarray:
        """Source state of each edge, shape (n_edges,)."""
        self._need_edges()
        return np.repeat(np.arange(self.n_states), np.diff(self.indptr))

    def _need_edges(self) -> None:
        if not self.edges_stored:
            raise AnalysisError("the graph was explored with store_edges=False: it has no edges")

    def marking(self, state: int) -> Marking:
        """The marking of state ``state`` as a :class:`Marking` of the net."""
        if not 0 <= int(state) < self.n_states:
            raise AnalysisError(f"no state {state}: the graph has {self.n_states} states")
        row = self.marking_rows(int(state), int(state) + 1, np.int64)[0]
        return Marking._trusted(tuple(int(v) for v in row.tolist()), self.net.place_ids)

    def successors(self, state: int) -> Iterator[tuple[str, int]]:
        """``(transition_id, target_state)`` for each edge leaving ``state``."""
        self._need_edges()
        lo, hi = int(self.indptr[state]), int(self.indptr[state + 1])
        ids = self.net.transition_ids
        for t, s in zip(self.edge_transition[lo:hi].tolist(), self.edge_target[lo:hi].tolist(), strict=True):
            yield ids[t], s

    def index_of(self, marking: MarkingLike) -> int | None:
        """The state index of ``marking``, or None when it was not found.

        The first call builds a sorted index of the markings (O(n log n), about 16 bytes
        per state); later calls take O(log n).
        """
        row = np.asarray(tuple(self.net.marking(marking)), dtype=np.int64)
        if self._index is None:
            self._index = _MarkingIndex(self)
        return self._index.find(row)

    def dead_states(self) -> np.ndarray:
        """Indices of expanded states without successors (deadlocks), ascending."""
        degree = self.out_degree if self.out_degree is not None else np.diff(self.indptr)
        return np.flatnonzero((degree == 0) & self.expanded)

    def path_to(self, state: int) -> list[str]:
        """A shortest firing sequence (transition ids) from the start to ``state``.

        Follows the BFS tree (``parent``), so its length is the state's depth.
        """
        if not 0 <= state < self.n_states:
            raise AnalysisError(f"no state {state}: the graph has {self.n_states} states")
        ids = self.net.transition_ids
        seq: list[str] = []
        if self.parent is None or self.parent_transition is None:  # pragma: no cover - always built
            raise AnalysisError("this graph carries no BFS tree")
        while state > 0:
            seq.append(ids[int(self.parent_transition[state])])
            state = int(self.parent[state])
        return seq[::-1]

    def depth(self, state: int) -> int:
        """Length of a shortest firing sequence from the start to ``state``."""
        if self.level_offsets is None:  # pragma: no cover - built by reachability_graph always
            raise AnalysisError("this graph carries no BFS levels")
        return int(np.searchsorted(self.level_offsets, state, side="right")) - 1

    def to_networkx(self) -> nx.MultiDiGraph:
        """The graph as a ``networkx.MultiDiGraph``.

        Nodes are state indices with attribute ``marking`` (a :class:`Marking`);
        edges carry ``key`` and attribute ``transition`` (the transition id).
        """
        import networkx as nx

        self._need_edges()
        graph = nx.MultiDiGraph(complete=self.complete)
        for i in range(self.n_states):
            graph.add_node(i, marking=self.marking(i))
        ids = self.net.transition_ids
        edges = zip(self.edge_source.tolist(), self.edge_transition.tolist(), self.edge_target.tolist(), strict=True)
        for s, t, d in edges:
            graph.add_edge(s, d, key=ids[t], transition=ids[t])
        return graph


class _MarkingIndex:
    """Sorted packed keys of the graph's markings, for ``index_of`` (built on first use)."""

    def __init__(self, graph: ReachabilityGraph) -> None:
        from ._packing import codec_for

        keys = graph._keys
        codec: Any = graph._codec
        if keys is None or codec is None:  # dense markings (a small graph): pack them now
            markings = graph.markings
            top = markings.max(axis=0).tolist() if markings.shape[0] else [0] * markings.shape[1]
            bits = [max(1, int(v).bit_length()) for v in top]
            incidence = np.asarray(graph.net.incidence_matrix, dtype=np.int64)
            codec = codec_for(incidence, bits, [True] * len(bits))
            n = markings.shape[0]
            keys = np.empty(n, dtype=codec.key_dtype)
            for lo in range(0, n, BLOCK_STATES):  # encode in blocks: no full-size int64 copy of the rows
                keys[lo:lo + BLOCK_STATES] = codec.encode(markings[lo:lo + BLOCK_STATES])
        self.codec = codec
        self.fieldmax = list(codec.fieldmax)
        self.order = np.argsort(keys, kind="stable")
        self.keys = keys[self.order]

    def find(self, row: np.ndarray) -> int | None:
        if any(v > top for v, top in zip(row.tolist(), self.fieldmax, strict=True)):
            return None
        key = self.codec.encode(row[None, :])
        if self.keys.shape[0] == 0:
            return None
        pos = int(np.searchsorted(self.keys, key)[0])
        if pos < self.keys.shape[0] and self.keys[pos] == key[0]:
            return int(self.order[pos])
        return None


def reachability_graph(
    net: PetriNet,
    marking: MarkingLike | None = None,
    *,
    max_states: int | None = DEFAULT_MAX_STATES,
    max_seconds: float | None = None,
    store_edges: bool = True,
    stop_when: Callable[[np.ndarray], np.ndarray] | None = None,
    bounds: Sequence[int | None] | None = None,
) -> ReachabilityGraph:
    """Explore the reachability graph of ``net`` from ``marking`` (default mu0).

    Breadth-first, level by level; states are numbered level by level (so state ids
    grow with depth) and, within a level, in canonical order (markings compared
    lexicographically from the last place to the first); state 0 is the start. The BFS
    parent of a state is its predecessor by the smallest transition index, then the
    smallest state id. Small state spaces are explored in pure Python on packed
    integers, large ones continue in numpy; both give the same arrays.
    A transition is enabled when every input place holds at least its arc weight
    (token by token: a self-loop needs its token) and no capacity would be exceeded
    after firing (strict rule).

    Parameters
    ----------
    net : PetriNet
    marking : marking-like, optional
        Start marking; the net's initial marking by default.
    max_states : int or None
        Stop once this many states are known (None: no limit). The default keeps an
        unbounded net from running on.
    max_seconds : float or None
        Stop after about this much wall-clock time, in seconds (None: no limit). Checked
        between blocks of at most ~4M (state, transition) pairs.
    store_edges : bool
        When False, edges are counted (``n_edges``, ``out_degree``) but not stored:
        ``indptr`` is all zeros, the edge arrays are empty and ``edges_stored`` is False.
        The BFS tree (``parent``, ``path_to``) is kept either way.
    stop_when : callable or None
        On-the-fly search. Called with a block of markings, an int64 array of shape
        (k, n_places) (the start alone first, then the new states of each level, in id
        order), it returns a bool array of shape (k,). As soon as a block has a True,
        exploration stops after storing that level: ``found`` is the smallest state id
        with True, ``stop_reason`` is ``"found"``, ``complete`` is False, and
        ``path_to(found)`` is a shortest firing sequence to it. The states of the level
        that produced it are expanded; the found level's are not.
    bounds : sequence of (int or None), optional
        A known upper bound per place over the reachable markings (None: unknown), used
        to size the packed fields; it must be sound. By default capacities and the
        state-equation LP bound are used. A place without a bound starts with a narrow
        field that is widened whenever a count would overflow it.

    Returns
    -------
    ReachabilityGraph
        With ``complete=False`` and ``stop_reason`` set when a limit was hit; the
        states found so far are kept, and ``expanded`` tells which have all their edges.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> g = reachability_graph(thesis_example_net())
    >>> g.n_states, g.n_edges, g.complete
    (5, 5, True)
    >>> [str(g.marking(i)) for i in g.dead_states()]
    ['(0, 0, 0, 0, 1)']
    >>> sorted(g.path_to(int(g.dead_states()[0])))  # t1 and t2 in either order, then t3
    ['t1', 't2', 't3']
    >>> h = reachability_graph(thesis_example_net(), stop_when=lambda m: m[:, 4] > 0)
    >>> h.stop_reason, h.found is not None, len(h.path_to(h.found))
    ('found', True, 3)
    """
    start_time = time.perf_counter()
    start = np.asarray(net.marking(marking).tokens, dtype=np.int64).reshape(net.n_places)
    if max_states is not None and max_states < 1:
        raise AnalysisError(f"max_states must be at least 1, got {max_states}")
    if bounds is not None and len(bounds) != net.n_places:
        raise AnalysisError(f"bounds has {len(bounds)} entries; the net has {net.n_places} places")
    run = explore(
        net, start, max_states=max_states, max_seconds=max_seconds,
        store_edges=store_edges, stop_when=stop_when,
        bounds=None if bounds is None else [None if b is None else max(int(b), int(v))
                                            for b, v in zip(bounds, start.tolist(), strict=True)],
    )
    n_states = int(run.level_offsets[-1])
    rows: np.ndarray | None = run.markings
    keys: np.ndarray | None = None
    if rows is None:
        codec = run.codec
        assert codec is not None  # a numpy exploration returns its keys and their codec
        keys = concat_consuming(run.keys, codec.key_dtype, n_states)
    expanded = np.zeros(n_states, dtype=bool)
    expanded[:run.expanded_upto] = True
    if store_edges:
        indptr = np.zeros(n_states + 1, dtype=np.int64)
        np.cumsum(run.out_degree, out=indptr[1:])
        assert run.edge_transition is not None and run.edge_target is not None  # stored with edges
        edge_transition, edge_target = run.edge_transition, run.edge_target
    else:
        indptr = np.zeros(n_states + 1, dtype=np.int64)
        edge_transition = np.zeros(0, dtype=np.int16)
        edge_target = np.zeros(0, dtype=np.int32)
    return ReachabilityGraph(
        net=net,
        _rows=rows,
        _keys=keys,
        indptr=indptr,
        edge_transition=edge_transition,
        edge_target=edge_target,
        expanded=expanded,
        complete=run.stop_reason is None,
        stop_reason=run.stop_reason,
        seconds=time.perf_counter() - start_time,
        out_degree=run.out_degree,
        parent=run.parent,
        parent_transition=run.parent_transition,
        level_offsets=run.level_offsets,
        found=run.found,
        edges_stored=store_edges,
        edge_count=run.n_edges,
        _codec=run.codec,
    )
