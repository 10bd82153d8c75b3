"""The numpy BFS engine: semantics, limits, codecs, early stop, against a plain reference BFS."""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import petri_imitation.analysis._explore_scalar as scalar
from petri_imitation.analysis import AnalysisError, reachability_graph
from petri_imitation.analysis._packing import PackedCodec, PairCodec, RowCodec, WordsCodec, codec_for
from petri_imitation.petrinet import PetriNet, thesis_example_net

from ..nets import parallel_buffers
from ..strategies import random_nets

PATHS = {  # (handover after this many states, or before a frontier this large; the compiled loop if built)
    "scalar": (10**9, 10**9, True),          # the scalar engine all the way (its compiled loop when built)
    "scalar-python": (10**9, 10**9, False),  # the same with its pure-Python loop forced
    "vector": (0, 0, True),                  # numpy from the start state on
    "hybrid": (4, 3, True),                  # a few levels in Python, then numpy
    "hybrid-python": (4, 3, False),
}


@contextmanager
def engine_path(name: str):
    """Force one exploration path of the engine (module thresholds and kernel, restored after)."""
    old = scalar.HANDOVER_STATES, scalar.HANDOVER_FRONTIER, scalar.KERNEL
    scalar.HANDOVER_STATES, scalar.HANDOVER_FRONTIER, compiled = PATHS[name]
    if not compiled:
        scalar.KERNEL = None
    try:
        yield
    finally:
        scalar.HANDOVER_STATES, scalar.HANDOVER_FRONTIER, scalar.KERNEL = old


def explore_on(path: str, net, **kwargs):
    with engine_path(path):
        return reachability_graph(net, **kwargs)


def assert_same_graph(a, b):
    """Identical results: states, numbering, edges, BFS tree, levels, flags."""
    assert np.array_equal(a.markings.astype(np.int64), b.markings.astype(np.int64))
    for name in ("indptr", "edge_transition", "edge_target", "expanded", "out_degree", "parent",
                 "parent_transition", "level_offsets"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert (a.complete, a.stop_reason, a.found, a.n_edges, a.edges_stored) == \
        (b.complete, b.stop_reason, b.found, b.n_edges, b.edges_stored)


def reference_graph(net: PetriNet, limit: int = 1500):
    """Plain BFS with the engine's own firing rule: ({marking: id}, {(src, t, dst)})."""
    start = net.initial_marking
    index = {start: 0}
    queue = [start]
    edges = set()
    for m in queue:
        for t in net.enabled_transitions(m):
            m2 = net.fire(m, t)
            if m2 not in index:
                index[m2] = len(index)
                queue.append(m2)
                if len(index) > limit:
                    return None
            edges.add((m.tokens, t, m2.tokens))
    return index, edges


def graph_sets(g):
    ids = g.net.transition_ids
    markings = {tuple(int(v) for v in row) for row in g.markings}
    edges = {
        (tuple(int(v) for v in g.markings[s]), ids[t], tuple(int(v) for v in g.markings[d]))
        for s, t, d in zip(g.edge_source, g.edge_transition, g.edge_target, strict=True)
    }
    return markings, edges


@pytest.mark.parametrize("path", list(PATHS))
@settings(max_examples=40, deadline=None)
@given(net=random_nets(capacities=True))
def test_matches_reference_bfs(path, net):
    ref = reference_graph(net)
    g = explore_on(path, net, max_states=2000)
    if ref is None:
        assert not g.complete or g.n_states > 1500
        return
    index, edges = ref
    assert g.complete
    markings, got_edges = graph_sets(g)
    assert markings == {m.tokens for m in index}
    assert got_edges == edges
    assert g.n_edges == len(edges)
    assert tuple(g.markings[0]) == net.initial_marking.tokens
    # CSR sorted by source, every state's path replays to its marking
    assert np.all(np.diff(g.edge_source) >= 0)
    for s in range(0, g.n_states, max(1, g.n_states // 7)):
        seq = g.path_to(s)
        assert net.fire_sequence(None, seq)[-1].tokens == tuple(int(v) for v in g.markings[s])
        assert len(seq) == g.depth(s)


def test_self_loop_needs_its_token():
    net = PetriNet()
    net.add_place("p")            # empty
    net.add_place("q", tokens=1)
    net.add_transition("loop")
    net.add_arc("p", "loop")
    net.add_arc("loop", "p")
    net.add_arc("q", "loop")
    net.add_arc("loop", "q")
    g = reachability_graph(net)
    assert g.n_states == 1 and g.n_edges == 0 and list(g.dead_states()) == [0]


def test_capacity_strict_rule_and_weights():
    net = PetriNet()
    net.add_place("a", tokens=4)
    net.add_place("b", capacity=3)
    net.add_transition("t")
    net.add_arc("a", "t", weight=2)
    net.add_arc("t", "b", weight=2)
    g = reachability_graph(net)
    # (4,0) -> (2,2); from (2,2) firing would put 4 > 3 tokens in b: not enabled
    assert {tuple(int(v) for v in r) for r in g.markings} == {(4, 0), (2, 2)}
    assert g.n_edges == 1 and g.complete


def unbounded_counter():
    net = PetriNet()
    net.add_place("p")
    net.add_place("run", tokens=1)
    net.add_transition("gen")
    net.add_arc("run", "gen")
    net.add_arc("gen", "run")
    net.add_arc("gen", "p", weight=3)
    return net


def test_widening_on_unbounded_net_and_state_limit():
    g = reachability_graph(unbounded_counter(), max_states=2000)
    assert not g.complete and g.stop_reason == "max_states" and g.n_states == 2000
    assert sorted(int(v) for v in g.markings[:, 0]) == [3 * i for i in range(2000)]
    assert g.expanded.sum() == 1999 and not g.expanded[-1]
    assert g.n_edges == 1999
    assert g.index_of((3 * 1999, 1)) == 1999 and g.index_of((1, 1)) is None
    assert g.index_of((10**9, 1)) is None


def test_time_limit_marks_incomplete():
    g = reachability_graph(unbounded_counter(), max_states=None, max_seconds=0.2)
    assert not g.complete and g.stop_reason == "max_seconds" and g.n_states > 10


def test_max_states_must_be_positive():
    with pytest.raises(AnalysisError):
        reachability_graph(thesis_example_net(), max_states=0)


@pytest.mark.parametrize("n, size, kind", [(3, 3, PackedCodec), (40, 1, PairCodec), (60, 1, WordsCodec),
                                           (33, 3, WordsCodec)])
def test_codecs_agree(n, size, kind):
    net = parallel_buffers(n, size)
    limit = 20_000
    g = explore_on("vector", net, max_states=limit, bounds=[size] * (2 * n))  # sound bounds
    assert isinstance(g._codec, kind)
    expected = min((size + 1) ** n, limit)
    assert g.n_states == expected
    assert len({r.tobytes() for r in g.markings}) == g.n_states
    assert np.all(g.markings.reshape(-1, n, 2).sum(axis=2) == size)
    if g.complete:
        assert g.n_edges == (size + 1) ** n * n * 2 * size // (size + 1)
    i = g.n_states - 1
    assert g.index_of(tuple(int(v) for v in g.markings[i])) == i
    unsized = explore_on("vector", net, max_states=limit)  # no bounds given: widened on demand
    assert_same_graph(unsized, g)  # every codec numbers a level in the same canonical order
    assert_same_graph(explore_on("scalar", net, max_states=limit), g)
    assert_same_graph(explore_on("hybrid", net, max_states=limit), g)


def test_words_and_row_codecs_round_trip_in_canonical_order():
    rng = np.random.default_rng(1)
    rows = rng.integers(0, 4, size=(500, 70))
    rows[:, 3] = rng.integers(0, 2**62, size=500)
    incidence = np.zeros((1, 70), dtype=np.int64)
    words = codec_for(incidence, [62 if p == 3 else 2 for p in range(70)], [True] * 70)
    rows_codec = codec_for(incidence, [63] + [2] * 69, [True] * 70)
    assert isinstance(words, WordsCodec) and isinstance(rows_codec, RowCodec)
    keys = words.encode(rows)
    assert (words.decode(keys) == rows).all()
    assert (np.argsort(keys, kind="stable") == np.lexsort(rows.T)).all()  # byte order is canonical order
    small = rows % 2
    assert (rows_codec.decode(rows_codec.encode(small), np.int64) == small).all()


def test_store_edges_false_counts_the_same():
    net = parallel_buffers(5, 2)
    full = reachability_graph(net)
    light = reachability_graph(net, store_edges=False)
    assert light.n_states == full.n_states and light.n_edges == full.n_edges
    assert not light.edges_stored and light.edge_target.shape == (0,)
    assert np.array_equal(light.out_degree, np.diff(full.indptr))
    with pytest.raises(AnalysisError):
        light.to_networkx()
    seq = light.path_to(light.n_states - 1)
    assert net.fire_sequence(None, seq)[-1].tokens == tuple(int(v) for v in light.markings[-1])


@given(st.integers(0, 4), st.integers(0, 4))
@settings(max_examples=20, deadline=None)
def test_stop_when_finds_a_shortest_path(a, b):
    net = parallel_buffers(2, 4)
    target = (4 - a, a, 4 - b, b)
    g = reachability_graph(net, stop_when=lambda m: np.all(m == target, axis=1))
    assert g.found is not None
    assert tuple(int(v) for v in g.markings[g.found]) == target
    seq = g.path_to(g.found)
    assert len(seq) == a + b
    assert net.fire_sequence(None, seq)[-1].tokens == target
    if a + b:
        assert g.stop_reason == "found" and not g.complete


def test_stop_when_never_true_explores_all():
    g = reachability_graph(thesis_example_net(), stop_when=lambda m: np.zeros(len(m), bool))
    assert g.complete and g.found is None and g.n_states == 5


def test_networkx_export():
    g = reachability_graph(thesis_example_net())
    nxg = g.to_networkx()
    assert nxg.number_of_edges() == g.n_edges
    assert {d["transition"] for *_, d in nxg.edges(data=True)} == {"t1", "t2", "t3"}


@settings(max_examples=40, deadline=None)
@given(net=random_nets(capacities=True, max_tokens=4), store_edges=st.booleans(),
       limit=st.one_of(st.none(), st.integers(1, 60)), place=st.integers(0, 5), level=st.integers(1, 4))
def test_all_paths_give_identical_graphs(net, store_edges, limit, place, level):
    """Scalar, numpy and hybrid explorations agree array for array, with limits and stop_when."""
    p = place % net.n_places
    kwargs = dict(max_states=limit if limit is not None else 3000, store_edges=store_edges)
    if place % 2:
        kwargs["stop_when"] = lambda m: m[:, p] >= level
    runs = [explore_on(path, net, **kwargs) for path in PATHS]
    for other in runs[1:]:
        assert_same_graph(runs[0], other)
    g = runs[0]
    if g.found is not None:
        assert g.markings[g.found, p] >= level
        assert not np.any(g.markings[:g.found, p] >= level)
    for i in range(0, g.n_states, max(1, g.n_states // 5)):
        assert g.index_of(tuple(int(v) for v in g.markings[i])) == i


@pytest.mark.parametrize("path", list(PATHS))
def test_widening_in_every_path(path):
    g = explore_on(path, unbounded_counter(), max_states=300)
    assert g.n_states == 300 and g.stop_reason == "max_states"
    assert sorted(int(v) for v in g.markings[:, 0]) == [3 * i for i in range(300)]
    assert g.path_to(299) == ["gen"] * 299


def test_parent_is_smallest_transition_then_smallest_source():
    """A state reached from two sources takes the edge of the smaller transition index."""
    net = PetriNet()
    net.add_place("s", tokens=1)
    net.add_place("a")
    net.add_place("b")
    net.add_place("goal")
    for t in ("t0", "u1", "u2", "t3"):
        net.add_transition(t)
    # fire order matters: transition indices are t0 < u1 < u2 < t3
    net.add_arc("s", "u1")
    net.add_arc("u1", "a")
    net.add_arc("s", "u2")
    net.add_arc("u2", "b")
    net.add_arc("a", "t0")
    net.add_arc("t0", "goal")
    net.add_arc("b", "t3")
    net.add_arc("t3", "goal")
    for path in PATHS:
        g = explore_on(path, net)
        goal = g.index_of((0, 0, 0, 1))
        assert g.path_to(goal) == ["u1", "t0"], path


def test_scalar_widening_of_narrow_fields():
    """Past 32 places the scalar fields start 2 or 4 bits wide and widen as counts grow."""
    net = parallel_buffers(20, 1)          # 40 places: narrow fields
    net.add_place("a", tokens=3)
    net.add_place("b")
    net.add_transition("pump")
    net.add_arc("a", "pump")
    net.add_arc("pump", "b", weight=3)  # b reaches 9 > 7
    graphs = {path: explore_on(path, net, max_states=5000) for path in PATHS}
    assert int(graphs["scalar"].markings[:, -1].max()) == 9
    for path in PATHS:
        assert_same_graph(graphs["scalar"], graphs[path])


@pytest.mark.parametrize("path", ["scalar", "scalar-python"])
def test_time_limit_in_the_scalar_engine(path):
    with engine_path(path):
        g = reachability_graph(unbounded_counter(), max_states=None, max_seconds=0.05)
    assert not g.complete and g.stop_reason == "max_seconds" and g.n_states > 10
    assert g.expanded.sum() == g.n_states - 1       # every level but the last is expanded
    assert g.path_to(g.n_states - 1) == ["gen"] * (g.n_states - 1)
