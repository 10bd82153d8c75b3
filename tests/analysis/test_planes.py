"""The bit-plane enabling test of safe nets: the transposition, the set bits, and whole explorations."""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import petri_imitation.analysis._explore as explore_module
from petri_imitation.analysis import reachability_graph
from petri_imitation.analysis._planes import PlanePlan, bit_planes, set_bits
from petri_imitation.petrinet import PetriNet

from ..strategies import random_nets
from .test_reachability_engine import assert_same_graph, engine_path


def reference_planes(words: np.ndarray) -> np.ndarray:
    """Bit ``b`` of word ``c`` of marking ``s`` at bit ``s % 64`` of row ``64 c + b``, column ``s // 64``."""
    k, n_words = words.shape
    bits = ((words[:, :, None] >> np.arange(64)) & 1).reshape(k, 64 * n_words)
    out = np.zeros((64 * n_words, -(-k // 64)), dtype=np.uint64)
    for s in range(k):
        out[:, s // 64] |= bits[s].astype(np.uint64) << np.uint64(s % 64)
    return out


@pytest.mark.parametrize(("k", "n_words"), [(1, 1), (7, 2), (64, 1), (65, 3), (300, 4)])
def test_bit_planes_transpose_every_bit(k, n_words):
    words = np.random.default_rng(k).integers(0, 1 << 62, size=(k, n_words), dtype=np.int64)
    assert np.array_equal(bit_planes(words), reference_planes(words))


@pytest.mark.parametrize("density", [0.0, 0.01, 0.3, 1.0])
@pytest.mark.parametrize("n_words", [2, 3])  # rows of a power of two words, and not
def test_set_bits_lists_every_set_bit_row_major(density, n_words):
    rng = np.random.default_rng(3)
    dense = rng.random((13, 64 * n_words)) < density
    dense[3] = False  # an empty row
    dense[5, :64] = rng.random(64) < 0.9  # a crowded word
    rows, cols = set_bits(np.packbits(dense, axis=1, bitorder="little").view(np.uint64))
    want_rows, want_cols = np.nonzero(dense)
    assert np.array_equal(rows, want_rows) and np.array_equal(cols, want_cols)


@contextmanager
def bounds_at_handover():
    """Size the fields from the LP bounds as soon as the numpy engine starts (safe nets: one bit)."""
    old = explore_module.LP_AFTER_STATES
    explore_module.LP_AFTER_STATES = 0
    try:
        yield
    finally:
        explore_module.LP_AFTER_STATES = old


@contextmanager
def counting_plane_calls():
    """Count the calls of the bit-plane test (to know an exploration used it)."""
    calls = [0]
    original = PlanePlan.enabled_pairs

    def counted(self: PlanePlan, words: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        calls[0] += 1
        return original(self, words)

    PlanePlan.enabled_pairs = counted  # type: ignore[method-assign]
    try:
        yield calls
    finally:
        PlanePlan.enabled_pairs = original  # type: ignore[method-assign]


def mutex_ring(n: int) -> PetriNet:
    """``n`` processes (idle -> wait -> critical -> idle) sharing one lock, and a self-loop observer."""
    net = PetriNet("ring")
    net.add_place("lock", tokens=1)
    for i in range(n):
        for state in ("idle", "wait", "crit"):
            net.add_place(f"{state}{i}", tokens=int(state == "idle"))
        for t in ("ask", "enter", "leave"):
            net.add_transition(f"{t}{i}")
        net.add_arc(f"idle{i}", f"ask{i}")
        net.add_arc(f"ask{i}", f"wait{i}")
        net.add_arc(f"wait{i}", f"enter{i}")
        net.add_arc("lock", f"enter{i}")
        net.add_arc(f"enter{i}", f"crit{i}")
        net.add_arc(f"crit{i}", f"leave{i}")
        net.add_arc(f"leave{i}", f"idle{i}")
        net.add_arc(f"leave{i}", "lock")
        net.add_transition(f"look{i}")  # a self-loop: needs the token of crit_i and gives it back
        net.add_arc(f"crit{i}", f"look{i}")
        net.add_arc(f"look{i}", f"crit{i}")
    return net


@pytest.mark.parametrize("store_edges", [True, False])
@pytest.mark.parametrize("n", [3, 25])  # one word, and several (3 n + 1 places)
def test_safe_net_explored_on_planes_matches_the_scalar_engine(n, store_edges):
    net = mutex_ring(n)
    limit = 5000
    with engine_path("scalar"):
        want = reachability_graph(net, max_states=limit, store_edges=store_edges)
    for path in ("vector", "hybrid"):
        with engine_path(path), bounds_at_handover(), counting_plane_calls() as calls:
            got = reachability_graph(net, max_states=limit, store_edges=store_edges)
        assert calls[0] > 0, path
        assert_same_graph(want, got)


@settings(max_examples=60, deadline=None)
@given(net=random_nets(max_places=8, max_transitions=8, max_weight=2, max_tokens=1, capacities=True),
       store_edges=st.booleans(), limit=st.one_of(st.none(), st.integers(1, 40)))
def test_random_safe_nets_agree_on_every_path(net, store_edges, limit):
    """Random nets of 0/1 start markings (weights up to 2, capacities from 1): the LP bounds them
    by 1 where it can, and then the planes (capacity rule and dead weights included) decide."""
    kwargs = dict(max_states=limit if limit is not None else 3000, store_edges=store_edges)
    with engine_path("scalar"):
        want = reachability_graph(net, **kwargs)
    for path in ("vector", "hybrid"):
        with engine_path(path), bounds_at_handover():
            assert_same_graph(want, reachability_graph(net, **kwargs))


def test_plane_plan_applies_to_one_bit_word_codecs_only():
    from petri_imitation.analysis._packing import make_codec

    net = mutex_ring(3)
    start = np.asarray(net.initial_marking.tokens, dtype=np.int64)
    assert PlanePlan.applies(make_codec(net, start, [1] * net.n_places))
    assert not PlanePlan.applies(make_codec(net, start, [2] * net.n_places))  # two bits a place
    assert not PlanePlan.applies(make_codec(net, start, [None] * net.n_places))  # unknown bounds


@pytest.mark.parametrize("n_places", [5, 70, 130])  # one int64, a complex pair, 62-bit words
def test_bit_extremes_match_the_decoded_rows(n_places):
    from petri_imitation.analysis._bit_extremes import applies, bit_extremes
    from petri_imitation.analysis._packing import codec_for

    rng = np.random.default_rng(n_places)
    codec = codec_for(np.zeros((1, n_places), dtype=np.int64), [1] * n_places, [True] * n_places)
    assert applies(codec)
    rows = (rng.random((3000, n_places)) < 0.3).astype(np.int64)
    rows[:, 0] = 0        # never marked
    rows[:, 1] = 1        # always marked
    rows[2500:, 2] = 1    # first marked late (another block than the first when blocks are small)
    rows[:2500, 2] = 0
    keys = codec.encode(rows)
    import petri_imitation.analysis._bit_extremes as bx

    old = bx.BLOCK
    bx.BLOCK = 1024  # several blocks
    try:
        got = bit_extremes(codec, keys)
    finally:
        bx.BLOCK = old
    assert np.array_equal(got.low, rows.min(axis=0)) and np.array_equal(got.high, rows.max(axis=0))
    assert np.array_equal(got.low_state, rows.argmin(axis=0)) and np.array_equal(got.high_state, rows.argmax(axis=0))
    totals = rows.sum(axis=1)
    assert (got.top_total, got.top_total_state) == (int(totals.max()), int(totals.argmax()))


def test_place_bounds_of_a_packed_safe_graph_match_the_rows():
    from petri_imitation.analysis.properties import place_bounds

    net = mutex_ring(25)
    with engine_path("scalar"):
        want = place_bounds(reachability_graph(net, max_states=4000))
    with engine_path("vector"), bounds_at_handover():
        g = reachability_graph(net, max_states=4000)
    assert g.packed_keys() is not None
    assert place_bounds(g) == want
    assert g.markings_packed  # read off the words: the rows were never decoded


def test_popcount_counts_every_bit_of_each_word_sign_bit_included():
    from petri_imitation.analysis._bit_extremes import _popcount

    words = np.random.default_rng(5).integers(-(1 << 62), 1 << 62, size=(200, 3), dtype=np.int64)
    words[0] = -1  # all 64 bits of every word
    want = [sum(bin(int(v) & ((1 << 64) - 1)).count("1") for v in row) for row in words.tolist()]
    assert _popcount(words).tolist() == want
