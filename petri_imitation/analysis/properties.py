"""Behavioural properties of bounded nets, read off the reachability graph.

Every function takes a net (explored with the limits given) or a ready
:class:`~petri_imitation.analysis.reachability.ReachabilityGraph`, and returns a small
result object with the verdict, a witness a user can replay (a firing sequence from the
start marking, see :meth:`ReachabilityGraph.path_to`) and ``complete``. On an
incomplete graph a verdict is given only where the states found already decide it
(a deadlock found is a deadlock); otherwise it is None.

Definitions follow Murata (1989) and the Model Checking Contest
(``shared/models/README.md``):

* a *dead marking* (deadlock) enables no transition;
* a transition is *dead* when no reachable marking enables it; the net is
  *quasi-live* (L1) when no transition is dead;
* a transition is *live* (L4) when from every reachable marking some continuation fires
  it; on a finite graph that holds iff every terminal strongly connected component (one
  no edge leaves) contains an edge labelled by it;
* a *home marking* is reachable from every reachable marking: the states of the single
  terminal component, when there is exactly one; the net is *reversible* when the start
  is a home marking (the graph is strongly connected);
* a place is *stable* when it holds the same count in every reachable marking;
* the bound of a place is its largest count; the net is *safe* when every bound is <= 1.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..petrinet.net import PetriNet
from . import _bit_extremes
from .reachability import DEFAULT_MAX_STATES, ReachabilityGraph, reachability_graph

#: What the property functions take: a net (explored with the limits given) or its graph.
NetOrGraph = PetriNet | ReachabilityGraph

__all__ = [
    "DeadlockResult", "DeadTransitionsResult", "LivenessResult", "HomeResult",
    "StablePlacesResult", "BoundsResult",
    "deadlocks", "dead_transitions", "is_quasi_live", "liveness", "is_live",
    "home_markings", "is_reversible", "stable_places", "place_bounds", "is_safe_graph",
    "terminal_components", "analysis_report",
]


def _graph(net_or_graph: NetOrGraph, max_states: int | None, max_seconds: float | None) -> ReachabilityGraph:
    if isinstance(net_or_graph, ReachabilityGraph):
        return net_or_graph
    if isinstance(net_or_graph, PetriNet):
        return reachability_graph(net_or_graph, max_states=max_states, max_seconds=max_seconds)
    raise TypeError(f"expected a PetriNet or a ReachabilityGraph, got {type(net_or_graph).__name__}")


def _cache(g: ReachabilityGraph) -> dict:
    cache = g.__dict__.get("_property_cache")
    if cache is None:
        cache = g.__dict__["_property_cache"] = {}
    return cache


@dataclass(frozen=True)
class DeadlockResult:
    """Dead markings found. ``found`` is True/False, or None when incomplete and none seen.

    ``states`` are the dead state indices (ascending), ``witness`` a firing sequence
    from the start to the first of them (None when there is none) and ``marking`` its
    marking as a tuple.
    """

    found: bool | None
    states: np.ndarray
    witness: list[str] | None
    marking: tuple[int, ...] | None
    complete: bool

    @property
    def count(self) -> int:
        """Number of dead markings found."""
        return int(self.states.shape[0])

    def __bool__(self) -> bool:
        return bool(self.found)


def deadlocks(net_or_graph: NetOrGraph, *, max_states: int | None = DEFAULT_MAX_STATES,
              max_seconds: float | None = None) -> DeadlockResult:
    """The dead markings (no transition enabled) and a firing sequence to one.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> r = deadlocks(thesis_example_net())
    >>> r.found, r.count, r.marking, len(r.witness)
    (True, 1, (0, 0, 0, 0, 1), 3)
    """
    g = _graph(net_or_graph, max_states, max_seconds)
    dead = g.dead_states()
    if dead.size:
        first = int(dead[0])  # lowest id = shallowest: BFS numbers states by depth
        return DeadlockResult(True, dead, g.path_to(first), g.marking(first).tokens, g.complete)
    return DeadlockResult(False if g.complete else None, dead, None, None, g.complete)


class _LazyPaths(Mapping[str, list[str]]):
    """``{name: firing sequence}`` built on first access: the path to a state, then a suffix.

    Many witnesses on a deep graph cost (names x depth) to write out; most users read few.
    """

    def __init__(self, g: ReachabilityGraph, targets: dict[str, tuple[int, list[str]]]) -> None:
        self._g = g
        self._targets = targets
        self._done: dict[str, list[str]] = {}

    def __getitem__(self, key: str) -> list[str]:
        if key not in self._done:
            state, suffix = self._targets[key]
            self._done[key] = self._g.path_to(state) + suffix
        return self._done[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._targets)

    def __len__(self) -> int:
        return len(self._targets)

    def __contains__(self, key: object) -> bool:
        return key in self._targets

    def __repr__(self) -> str:
        return repr(dict(self))


@dataclass(frozen=True)
class DeadTransitionsResult:
    """Transitions never enabled in a reachable marking.

    ``dead`` lists them (only certain when ``complete``); ``quasi_live`` (L1) is True when
    none is dead (already certain when every transition was seen firing); ``witnesses``
    maps each transition seen to a firing sequence from the start that ends with it.
    """

    dead: tuple[str, ...]
    quasi_live: bool | None
    witnesses: Mapping[str, list[str]]
    complete: bool


def dead_transitions(net_or_graph: NetOrGraph, *, max_states: int | None = DEFAULT_MAX_STATES,
                     max_seconds: float | None = None) -> DeadTransitionsResult:
    """The dead transitions, and for every other one a sequence that fires it (L1).

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> r = dead_transitions(thesis_example_net())
    >>> r.dead, r.quasi_live, r.witnesses["t3"][-1]
    ((), True, 't3')
    """
    g = _graph(net_or_graph, max_states, max_seconds)
    g._need_edges()
    ids = g.net.transition_ids
    seen, first_edge = _first_edges(g.edge_transition, len(ids))
    sources = np.searchsorted(g.indptr, first_edge, side="right") - 1
    witnesses = _LazyPaths(g, {ids[int(t)]: (int(s), [ids[int(t)]]) for t, s in zip(seen, sources, strict=True)})
    dead = tuple(t for t in ids if t not in witnesses)
    quasi: bool | None = True if not dead else (False if g.complete else None)
    return DeadTransitionsResult(dead, quasi, witnesses, g.complete)


#: Edges handled at a time by the blockwise graph analyses (bounds the temporaries).
EDGE_BLOCK = 1 << 20


def _first_edges(edge_transition: np.ndarray, n_t: int) -> tuple[np.ndarray, np.ndarray]:
    """The transitions labelling some edge (ascending) and the index of each one's first edge.

    Blockwise, so that no int64 array of the edges' size is made (``np.unique`` with
    ``return_index`` would argsort all of them).
    """
    first = np.full(n_t, -1, dtype=np.int64)
    missing = n_t
    for lo in range(0, edge_transition.shape[0], EDGE_BLOCK):
        if not missing:
            break
        labels, where = np.unique(edge_transition[lo:lo + EDGE_BLOCK], return_index=True)
        fresh = first[labels] < 0
        first[labels[fresh]] = where[fresh] + lo
        missing -= int(fresh.sum())
    seen = np.flatnonzero(first >= 0)
    return seen, first[seen]


def is_quasi_live(net_or_graph: NetOrGraph, **limits: Any) -> bool | None:
    """True when every transition can fire at least once (L1); None when undecided."""
    return dead_transitions(net_or_graph, **limits).quasi_live


def terminal_components(g: ReachabilityGraph) -> tuple[np.ndarray, np.ndarray]:
    """Strongly connected components of a complete graph: ``(labels, terminal)``.

    ``labels`` (n_states,) int32 gives each state's component; ``terminal`` (n_components,)
    bool marks the components no edge leaves (scipy's Pearce algorithm of
    ``scipy.sparse.csgraph.connected_components``, run on the graph's own CSR arrays).
    """
    cache = _cache(g)
    if "scc" not in cache:
        g._need_edges()
        n_comp, labels = _strong_components(g)
        terminal = np.ones(n_comp, dtype=bool)
        for src, tgt, _ in _edge_label_blocks(g, labels):
            terminal[src[src != tgt]] = False
        cache["scc"] = (labels, terminal)
    return cache["scc"]


def _strong_components(g: ReachabilityGraph) -> tuple[int, np.ndarray]:
    """``(count, labels)`` of the strongly connected components, labels int32 of shape (n_states,).

    Runs scipy's Pearce algorithm on the stored CSR arrays directly (int32 views, no
    float64 copy of the edges as ``connected_components``'s validation would make);
    falls back to the public function where the private entry point is missing.
    """
    n = g.n_states
    fits = g.n_edges < (1 << 31) and n < (1 << 31)
    import importlib

    try:
        traversal = importlib.import_module("scipy.sparse.csgraph._traversal")
    except ImportError:  # pragma: no cover - depends on the scipy version
        traversal = None
    _connected_components_directed = getattr(traversal, "_connected_components_directed", None)
    if fits and _connected_components_directed is not None:
        indices, indptr = _simple_csr(g)  # the private entry point loops on parallel edges
        labels = np.full(n, -1, dtype=np.int32)  # the algorithm's "not visited yet" mark
        try:
            count = int(_connected_components_directed(indices, indptr, labels))
            return count, labels
        except (TypeError, ValueError):  # pragma: no cover - a changed private signature
            pass
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    matrix = csr_matrix((np.ones(g.edge_target.shape[0], dtype=np.int8), g.edge_target, g.indptr), shape=(n, n))
    count, labels = connected_components(matrix, directed=True, connection="strong")
    return int(count), labels.astype(np.int32, copy=False)


def _sorted_unique(values: np.ndarray) -> np.ndarray:
    """``np.unique`` by sorting (numpy 2's hash-based ``unique`` is many times slower on int64)."""
    out = np.sort(values)
    if out.shape[0] > 1:
        keep = np.empty(out.shape[0], dtype=bool)
        keep[0] = True
        np.not_equal(out[1:], out[:-1], out=keep[1:])
        out = out[keep]
    return out


def _simple_csr(g: ReachabilityGraph) -> tuple[np.ndarray, np.ndarray]:
    """The graph's CSR arrays as int32 with parallel edges (several transitions between the
    same two states) merged, shapes (n_simple_edges,) and (n_states + 1,).

    The stored arrays themselves when there are none; otherwise built block by block (a
    block without parallel edges is a view of the stored targets until the end, so that
    checking a graph without any costs no copy of its edges).
    """
    n = g.n_states
    targets = g.edge_target.astype(np.int32, copy=False)
    parts: list[np.ndarray] = []
    counts = np.zeros(n, dtype=np.int32)
    merged = 0
    for lo, hi, e0, e1 in _state_blocks(g):
        local = np.repeat(np.arange(hi - lo, dtype=np.int64), np.diff(g.indptr[lo:hi + 1]))
        pairs = _sorted_unique(local * n + g.edge_target[e0:e1])
        if pairs.shape[0] == e1 - e0:  # sorted within each state already or not, the same edges
            parts.append(targets[e0:e1])
            counts[lo:hi] = np.diff(g.indptr[lo:hi + 1])
            continue
        merged += (e1 - e0) - pairs.shape[0]
        parts.append((pairs % n).astype(np.int32))
        counts[lo:hi] = np.bincount(pairs // n, minlength=hi - lo)
    indptr = np.zeros(n + 1, dtype=np.int32)
    np.cumsum(counts, out=indptr[1:])
    if not merged:
        parts.clear()
        return targets, indptr
    return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int32), indptr


def _state_blocks(g: ReachabilityGraph) -> Iterator[tuple[int, int, int, int]]:
    """``(first state, end state, first edge, end edge)`` of blocks of about ``EDGE_BLOCK`` edges."""
    n = g.n_states
    indptr = g.indptr
    lo = 0
    while lo < n:
        hi = int(np.searchsorted(indptr, indptr[lo] + EDGE_BLOCK, side="right")) - 1
        hi = min(n, max(hi, lo + 1))
        yield lo, hi, int(indptr[lo]), int(indptr[hi])
        lo = hi


def _edge_label_blocks(g: ReachabilityGraph, labels: np.ndarray) -> Iterator[tuple[np.ndarray, np.ndarray, slice]]:
    """``(source labels, target labels, edge slice)`` for blocks of about ``EDGE_BLOCK`` edges."""
    for lo, hi, e0, e1 in _state_blocks(g):
        src = np.repeat(labels[lo:hi], np.diff(g.indptr[lo:hi + 1]))
        yield src, labels[g.edge_target[e0:e1]], slice(e0, e1)


@dataclass(frozen=True)
class LivenessResult:
    """L4-liveness. ``live`` is True/False (None when the graph is incomplete).

    ``non_live`` lists the transitions that are not live; ``witnesses`` maps each to a
    firing sequence reaching a marking from which it can never fire again.
    """

    live: bool | None
    non_live: tuple[str, ...]
    witnesses: Mapping[str, list[str]]
    complete: bool

    def __bool__(self) -> bool:
        return bool(self.live)


def liveness(net_or_graph: NetOrGraph, *, max_states: int | None = DEFAULT_MAX_STATES,
             max_seconds: float | None = None) -> LivenessResult:
    """Which transitions are live (L4), from the terminal strongly connected components.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> r = liveness(thesis_example_net())
    >>> r.live, r.non_live, len(r.witnesses["t1"])  # after t1 t2 t3 nothing fires again
    (False, ('t1', 't2', 't3'), 3)
    """
    g = _graph(net_or_graph, max_states, max_seconds)
    if not g.complete:
        return LivenessResult(None, (), {}, False)
    labels, terminal = terminal_components(g)
    ids = g.net.transition_ids
    n_t = len(ids)
    term_ids = np.flatnonzero(terminal)
    pairs = _terminal_pairs(g, labels, terminal)  # component * n_t + transition, unique
    per_t = np.bincount(pairs % n_t, minlength=n_t)  # terminal components where t labels an edge
    non_live_mask = per_t < term_ids.shape[0]
    targets: dict[str, tuple[int, list[str]]] = {}
    if non_live_mask.any():
        # a representative state per terminal component: the smallest id (shallowest)
        rep = np.full(terminal.shape[0], g.n_states, dtype=np.int64)
        np.minimum.at(rep, labels, np.arange(g.n_states))
        for t in np.flatnonzero(non_live_mask).tolist():
            lacking = np.setdiff1d(term_ids, pairs[pairs % n_t == t] // n_t, assume_unique=True)
            targets[ids[t]] = (int(rep[lacking].min()), [])
    witnesses = _LazyPaths(g, targets)
    non_live = tuple(ids[t] for t in np.flatnonzero(non_live_mask).tolist())
    return LivenessResult(not non_live, non_live, witnesses, True)


def _terminal_pairs(g: ReachabilityGraph, labels: np.ndarray, terminal: np.ndarray) -> np.ndarray:
    """Unique ``component * n_t + transition`` over the edges inside terminal components (int64)."""
    n_t = g.net.n_transitions
    found: list[np.ndarray] = []
    for src, _, edges in _edge_label_blocks(g, labels):
        inside = terminal[src]
        if inside.any():
            found.append(_sorted_unique(src[inside].astype(np.int64) * n_t + g.edge_transition[edges][inside]))
    return _sorted_unique(np.concatenate(found)) if found else np.zeros(0, dtype=np.int64)


def is_live(net_or_graph: NetOrGraph, **limits: Any) -> bool | None:
    """True when every transition is live (L4); None when the graph is incomplete."""
    return liveness(net_or_graph, **limits).live


@dataclass(frozen=True)
class HomeResult:
    """Home markings: ``states`` (indices) reachable from every reachable marking.

    ``reversible`` is True when the start is one. When not reversible, ``witness`` is a
    firing sequence to a marking from which the start cannot be reached again.
    """

    states: np.ndarray
    reversible: bool | None
    witness: list[str] | None
    complete: bool

    @property
    def exists(self) -> bool:
        """Some home marking exists."""
        return bool(self.states.shape[0])


def home_markings(net_or_graph: NetOrGraph, *, max_states: int | None = DEFAULT_MAX_STATES,
                  max_seconds: float | None = None) -> HomeResult:
    """The home markings and reversibility (the start is a home marking).

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> r = home_markings(thesis_example_net())
    >>> r.reversible, r.states.tolist(), len(r.witness)
    (False, [4], 3)
    """
    g = _graph(net_or_graph, max_states, max_seconds)
    if not g.complete:
        return HomeResult(np.zeros(0, dtype=np.int64), None, None, False)
    labels, terminal = terminal_components(g)
    term_ids = np.flatnonzero(terminal)
    one_home = term_ids.shape[0] == 1  # the home states: the one terminal component, if only one
    states = np.flatnonzero(labels == term_ids[0]) if one_home else np.zeros(0, dtype=np.int64)
    reversible = bool(states.shape[0]) and labels[0] == term_ids[0]
    witness = None
    if not reversible:
        # a state outside the start's component that the start cannot be reached from:
        # any state of a terminal component other than the start's own
        other = np.flatnonzero(terminal[labels] & (labels != labels[0]))
        if other.size:
            witness = g.path_to(int(other[0]))
    return HomeResult(states, bool(reversible), witness, True)


def is_reversible(net_or_graph: NetOrGraph, **limits: Any) -> bool | None:
    """True when the start marking is reachable from every reachable marking."""
    return home_markings(net_or_graph, **limits).reversible


@dataclass(frozen=True)
class StablePlacesResult:
    """Places holding a constant count in every reachable marking (MCC StableMarking).

    ``places`` maps each stable place to its count; ``stable_marking`` is True when there
    is one, False when every place varies, None when the graph is incomplete and some
    place has not varied yet.
    ``witnesses`` maps each non-stable place to two firing sequences reaching markings
    with different counts in it.
    """

    places: dict[str, int]
    stable_marking: bool | None
    witnesses: dict[str, tuple[list[str], list[str]]]
    complete: bool


def stable_places(net_or_graph: NetOrGraph, *, max_states: int | None = DEFAULT_MAX_STATES,
                  max_seconds: float | None = None, witnesses: bool = False) -> StablePlacesResult:
    """The stable places; with ``witnesses=True`` also two sequences per varying place.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> stable_places(thesis_example_net()).places
    {}
    """
    g = _graph(net_or_graph, max_states, max_seconds)
    ids = g.net.place_ids
    if g.n_states == 0 or g.net.n_places == 0:
        return StablePlacesResult({}, False if g.complete else None, {}, g.complete)
    ext = _extremes(g)
    lo, hi = ext.low, ext.high
    stable = {ids[p]: int(lo[p]) for p in np.flatnonzero(lo == hi).tolist()}
    wit: dict[str, tuple[list[str], list[str]]] = {}
    if witnesses:
        for p in np.flatnonzero(lo != hi).tolist():
            wit[ids[p]] = (g.path_to(int(ext.low_state[p])), g.path_to(int(ext.high_state[p])))
    if stable:
        verdict: bool | None = True if g.complete else None
    else:
        verdict = False
    return StablePlacesResult(stable, verdict, wit, g.complete)


@dataclass(frozen=True)
class BoundsResult:
    """Largest counts seen: per place (``bounds``), in one place, and in a whole marking.

    Exact when ``complete``; lower bounds otherwise. ``safe`` is True when every bound
    is <= 1 (None when incomplete and not yet refuted). ``place_witness`` and
    ``marking_witness`` are firing sequences to markings reaching the two maxima.
    """

    bounds: dict[str, int]
    max_tokens_in_place: int
    max_tokens_in_marking: int
    safe: bool | None
    place_witness: list[str] = field(default_factory=list)
    marking_witness: list[str] = field(default_factory=list)
    complete: bool = True


def place_bounds(net_or_graph: NetOrGraph, *, max_states: int | None = DEFAULT_MAX_STATES,
                 max_seconds: float | None = None) -> BoundsResult:
    """Place bounds, the largest count in one place and in a marking, safeness.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> r = place_bounds(thesis_example_net())
    >>> r.max_tokens_in_place, r.max_tokens_in_marking, r.safe
    (1, 2, True)
    """
    g = _graph(net_or_graph, max_states, max_seconds)
    ids = g.net.place_ids
    if g.net.n_places == 0 or g.n_states == 0:
        return BoundsResult({}, 0, 0, True, [], [], g.complete)
    ext = _extremes(g)
    col_max = ext.high
    best_place = int(np.argmax(col_max))
    place_state = int(ext.high_state[best_place])
    top = int(col_max[best_place])
    safe: bool | None = top <= 1 if g.complete else (False if top > 1 else None)
    return BoundsResult(
        {p: int(v) for p, v in zip(ids, col_max.tolist(), strict=True)}, top, ext.top_total, safe,
        g.path_to(place_state), g.path_to(ext.top_total_state), g.complete,
    )


@dataclass(frozen=True)
class _Extremes:
    """Per-place least and largest counts with the first state of each, and the largest
    marking total with its first state."""

    low: np.ndarray          # (n_places,) int64
    high: np.ndarray         # (n_places,) int64
    low_state: np.ndarray    # (n_places,) int64, first state where the place holds ``low``
    high_state: np.ndarray   # (n_places,) int64, first state where the place holds ``high``
    top_total: int
    top_total_state: int


def _extremes(g: ReachabilityGraph) -> _Extremes:
    """One pass over the markings, block by block (the dense matrix is never built)."""
    cache = _cache(g)
    if "extremes" in cache:
        return cache["extremes"]
    packed = g.packed_keys()
    if packed is not None and _bit_extremes.applies(packed[0]) and g.n_states:  # safe: read off the words
        bits = _bit_extremes.bit_extremes(*packed)
        cache["extremes"] = _Extremes(bits.low, bits.high, bits.low_state, bits.high_state, bits.top_total,
                                      bits.top_total_state)
        return cache["extremes"]
    n_p = g.net.n_places
    low = np.full(n_p, np.iinfo(np.int64).max, dtype=np.int64)
    high = np.full(n_p, -1, dtype=np.int64)
    low_state = np.zeros(n_p, dtype=np.int64)
    high_state = np.zeros(n_p, dtype=np.int64)
    top_total, top_state = -1, 0
    places = np.arange(n_p)
    for first, rows in g.marking_blocks():
        for arg, extreme, at, better in ((rows.argmin(axis=0), low, low_state, np.less),
                                         (rows.argmax(axis=0), high, high_state, np.greater)):
            value = rows[arg, places].astype(np.int64)
            take = better(value, extreme)  # strictly: the first state keeps a tie (as np.argmin/argmax)
            extreme[take] = value[take]
            at[take] = first + arg[take]
        totals = rows.sum(axis=1, dtype=np.int64)
        best = int(np.argmax(totals))
        if int(totals[best]) > top_total:
            top_total, top_state = int(totals[best]), first + best
    cache["extremes"] = _Extremes(low, high, low_state, high_state, top_total, top_state)
    return cache["extremes"]


def is_safe_graph(net_or_graph: NetOrGraph, **limits: Any) -> bool | None:
    """True when no place holds more than one token in a reachable marking."""
    return place_bounds(net_or_graph, **limits).safe


def _remaining(deadline: float | None) -> float | None:
    import time

    return None if deadline is None else max(0.0, deadline - time.perf_counter())


def analysis_report(net: PetriNet, *, max_states: int | None = DEFAULT_MAX_STATES,
                    max_seconds: float | None = None, semiflow_seconds: float = 5.0,
                    engine: str = "explicit", max_bytes: int | None = None) -> dict:
    """Every figure of ``petri-imitation analyze`` as one JSON-ready dict.

    Boundedness is decided first, so that exploration never runs on: the state
    equation LP bounds every place (``bounded_method: "lp"``), else the Karp–Miller
    coverability test (:func:`~petri_imitation.analysis.coverability.is_bounded`) decides.
    An unbounded net gives ``bounded: false`` with ``unbounded_places`` and the string
    ``"inf"`` for the unbounded figures; a bounded one is explored within the limits and
    every property is read off its graph. A figure the limits kept from being known is
    None; on an incomplete graph ``states_found`` / ``edges_found`` count what was seen.

    ``engine`` is ``"explicit"``, ``"symbolic"`` (decision diagrams, safe nets; another net
    falls back to the explicit engine) or ``"auto"`` (:mod:`~petri_imitation.analysis.engines`);
    ``engine`` and ``engine_reason`` in the report say which answered and why. ``max_bytes``
    stops either engine past that resident size with ``stop_reason: "max_memory"``.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> r = analysis_report(thesis_example_net())
    >>> r["states"], r["edges"], r["deadlock_reachable"], r["live"], r["p_semiflows"]
    (5, 5, True, False, 2)
    """
    import time

    from ._packing import known_bounds

    t0, cpu0 = time.perf_counter(), time.process_time()
    # the stages stop a little before the limit: unwinding a stopped engine and assembling the
    # report take a tenth of a second on a big net under load, and the answer must come within it
    deadline = None if max_seconds is None else t0 + max_seconds - min(LIMIT_RESERVE_SECONDS,
                                                                     LIMIT_RESERVE_FRACTION * max_seconds)
    from .engines import ENGINES, symbolic_first

    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    start = np.asarray(net.initial_marking.tokens, dtype=np.int64)
    report: dict = {
        "net": net.id, "places": net.n_places, "transitions": net.n_transitions,
        "arcs": len(net.arcs),
    }
    clock = _StageClock(t0, deadline)
    if engine != "explicit":
        done, engine_reason = symbolic_first(net, engine, max_states=max_states, deadline=deadline,
                                             max_bytes=max_bytes, clock=clock)
        if done is not None:
            report.update(done)
            counts, stopped = _semiflow_counts(net, semiflow_seconds if deadline is None
                                               else min(semiflow_seconds, _remaining(deadline) or 0.0))
            report.update(counts)
            clock.done("semiflows", stopped=stopped)
            report["unbounded_places"] = []
            _structural_deadlock(net, report)
            report.update(clock.figures())
            report["seconds"] = round(time.perf_counter() - t0, 6)
            report["cpu_seconds"] = round(time.process_time() - cpu0, 6)
            return report
    else:
        engine_reason = "asked for (--engine explicit)"
    cells = net.n_places * net.n_transitions
    if cells > MAX_DENSE_CELLS:
        from .errors import AnalysisError

        raise AnalysisError(
            f"net {net.id!r} has {net.n_places:,} places and {net.n_transitions:,} transitions: the engine's "
            f"dense matrices (I, O, C) would take {3 * 8 * cells / 2**30:.1f} GB; nets past "
            f"{MAX_DENSE_CELLS:,} place x transition cells need a sparse engine, which this version lacks")
    report["engine"] = "explicit"
    report["engine_reason"] = engine_reason
    bounds = known_bounds(net, start)
    clock.done("bounds")
    bounded: bool | None
    pump = None
    if all(b is not None for b in bounds):
        bounded, method = True, "lp"
    else:
        from .coverability import is_bounded

        cov_states = 100_000 if max_states is None else min(max_states, 100_000)
        # boundedness gets at most a third of what is left: the exploration needs the rest
        share = None if deadline is None else max(0.0, (deadline - time.perf_counter()) / 3)
        r = is_bounded(net, max_states=cov_states, max_seconds=share)
        bounded, method = r.bounded, r.method
        if r.witness is not None:
            pump = {"prefix": list(r.witness.prefix), "pump": list(r.witness.pump),
                    "places": list(r.witness.places)}
        clock.done("boundedness", stopped=r.bounded is None and r.stop_reason == "max_seconds")
    report["bounded_method"] = method
    if bounded is False:
        report.update(_unbounded_figures(net, max_states, deadline))
        clock.done("exploration", stopped=report.get("coverability_complete") is False)
        tail: dict = {"unbounded_witness": pump}
    else:
        report.update(_bounded_figures(net, max_states, deadline, bounds, bounded, clock))
        tail = {"unbounded_places": []}
    counts, stopped = _semiflow_counts(net, semiflow_seconds if deadline is None
                                       else min(semiflow_seconds, _remaining(deadline) or 0.0))
    report.update(counts)
    clock.done("semiflows", stopped=stopped)
    report.update(tail)
    _structural_deadlock(net, report)
    report.update(clock.figures())
    report["seconds"] = round(time.perf_counter() - t0, 6)
    report["cpu_seconds"] = round(time.process_time() - cpu0, 6)
    return report


def _structural_deadlock(net: PetriNet, report: dict) -> None:
    """A deadlock verdict the limits left unknown, decided from the structure where a transition is
    never disabled (:mod:`.always_enabled`): ``deadlock_reachable: false``, ``deadlock_method: "structural"``."""
    if report.get("deadlock_reachable") is not None:
        return
    from .always_enabled import structural_deadlock_freedom

    free = structural_deadlock_freedom(net)
    if free is not None:
        report.update(deadlock_reachable=False, deadlock_method="structural", deadlock_reason=free)


def _bounded_figures(net: PetriNet, max_states: int | None, deadline: float | None, bounds: list[int | None],
                     bounded: bool | None, clock: _StageClock) -> dict:
    """The figures of :func:`analysis_report` read off the reachability graph of a net not shown unbounded."""
    try:
        g = reachability_graph(net, max_states=max_states, max_seconds=_remaining(deadline),
                               bounds=bounds)
    except MemoryError:
        clock.done("exploration")
        return out_of_memory_figures()
    clock.done("exploration", stopped=g.stop_reason == "max_seconds")
    return graph_figures(g, bounded, clock)


def out_of_memory_figures() -> dict:
    """The figures of an exploration the memory limit stopped: every one unknown, ``stop_reason: "max_memory"``."""
    keys = ("states", "edges", "states_found", "edges_found", "bounded", "safe", "max_tokens_in_place",
            "max_tokens_in_marking", "deadlock_reachable", "dead_markings", "deadlock_witness", "quasi_live",
            "dead_transitions", "live", "non_live_transitions", "reversible", "home_markings",
            "stable_marking", "stable_places", "place_bounds")
    return {**dict.fromkeys(keys), "complete": False, "stop_reason": "max_memory"}


def graph_figures(g: ReachabilityGraph, bounded: bool | None, clock: _StageClock) -> dict:
    """The bounded-net figures of :func:`analysis_report` read off an explored graph."""
    complete = g.complete
    b = place_bounds(g)
    d = deadlocks(g)
    dt = dead_transitions(g)
    lv = liveness(g)
    home = home_markings(g)
    st = stable_places(g)
    clock.done("graph analyses")
    return {
        "states": g.n_states if complete else None,
        "edges": g.n_edges if complete else None,
        "complete": complete,
        "stop_reason": g.stop_reason,
        "states_found": g.n_states,
        "edges_found": g.n_edges,
        "bounded": True if (bounded or complete) else None,
        "safe": b.safe,
        "max_tokens_in_place": b.max_tokens_in_place if complete else None,
        "max_tokens_in_marking": b.max_tokens_in_marking if complete else None,
        "deadlock_reachable": d.found,
        "dead_markings": d.count if complete else None,
        "deadlock_witness": d.witness,
        "quasi_live": dt.quasi_live,
        "dead_transitions": list(dt.dead) if complete else None,
        "live": lv.live,
        "non_live_transitions": list(lv.non_live) if complete else None,
        "reversible": home.reversible,
        "home_markings": int(home.states.shape[0]) if complete else None,
        "stable_marking": st.stable_marking,
        "stable_places": st.places if complete else None,
        "place_bounds": b.bounds if complete else None,
    }


class _StageClock:
    """Seconds per stage of :func:`analysis_report`, and the first stage the time limit stopped."""

    def __init__(self, t0: float, deadline: float | None) -> None:
        import time

        self.last = t0
        self.deadline = deadline
        self.seconds: dict[str, float] = {}
        self.stopped: str | None = None
        self._now = time.perf_counter

    def done(self, stage: str, *, stopped: bool = False) -> None:
        now = self._now()
        self.seconds[stage] = round(now - self.last, 6)
        self.last = now
        late = self.deadline is not None and (stopped or now > self.deadline)
        if late and self.stopped is None:
            self.stopped = stage

    def figures(self) -> dict:
        """``stage_seconds`` and ``stopped_in`` (None when no stage was stopped by the time limit)."""
        return {"stage_seconds": dict(self.seconds), "stopped_in": self.stopped}


#: States explored at most on an unbounded net, looking for a dead marking.
UNBOUNDED_EXPLORATION_STATES = 10_000


def _unbounded_figures(net: PetriNet, max_states: int | None, deadline: float | None) -> dict:
    """The figures of an unbounded net: every unbounded place with a pump, L1 from the
    Karp–Miller graph, deadlocks from a limited exploration (found, or None with a reason)."""
    from .coverability import coverability_graph, unbounded_witnesses

    limit = UNBOUNDED_EXPLORATION_STATES if max_states is None else min(max_states, UNBOUNDED_EXPLORATION_STATES)
    cov = coverability_graph(net, max_states=limit, max_seconds=_remaining(deadline))
    places = cov.unbounded_places
    pumps = unbounded_witnesses(net, places, graph=cov, max_nodes=20_000)
    rg = reachability_graph(net, max_states=limit, max_seconds=_remaining(deadline))
    d = deadlocks(rg)
    dt = dead_transitions(rg)
    dead = cov.dead_transitions
    if dead is not None:
        quasi: bool | None = not dead
    else:
        quasi = True if not dt.dead else None
    live: bool | None = None
    if net.n_transitions and (d.found or dead):
        live = False
    out: dict = {
        "states": "inf", "edges": "inf", "complete": False, "bounded": False, "safe": False,
        "max_tokens_in_place": "inf", "max_tokens_in_marking": "inf",
        "coverability_nodes": cov.n_states, "coverability_complete": cov.complete,
        "unbounded_places": list(places),
        "unbounded_witnesses": {p: {"prefix": list(w.prefix), "pump": list(w.pump)} for p, w in pumps.items()},
        "deadlock_reachable": True if d.found else None,
        "dead_markings": None,
        "deadlock_witness": d.witness,
        "quasi_live": quasi,
        "dead_transitions": None if dead is None else list(dead),
        "live": live, "reversible": None, "stable_marking": None,
        "states_found": rg.n_states, "edges_found": rg.n_edges,
    }
    if not d.found:
        from .always_enabled import structural_deadlock_freedom

        free = structural_deadlock_freedom(net)
        if free is not None:
            out.update(deadlock_reachable=False, dead_markings=0, deadlock_method="structural", deadlock_reason=free)
        else:
            out["deadlock_reason"] = (
                f"no dead marking among the {rg.n_states} markings explored ({rg.stop_reason}); "
                "the coverability graph does not decide deadlocks of an unbounded net")
    if live is None:
        out["live_reason"] = "liveness of an unbounded net is not decided by the coverability graph"
    if not cov.complete:
        out["unbounded_places_reason"] = (
            f"the coverability graph stopped at {cov.n_states} nodes ({cov.stop_reason}): "
            "the places listed are unbounded, others may be too")
    return out


#: Seconds before ``max_seconds`` at which :func:`analysis_report`'s stages stop (at most), to return within it.
LIMIT_RESERVE_SECONDS = 0.25

#: Fraction of ``max_seconds`` kept for the same purpose on short limits.
LIMIT_RESERVE_FRACTION = 0.02

#: Largest ``n_places * n_transitions`` :func:`analysis_report` takes (its matrices are dense int64).
MAX_DENSE_CELLS = 60_000_000

#: Memory the report's semiflow computation may take (bytes; the tableau's estimate).
SEMIFLOW_MAX_BYTES = 800 * 2**20


def _semiflow_counts(net: PetriNet, seconds: float) -> tuple[dict, bool]:
    """:func:`_dense_semiflow_counts`, or None with a reason past :data:`MAX_DENSE_CELLS` (dense tableaux)."""
    cells = net.n_places * net.n_transitions
    if cells > MAX_DENSE_CELLS:
        why = (f"{net.n_places:,} places x {net.n_transitions:,} transitions is past the {MAX_DENSE_CELLS:,} "
               "cells of the dense semiflow tableau")
        return {"p_semiflows": None, "p_semiflows_reason": why, "t_semiflows": None, "t_semiflows_reason": why}, False
    return _dense_semiflow_counts(net, seconds)


def _dense_semiflow_counts(net: PetriNet, seconds: float) -> tuple[dict, bool]:
    """Numbers of minimal P- and T-semiflows within ``seconds`` (half each, then what is left).

    A count is None when its computation stopped, with ``<key>_reason`` saying why (time,
    rows or memory; :func:`~petri_imitation.analysis.invariants.p_semiflows` refuses a
    tableau too large from the start at once). The flag is True when the time limit stopped one.
    """
    import time

    from .invariants import p_semiflows, t_semiflows

    out: dict = {}
    stopped = False
    end = time.perf_counter() + seconds
    for i, (key, fn) in enumerate((("p_semiflows", p_semiflows), ("t_semiflows", t_semiflows))):
        res = fn(net, max_seconds=max((end - time.perf_counter()) / (2 - i), 0.05), max_bytes=SEMIFLOW_MAX_BYTES)
        out[key] = len(res) if res.complete else None
        if not res.complete:
            out[f"{key}_reason"] = res.detail
            stopped = stopped or res.stop_reason == "max_seconds"
    return out, stopped
