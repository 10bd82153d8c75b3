"""The scalable example nets (token ring, parallel buffers): the state spaces their docstrings promise."""

from __future__ import annotations

import pytest

from petri_imitation.analysis import reachability_graph
from petri_imitation.analysis.properties import is_live, is_reversible
from petri_imitation.petrinet import NetStructureError, parallel_buffers, token_ring


@pytest.mark.parametrize("n", [1, 2, 7])
def test_a_token_ring_has_n_markings_in_n_levels_and_is_live_and_reversible(n):
    net = token_ring(n)
    g = reachability_graph(net)
    assert g.n_states == n and g.n_edges == n and len(g.dead_states()) == 0
    assert max(g.depth(s) for s in range(g.n_states)) == n - 1
    assert is_live(g) and is_reversible(g)


@pytest.mark.parametrize(("n", "size"), [(0, 1), (3, 1), (3, 2), (2, 4)])
def test_parallel_buffers_have_size_plus_one_to_the_n_markings_and_no_deadlock(n, size):
    g = reachability_graph(parallel_buffers(n, size))
    assert g.n_states == (size + 1) ** n
    assert len(g.dead_states()) == (1 if n == 0 else 0)  # no transition at all: the one marking is dead


def test_bad_sizes_are_refused_in_one_line():
    with pytest.raises(NetStructureError, match="at least 1 place"):
        token_ring(0)
    with pytest.raises(NetStructureError, match="n=-1"):
        parallel_buffers(-1)
