"""The vectorised CTL fixpoints and column atoms equal plain per-state references on random graphs."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from petri_imitation.logic import ctl
from petri_imitation.logic.atoms import MarkingEvaluator, PlaceColumns
from petri_imitation.logic.formulas import Compare, Deadlock, Fireable, Tokens
from petri_imitation.logic.masks import MaskCache
from petri_imitation.petrinet import PetriNet


@dataclass
class _Graph:
    """The arrays of a reachability graph that :class:`ctl.GraphView` reads."""

    n_states: int
    indptr: np.ndarray
    edge_target: np.ndarray
    expanded: np.ndarray

    @property
    def edge_source(self) -> np.ndarray:
        return np.repeat(np.arange(self.n_states), np.diff(self.indptr))


def _random_graph(rng: np.random.Generator, n: int) -> tuple[_Graph, list[list[int]]]:
    """A random graph with dead states, self-loops and parallel edges; also as successor lists."""
    succ: list[list[int]] = []
    for _ in range(n):
        k = int(rng.choice([0, 1, 1, 2, 3]))
        succ.append(sorted(int(x) for x in rng.integers(0, n, size=k)))
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum([len(s) for s in succ], out=indptr[1:])
    target = np.array([x for s in succ for x in s], dtype=np.int32)
    return _Graph(n, indptr, target, np.ones(n, dtype=bool)), succ


def _ref_until(succ: list[list[int]], a: np.ndarray, b: np.ndarray, every: bool) -> np.ndarray:
    """Least fixpoint: b, or a and some successor in (E), or a and not dead and every successor in (A)."""
    out = b.copy()
    changed = True
    while changed:
        changed = False
        for s, nxt in enumerate(succ):
            step = bool(nxt) and all(out[t] for t in nxt) if every else any(out[t] for t in nxt)
            if not out[s] and a[s] and step:
                out[s] = changed = True
    return out


def _ref_eu(succ: list[list[int]], a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return _ref_until(succ, a, b, every=False)


def _ref_eg(succ: list[list[int]], a: np.ndarray) -> np.ndarray:
    """Greatest fixpoint: a-states with an a-successor still in, or dead a-states (maximal paths)."""
    out = a.copy()
    changed = True
    while changed:
        changed = False
        for s, nxt in enumerate(succ):
            if out[s] and nxt and not any(out[t] for t in nxt):
                out[s] = False
                changed = True
    return out


def _ref_ex(succ: list[list[int]], a: np.ndarray, stutter: bool) -> np.ndarray:
    return np.array([any(a[t] for t in nxt) if nxt else (stutter and bool(a[s])) for s, nxt in enumerate(succ)])


def _ref_au(succ: list[list[int]], a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return _ref_until(succ, a, b, every=True)


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("deadlock", ["mcc", "stutter"])
@pytest.mark.parametrize("steps", ["mixed", "lists", "whole"])
def test_fixpoints_equal_references(seed, deadlock, steps):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 120))
    graph, succ = _random_graph(rng, n)
    view = ctl.GraphView(graph, deadlock)  # type: ignore[arg-type]
    # backward steps over predecessor lists only, over all edges only, or switching by size
    view.dense_edges = {"mixed": view.dense_edges, "lists": 10**9, "whole": -1}[steps]
    stutter = deadlock == "stutter"
    for _ in range(4):
        a = rng.random(n) < rng.random()
        b = rng.random(n) < rng.random() * 0.3
        np.testing.assert_array_equal(ctl.eu(view, a, b), _ref_eu(succ, a, b))
        np.testing.assert_array_equal(ctl.ef(view, b), _ref_eu(succ, np.ones(n, dtype=bool), b))
        np.testing.assert_array_equal(ctl.eg(view, a), _ref_eg(succ, a))
        np.testing.assert_array_equal(ctl.af(view, b), ~_ref_eg(succ, ~b))
        np.testing.assert_array_equal(ctl.au(view, a, b), _ref_au(succ, a, b))
        np.testing.assert_array_equal(ctl.ex(view, a), _ref_ex(succ, a, stutter))
        np.testing.assert_array_equal(ctl.ax(view, a), ~_ref_ex(succ, ~a, stutter))


def test_distinct_keeps_each_state_once():
    rng = np.random.default_rng(3)
    graph, _ = _random_graph(rng, 50)
    view = ctl.GraphView(graph)  # type: ignore[arg-type]
    states = rng.integers(0, 50, size=300)
    assert sorted(view.distinct(states).tolist()) == sorted(set(states.tolist()))


def _wide_net(rng: np.random.Generator, n_places: int, n_transitions: int) -> PetriNet:
    net = PetriNet("wide")
    for p in range(n_places):
        net.add_place(f"p{p}", tokens=0, capacity=3 if p % 5 == 0 else None)
    for t in range(n_transitions):
        net.add_transition(f"t{t}")
        for p in rng.choice(n_places, size=2, replace=False).tolist():
            net.add_arc(f"p{p}", f"t{t}", weight=int(rng.integers(1, 3)))
        net.add_arc(f"t{t}", f"p{int(rng.integers(n_places))}")
    return net


def test_column_atoms_equal_row_evaluation(monkeypatch):
    """Blocked column extraction and preset-only enabling agree with a per-row reading."""
    monkeypatch.setattr(PlaceColumns, "BLOCK", 7)  # many blocks on a small matrix
    rng = np.random.default_rng(0)
    net = _wide_net(rng, 30, 25)
    markings = rng.integers(0, 4, size=(200, 30)).astype(np.int8)
    ev = MarkingEvaluator(net, markings)
    inputs = np.asarray(net.input_matrix)
    change = np.asarray(net.incidence_matrix)
    caps = net.finite_capacities
    for t in range(net.n_transitions):
        want = [bool(np.all(m >= inputs[t]) and all(
            caps is None or caps[i] is None or change[t, i] <= 0 or m[i] + change[t, i] <= caps[i]
            for i in range(30))) for m in markings]
        assert ev.enabled(t).tolist() == want
    assert ev(Deadlock()).tolist() == [not any(ev.enabled(t)[k] for t in range(25)) for k in range(200)]
    f = Compare(">=", Tokens(("p3", "p7", "p3")), Tokens((), 4))
    assert ev(f).tolist() == [int(m[3] * 2 + m[7]) >= 4 for m in markings]
    g = Compare("<", Tokens(("p1",), 2), Tokens(("p2", "p5"), -1))
    assert ev(g).tolist() == [int(m[1]) + 2 < int(m[2]) + int(m[5]) - 1 for m in markings]
    h = Compare("!=", Tokens((), 3), Tokens(("p9",), 1))
    assert ev(h).tolist() == [int(m[9]) + 1 != 3 for m in markings]
    assert ev(Compare(">", Tokens(("p0",)), Tokens((), 1000))).tolist() == [False] * 200  # past int8
    assert ev.tokens(Tokens(("p4", "p4"), 7)).tolist() == [2 * int(m[4]) + 7 for m in markings]
    assert ev(Fireable(("t1", "t4"))).tolist() == (ev.enabled(1) | ev.enabled(4)).tolist()


def test_column_cache_stays_within_budget():
    markings = np.arange(40 * 12, dtype=np.int16).reshape(40, 12)
    cols = PlaceColumns(markings, max_bytes=3 * 40 * 2)
    for p in range(12):
        np.testing.assert_array_equal(cols.column(p), markings[:, p])
    cols.fetch(range(12))
    assert cols.nbytes <= 3 * 40 * 2
    np.testing.assert_array_equal(cols.column(0), markings[:, 0])


class _PackedGraph:
    """A graph that keeps its markings packed: read only through its column and block accessors."""

    markings_packed = True

    def __init__(self, rows: np.ndarray) -> None:
        self._rows = rows
        self.n_states = rows.shape[0]
        self.reads: list[str] = []

    @property
    def markings(self) -> np.ndarray:  # pragma: no cover - must not be used
        raise AssertionError("the dense matrix was decoded")

    def place_column(self, p: int) -> np.ndarray:
        self.reads.append("column")
        return self._rows[:, p].astype(np.int64)

    def marking_blocks(self, block_states: int):
        self.reads.append("blocks")
        for lo in range(0, self.n_states, block_states):
            yield lo, self._rows[lo:lo + block_states]


def test_packed_graph_read_by_columns_and_blocks(monkeypatch):
    monkeypatch.setattr(PlaceColumns, "BLOCK", 16)
    rng = np.random.default_rng(5)
    rows = rng.integers(0, 3, size=(100, 20)).astype(np.int8)
    graph = _PackedGraph(rows)
    cols = PlaceColumns(graph)  # type: ignore[arg-type]
    cols.fetch([2, 5])
    assert graph.reads == ["column", "column"]
    cols.fetch(range(20))  # many at once: one pass over the blocks
    assert graph.reads == ["column", "column", "blocks"]
    for p in range(20):
        np.testing.assert_array_equal(cols.column(p), rows[:, p])
    assert cols.column(2).dtype == np.int8  # narrowed from the accessor's int64


def test_mask_cache_round_trips_packed_vectors():
    rng = np.random.default_rng(2)
    cache = MaskCache(hot=2)
    masks = {i: rng.random(int(rng.integers(0, 50))) < 0.5 for i in range(6)}
    for key, mask in masks.items():
        cache[key] = mask
    assert len(cache) == 6 and 3 in cache and 9 not in cache and cache.get(9) is None
    for key, mask in masks.items():  # most of them read back from their packed bits
        got = cache[key]
        np.testing.assert_array_equal(got, mask)
        assert got.dtype == bool and not got.flags.writeable
    assert cache.nbytes < sum(m.nbytes for m in masks.values()) + 2 * 50
    with pytest.raises(ValueError, match="one-dimensional"):
        cache["x"] = np.zeros((2, 2), dtype=bool)


def test_binary_columns_stored_bit_packed():
    rng = np.random.default_rng(4)
    rows = (rng.random((1000, 30)) < 0.3).astype(np.int8)
    rows[:, 7] = 2 * rows[:, 7]  # one place that is not 0/1
    cols = PlaceColumns(rows, hot_bytes=3 * 1000)
    cols.fetch(range(30))
    assert cols.nbytes < 29 * 125 + 1000 + 1  # 1 bit a state, except place 7
    for _ in range(2):
        for p in range(30):
            got = cols.column(p)
            np.testing.assert_array_equal(got, rows[:, p])
            assert got.dtype == np.int8
    assert cols.nbytes <= 29 * 125 + 1000 + 3 * 1000
