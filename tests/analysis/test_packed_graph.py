"""Packed markings in the reachability graph, the hashed state store, blockwise analyses."""

from __future__ import annotations

import numpy as np
import pytest

import petri_imitation.analysis._packing as packing
import petri_imitation.analysis.properties as props
from petri_imitation.analysis import AnalysisError
from petri_imitation.analysis.properties import (
    analysis_report,
    dead_transitions,
    deadlocks,
    home_markings,
    liveness,
    place_bounds,
    stable_places,
    terminal_components,
)

from ..nets import parallel_buffers
from .test_reachability_engine import assert_same_graph, explore_on


def ring_with_sink(n: int) -> object:
    """Buffers in parallel (a large, varied state space) until ``stop`` takes the token every
    ``put`` needs; then the buffers drain into one dead marking."""
    net = parallel_buffers(n, 2)
    net.add_place("run", tokens=1)
    net.add_transition("stop")
    net.add_arc("run", "stop")
    for i in range(n):
        net.add_arc("run", f"put{i}")
        net.add_arc(f"put{i}", "run")
    return net


@pytest.fixture(scope="module")
def packed_graph():
    g = explore_on("vector", parallel_buffers(33, 3), max_states=20_000)  # WordsCodec, 4 words
    assert g.markings_packed
    return g


def test_accessors_match_the_dense_matrix(packed_graph):
    g = packed_graph
    dense = explore_on("scalar", parallel_buffers(33, 3), max_states=20_000)  # decoded by the scalar engine
    assert not dense.markings_packed
    rows = g.marking_rows(100, 140, np.int64)
    assert rows.shape == (40, 66) and np.array_equal(rows, dense.markings[100:140])
    blocks = list(g.marking_blocks(block_states=7_000))
    assert [lo for lo, _ in blocks] == [0, 7_000, 14_000]
    assert np.array_equal(np.concatenate([b for _, b in blocks]), dense.markings)
    assert np.array_equal(g.place_column(5), dense.markings[:, 5])
    assert np.array_equal(g.place_column("full3"), dense.markings[:, 7])
    assert np.array_equal(g.place_sum([0, 1, 9]), dense.markings[:, [0, 1, 9]].sum(axis=1))
    assert tuple(g.marking(12_345)) == tuple(int(v) for v in dense.markings[12_345])
    assert g.markings_packed  # none of these built the dense matrix
    with pytest.raises(AnalysisError):
        g.place_column(66)
    with pytest.raises(AnalysisError):
        g.marking(20_000)


def test_markings_property_decodes_once_and_caches():
    g = explore_on("vector", parallel_buffers(12, 2), max_states=None)
    packed_bytes = g.marking_nbytes
    m = g.markings
    assert m is g.markings and not g.markings_packed
    assert m.shape == (3 ** 12, 24) and m.dtype == np.int8
    assert g.marking_nbytes == packed_bytes + m.nbytes
    assert packed_bytes == 8 * 3 ** 12  # one int64 key a marking (PackedCodec)


def test_analyses_never_build_the_dense_matrix():
    net = ring_with_sink(9)
    g = explore_on("vector", net, max_states=None)
    assert g.complete and g.markings_packed
    b, d, dt = place_bounds(g), deadlocks(g), dead_transitions(g)
    lv, home, st = liveness(g), home_markings(g), stable_places(g, witnesses=True)
    assert g.markings_packed
    m = explore_on("scalar", net, max_states=None).markings.astype(np.int64)  # the reference: dense
    assert b.bounds == {p: int(v) for p, v in zip(net.place_ids, m.max(axis=0).tolist(), strict=True)}
    assert b.max_tokens_in_marking == int(m.sum(axis=1).max())
    assert d.found and d.marking == tuple(int(v) for v in m[int(d.states[0])])
    assert np.array_equal(d.states, np.flatnonzero(g.out_degree == 0))
    assert set(dt.dead) == set() and lv.live is False and home.reversible is False
    assert set(st.places) == set() and len(st.witnesses) == net.n_places
    for p, (low_path, high_path) in st.witnesses.items():  # replayable, reaching the least and largest counts
        j = net.place_index(p)
        assert net.fire_sequence(None, low_path)[-1].tokens[j] == m[:, j].min()
        assert net.fire_sequence(None, high_path)[-1].tokens[j] == m[:, j].max()


def test_strong_components_match_the_public_scipy_function(monkeypatch):
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    g = explore_on("vector", ring_with_sink(7), max_states=None)
    labels, terminal = terminal_components(g)
    n = g.n_states
    matrix = csr_matrix((np.ones(g.n_edges), g.edge_target, g.indptr), shape=(n, n))
    count, ref = connected_components(matrix, directed=True, connection="strong")
    assert terminal.shape == (count,)
    pairs = np.unique(np.stack([labels.astype(np.int64), ref.astype(np.int64)]), axis=1)
    assert pairs.shape[1] == count == len(np.unique(labels))  # the same partition
    # and the public fallback gives the same verdicts
    fallback = explore_on("vector", ring_with_sink(7), max_states=None)
    monkeypatch.setattr(props, "_strong_components", lambda gr: _public_components(gr))
    assert liveness(fallback).non_live == liveness(g).non_live
    assert home_markings(fallback).states.tolist() == home_markings(g).states.tolist()


def test_strong_components_with_parallel_edges():
    """Two transitions between the same states (parallel edges) are merged before scipy's Pearce."""
    from petri_imitation.petrinet import PetriNet

    net = PetriNet("twins")
    for p, tokens in (("a", 1), ("b", 0), ("c", 0)):
        net.add_place(p, tokens=tokens)
    for t, src, dst in (("t1", "a", "b"), ("t2", "a", "b"), ("back", "b", "a"), ("out", "b", "c")):
        net.add_transition(t)
        net.add_arc(src, t)
        net.add_arc(t, dst)
    g = explore_on("vector", net, max_states=None)
    labels, terminal = terminal_components(g)
    assert g.n_edges == 4 and g.n_states == 3
    assert labels[0] == labels[1] != labels[2] and terminal.tolist().count(True) == 1
    assert liveness(g).live is False and deadlocks(g).found


def _public_components(g):
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    n = g.n_states
    matrix = csr_matrix((np.ones(g.n_edges), g.edge_target, g.indptr), shape=(n, n))
    count, labels = connected_components(matrix, directed=True, connection="strong")
    return int(count), labels.astype(np.int32)


#: Weak hashes: all multipliers 1 (the hash is the sum of the pieces: many collisions, and every
#: hash below 2**32, so every stored 32-bit part is equal), 0 (every hash equal), and one odd
#: constant (the collisions of 1, spread over the high bits).
WEAK_MULTIPLIERS = [1, 0, 0x9E3779B97F4A7C15]


@pytest.mark.parametrize("multiplier", WEAK_MULTIPLIERS)
@pytest.mark.parametrize("n, size", [(40, 1), (33, 3)])  # PairCodec, WordsCodec
def test_hash_collisions_keep_the_graph_exact(monkeypatch, multiplier, n, size):
    """With a weak hash the graph is unchanged (the store resolves runs of equal hashes in bulk)."""
    net = parallel_buffers(n, size)
    expected = explore_on("scalar", net, max_states=20_000)
    monkeypatch.setattr(packing, "_HASH_MULTIPLIERS", np.full(4096, multiplier, dtype=np.uint64))
    got = explore_on("vector", net, max_states=20_000)
    assert not got._codec.exact_hash
    assert_same_graph(got, expected)


def test_report_on_a_packed_graph_matches_the_scalar_one():
    net = ring_with_sink(8)
    got = analysis_report(net)
    import petri_imitation.analysis._explore_scalar as scalar

    old = scalar.HANDOVER_STATES, scalar.HANDOVER_FRONTIER
    scalar.HANDOVER_STATES, scalar.HANDOVER_FRONTIER = 10**9, 10**9
    try:
        ref = analysis_report(net)
    finally:
        scalar.HANDOVER_STATES, scalar.HANDOVER_FRONTIER = old
    drop = {"seconds", "cpu_seconds", "stage_seconds"}
    assert {k: v for k, v in got.items() if k not in drop} == {k: v for k, v in ref.items() if k not in drop}
    assert got["states"] == ref["states"] == 2 * 3 ** 8 and got["dead_markings"] == 1
