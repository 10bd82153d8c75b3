"""Memory of the explorer's big levels and of the graph analyses: temporaries, not copies."""

from __future__ import annotations

import tracemalloc

import numpy as np

from petri_imitation.analysis import properties, reachability_graph
from petri_imitation.analysis._dedup import Level, spread_range
from tests.nets import parallel_buffers


def test_spread_range_is_a_slice_of_spread():
    rng = np.random.default_rng(4)
    sizes = rng.integers(1, 6, size=300)
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
    n = int(sizes.sum())
    level = Level(order=np.arange(n), starts=starts, first=starts, hashes=np.zeros(300, np.uint64),
                  keys=np.zeros(300, np.int64))
    values = rng.integers(-1, 10**6, size=300).astype(np.int32)
    whole = level.spread(values)
    assert whole.shape == (n,)
    for lo, hi in [(0, n), (0, 1), (n - 1, n), *(sorted(rng.integers(0, n + 1, size=2).tolist()) for _ in range(50))]:
        assert spread_range(starts, values, lo, hi).tolist() == whole[lo:hi].tolist()


def test_parallel_edge_check_copies_no_edges_when_there_are_none(monkeypatch):
    """_simple_csr on a graph without parallel edges returns the stored targets and holds only a
    block's temporaries meanwhile, not a second array of every target (4 bytes an edge)."""
    g = reachability_graph(parallel_buffers(14), max_states=None)
    assert g.n_edges == 14 * 2**14
    monkeypatch.setattr(properties, "EDGE_BLOCK", 4096)
    tracemalloc.start()
    try:
        targets, indptr = properties._simple_csr(g)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert np.shares_memory(targets, g.edge_target)
    assert indptr.tolist() == g.indptr.tolist()
    assert peak < 2 * g.n_edges  # the copy alone would be 4 bytes an edge
